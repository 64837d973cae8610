"""Disassembly with names, reading memory without side effects.

Names come first from the genuine monitor's documented entry points and RAM
(`aim65.firmware.entries`), which hold for our monitor and a genuine image alike,
then from our ROMs' assembler maps; where both name an address the documented
name is shown, and a documented name always means its genuine address.
"""
from __future__ import annotations

from py65.devices.mpu6502 import MPU

from aim65.firmware.entries import ENTRY_POINTS, MONITOR_RAM
from py65.disassembler import Disassembler
from py65.utils.addressing import AddressParser

# zero-page aliases that are constants, not addresses (token values, error codes...)
_CONSTANT_PREFIXES = ("TK_", "ERR_", "K_", "KEY_", "C_")


class _PeekCPU:
    """Just enough of an MPU for py65's Disassembler, reading through bus.peek."""

    ADDR_WIDTH = MPU.ADDR_WIDTH
    BYTE_WIDTH = MPU.BYTE_WIDTH
    ADDR_FORMAT = MPU.ADDR_FORMAT
    BYTE_FORMAT = MPU.BYTE_FORMAT
    addrMask = 0xFFFF
    byteMask = 0xFF
    disassemble = MPU.disassemble

    def __init__(self, peek) -> None:
        self._peek = peek

    def ByteAt(self, addr: int) -> int:
        return self._peek(addr & 0xFFFF)

    def WordAt(self, addr: int) -> int:
        return self._peek(addr & 0xFFFF) | (self._peek((addr + 1) & 0xFFFF) << 8)


def usable_labels(labels: dict[str, int]) -> dict[str, int]:
    """Labels worth showing in a listing: drop constants that happen to look like addresses.
    The documented names come first and win."""
    out = {**ENTRY_POINTS, **MONITOR_RAM}
    for name, addr in labels.items():
        if addr < 0x100 and name.upper().startswith(_CONSTANT_PREFIXES):
            continue
        if name.upper().endswith("LEN") and addr < 0x100:
            continue
        out.setdefault(name.upper(), addr)
    return out


class Disasm:
    def __init__(self, peek, labels: dict[str, int]) -> None:
        self.labels = usable_labels(labels)
        self.by_addr: dict[int, str] = {}
        for name, addr in {**ENTRY_POINTS, **MONITOR_RAM}.items():
            self.by_addr.setdefault(addr, name)
        for name, addr in sorted(self.labels.items()):
            self.by_addr.setdefault(addr, name)
        shown = {name: addr for addr, name in self.by_addr.items()}     # one name per address
        self._dis = Disassembler(_PeekCPU(peek), AddressParser(labels=shown))

    def one(self, pc: int) -> tuple[int, str]:
        """(length, text) of the instruction at pc."""
        return self._dis.instruction_at(pc)

    def name_of(self, addr: int) -> str:
        return self.by_addr.get(addr & 0xFFFF, "")

    def lines(self, start: int, count: int, peek) -> list[str]:
        out = []
        pc = start & 0xFFFF
        for _ in range(count):
            length, text = self.one(pc)
            raw = " ".join(f"{peek((pc + i) & 0xFFFF):02X}" for i in range(length))
            label = self.by_addr.get(pc, "")
            out.append(f"{pc:04X}  {raw:<9} {label + ':' if label else '':<10} {text}")
            pc = (pc + length) & 0xFFFF
        return out

    def back(self, pc: int, count: int) -> int:
        """A start address about `count` instructions before pc that decodes into pc."""
        for back in range(count * 3, 0, -1):
            start = (pc - back) & 0xFFFF
            a = start
            n = 0
            while a < pc and n < count * 3:
                a += self.one(a)[0]
                n += 1
            if a == pc and n <= count:
                return start
        return pc
