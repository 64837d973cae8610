"""Run a BASIC ROM image on a bare py65 CPU with the monitor's entry points trapped.

This is a development and test aid, independent of our monitor firmware: each
monitor routine BASIC calls (hardware reference section 11) is replaced by a
Python handler followed by an RTS, the way the genuine ROM was observed. The
transcript uses the conformance format: CR as newline, PSLS as backspace, bit 7
cleared. It checks the PC every instruction, so it is slow; the real machine is
`aim65.machine`.
"""
from __future__ import annotations

from py65.devices.mpu6502 import MPU

OUTPUT, OUTALL, INALL, CUREAD = 0xE97A, 0xE9BC, 0xE993, 0xFE83
CRCK, PSLS, ROONEK, GETKY, GETKEY = 0xEA24, 0xE7DC, 0xECEF, 0xEC43, 0xEC40
WHEREI, WHEREO, DU11, DU13 = 0xE848, 0xE871, 0xE50A, 0xE520


class _Memory:
    """RAM below ram_top, nothing mapped up to $9FFF, plain storage above."""

    def __init__(self, ram_top: int) -> None:
        self.data = [0] * 0x10002
        self.ram_top = ram_top

    def __getitem__(self, addr):
        if isinstance(addr, slice):
            return [self[a] for a in range(*addr.indices(0x10000))]
        addr &= 0xFFFF
        if self.ram_top <= addr < 0xA000:
            return addr >> 8
        if addr == 0xA482:          # RIOT rows: no key down (no break)
            return 0xFF
        return self.data[addr]

    def __setitem__(self, addr, value):
        addr &= 0xFFFF
        if self.ram_top <= addr < 0xA000 or addr >= 0xB000:
            return
        self.data[addr] = value & 0xFF


class TrapHarness:
    def __init__(self, rom: bytes, ram_kib: int = 4, keys: str = "") -> None:
        self.mem = _Memory(ram_kib * 1024)
        self.mem.data[0xB000:0xB000 + len(rom)] = list(rom)
        self.mem.data[0xA411] = 0x80          # PRIFLG: printer on
        self.mem.data[0xA412] = 0x0D          # INFLG, OUTFLG: terminal
        self.mem.data[0xA413] = 0x0D
        self.cpu = MPU(memory=self.mem, pc=0xB000)
        self.cpu.sp = 0xFF
        self.keys = list(keys.replace("\n", "\r"))
        self.out: list[str] = []
        self.waiting = False
        self.traps = {
            OUTPUT: self._output, OUTALL: self._output, CRCK: self._crck, PSLS: self._psls,
            CUREAD: self._read, INALL: self._read, ROONEK: self._roonek, GETKY: self._getky,
            GETKEY: lambda: None, WHEREI: lambda: None, WHEREO: lambda: None,
            DU11: lambda: None, DU13: lambda: None,
        }

    def _output(self):
        self.out.append(chr(self.cpu.a & 0x7F))

    def _crck(self):
        self.out.append("\n")

    def _psls(self):
        self.out.append("\b")

    def _read(self):
        if not self.keys:
            self.waiting = True
            return
        self.cpu.a = ord(self.keys.pop(0))

    def _roonek(self):
        self.cpu.y = 0

    def _getky(self):
        self.cpu.a = 0

    def run(self, max_cycles: int = 60_000_000) -> str:
        cpu, traps = self.cpu, self.traps
        while cpu.processorCycles < max_cycles:
            handler = traps.get(cpu.pc)
            if handler is not None:
                handler()
                if self.waiting:
                    break
                self.return_from_trap()
                continue
            cpu.step()
        return "".join(self.out)

    def return_from_trap(self) -> None:
        """The RTS that ends a trapped monitor routine (6 cycles, as the real one's RTS)."""
        cpu = self.cpu
        lo = cpu.memory[0x100 + ((cpu.sp + 1) & 0xFF)]
        hi = cpu.memory[0x100 + ((cpu.sp + 2) & 0xFF)]
        cpu.sp = (cpu.sp + 2) & 0xFF
        cpu.pc = ((hi << 8) | lo) + 1 & 0xFFFF
        cpu.processorCycles += 6


class WindowHarness(TrapHarness):
    """The benchmark window: cycles from the last key read (the RETURN of RUN) to the
    output of stop_char ('E' in the Rugg/Feldman programs), where the run stops; with
    stop_char None the window runs to the end. Used by benchmarks/basic_cycles.py and,
    so that both count the same cycles, by basic/profile.py."""

    def __init__(self, rom: bytes, keys: str, stop_char: str | None = "E", ram_kib: int = 4) -> None:
        super().__init__(rom, ram_kib, keys)
        self.stop_char = stop_char
        self.start: int | None = None
        self.end: int | None = None
        self.traps[OUTPUT] = self._timed_output

    def _read(self):
        super()._read()
        if not self.keys and self.start is None and not self.waiting:
            self.start = self.cpu.processorCycles

    def _timed_output(self):
        self._output()
        if (self.start is not None and self.stop_char is not None
                and chr(self.cpu.a & 0x7F) == self.stop_char):
            self.end = self.cpu.processorCycles
            self.waiting = True        # stop the run here


def run_keys(rom: bytes, keys: str, ram_kib: int = 4, max_cycles: int = 60_000_000) -> str:
    return TrapHarness(rom, ram_kib, keys).run(max_cycles)


if __name__ == "__main__":
    import sys

    from basic.build import basic_rom

    text = open(sys.argv[1]).read() if len(sys.argv) > 1 else sys.stdin.read()
    sys.stdout.write(run_keys(basic_rom().image, text))
