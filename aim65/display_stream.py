"""The display stream: every character the firmware sends to its display driver.

Taken at the monitor's documented display entry OUTDIS ($EF05), so our monitor
and a genuine one give the same stream. The rubout routine PSLS ($E7DC) is
written as one backspace ($08), and what PSLS itself sends to the display is
left out (conformance-monitor README, section 1). `text` is the conformance
form: bit 7 cleared, a carriage return ($0D or $8D) as a newline.
"""
from __future__ import annotations

from aim65.firmware.entries import OUTDIS, PSLS

RUBOUT = 0x08


def _conformance_table() -> bytes:
    table = bytearray(b & 0x7F for b in range(256))
    table[0x0D] = table[0x8D] = 0x0A
    return bytes(table)


CONFORMANCE = _conformance_table()


class DisplayStream:
    def __init__(self, machine) -> None:
        self.machine = machine
        self.raw = bytearray()
        self.listeners: list = []          # callback(byte) for live front ends
        self._psls_return: tuple[int, int] | None = None
        machine.add_fetch_hook(OUTDIS, self._outdis)
        machine.add_fetch_hook(PSLS, self._psls)

    def detach(self) -> None:
        self.machine.remove_fetch_hook(OUTDIS, self._outdis)
        self.machine.remove_fetch_hook(PSLS, self._psls)
        self._end_psls()

    @property
    def text(self) -> str:
        return self.raw.translate(CONFORMANCE).decode("latin-1")

    def clear(self) -> None:
        self.raw = bytearray()

    def _emit(self, value: int) -> None:
        self.raw.append(value)
        for listener in self.listeners:
            listener(value)

    def _outdis(self, pc: int) -> bool:
        if self._psls_return is None:
            self._emit(self.machine.cpu.a)
        return False

    def _psls(self, pc: int) -> bool:
        if self._psls_return is not None:
            return False
        cpu, ram = self.machine.cpu, self.machine.bus.ram
        sp = cpu.sp
        ret = ((ram[0x100 + ((sp + 1) & 0xFF)] | ram[0x100 + ((sp + 2) & 0xFF)] << 8) + 1) & 0xFFFF
        self._psls_return = (ret, (sp + 2) & 0xFF)
        self.machine.add_fetch_hook(ret, self._psls_done)
        self._emit(RUBOUT)
        return False

    def _psls_done(self, pc: int) -> bool:
        if self._psls_return is not None and self._psls_return == (pc, self.machine.cpu.sp):
            self._end_psls()
        return False

    def _end_psls(self) -> None:
        if self._psls_return is not None:
            self.machine.remove_fetch_hook(self._psls_return[0], self._psls_done)
            self._psls_return = None
