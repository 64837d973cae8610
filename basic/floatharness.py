"""Call the float routines of a BASIC ROM directly on py65 (for tests and debugging).

`FloatHarness(rom)` puts the ROM image at $B000, copies its CHRGET template to
$BF, and offers fac/arg pokes and peeks plus `call(label)`, which runs a routine
until it returns, or raises the BASIC error (OVERR, DZERR, FCERR) it jumps to.

`standalone_rom()` assembles only the float core (with tiny stubs for the error entries,
OUTDO, PRMSG and CHRGET) so it can be tested while the rest does not assemble.
OUTDO is trapped (its characters collected in `output`), so the monitor is not needed.
"""
from __future__ import annotations

import tempfile
from functools import lru_cache
from pathlib import Path

from py65.devices.mpu6502 import MPU

from aim65.firmware.assemble import Rom, assemble
from basic import floatmodel as fm
from basic.zeropage import ARG, CHRGET, FAC, FACEXT, TXTPTR

SRC = Path(__file__).resolve().parent / "src"
FLOAT_CORE_FILES = ["floatcore.oph", "floatmuldiv.oph", "floatmulbits.oph", "floatcompare.oph",
                    "floatconv.oph", "fin.oph", "fout.oph", "floatconst.oph"]
STUBS = """
OVERR:  brk
DZERR:  brk
FCERR:  brk
OUTDO:  rts
PRMSG:
        sta INDEX
        sty INDEX+1
        ldy #0
*       lda (INDEX),y
        beq +
        jsr OUTDO
        iny
        bne -
*       rts
CHRGETROM:
        inc TXTPTR
        bne +
        inc TXTPTR+1
*       lda $FFFF
        cmp #$3A
        bcs _done
        cmp #$20
        beq CHRGETROM
        sec
        sbc #$30
        sec
        sbc #$D0
_done:  rts
CHRGETEND:
"""
RETURN_TRAP = 0x0400          # the routine returns here (an RTS-pushed address + 1)
TEXT = 0x0300                 # where fin() puts its text


class BasicError(Exception):
    def __init__(self, name: str) -> None:
        super().__init__(name)
        self.name = name


@lru_cache(maxsize=1)
def standalone_rom() -> Rom:
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        (d / "zeropage.oph").write_text((SRC / "zeropage.oph").read_text())
        for name in FLOAT_CORE_FILES:
            (d / name).write_text((SRC / name).read_text())
        main = ['.include "zeropage.oph"', ".org $B000"]
        main += [f'.include "{n}"' for n in FLOAT_CORE_FILES]
        main += [STUBS, ".advance $D000"]
        (d / "floattest.oph").write_text("\n".join(main) + "\n")
        return assemble(d, "floattest.oph", 0xB000, 0x2000, "floatcore-test")


class FloatHarness:
    def __init__(self, rom: Rom) -> None:
        self.rom = rom
        self.labels = rom.labels
        self.mem = [0] * 0x10000
        self.mem[0xB000:0xB000 + len(rom.image)] = list(rom.image)
        start, end = self.labels["CHRGETROM"], self.labels["CHRGETEND"]
        self.mem[CHRGET:CHRGET + end - start] = self.mem[start:end]
        self.cpu = MPU(memory=self.mem)
        self.errors = {self.labels[n]: n for n in ("OVERR", "DZERR", "FCERR")}
        self.output: list[str] = []
        self.steps = 0

    def call(self, label: str, a: int = 0, x: int = 0, y: int = 0) -> None:
        cpu = self.cpu
        cpu.a, cpu.x, cpu.y = a, x, y
        cpu.sp = 0xFF
        ret = RETURN_TRAP - 1
        self.mem[0x1FF], self.mem[0x1FE] = ret >> 8, ret & 0xFF
        cpu.sp = 0xFD
        cpu.pc = self.labels[label]
        outdo = self.labels.get("OUTDO")
        errors = self.errors
        n = 0
        while cpu.pc != RETURN_TRAP:
            pc = cpu.pc
            if pc in errors:
                raise BasicError(errors[pc])
            if pc == outdo:             # OUTDO is trapped: record A, then return (RTS)
                self.output.append(chr(cpu.a))
                lo, hi = self.mem[0x100 + ((cpu.sp + 1) & 0xFF)], self.mem[0x100 + ((cpu.sp + 2) & 0xFF)]
                cpu.sp = (cpu.sp + 2) & 0xFF
                cpu.pc = ((hi << 8) | lo) + 1
                continue
            cpu.step()
            n += 1
            if n > 2_000_000:
                raise RuntimeError(f"{label} runs away at ${cpu.pc:04X}")
        self.steps += n

    # ---- registers -------------------------------------------------------
    def set_fac(self, f: fm.Fac) -> None:
        self.mem[FAC:FAC + 6] = [f.e, (f.m >> 24) & 0xFF, (f.m >> 16) & 0xFF, (f.m >> 8) & 0xFF,
                                 f.m & 0xFF, 0xFF if f.sign else 0]
        self.mem[FACEXT] = f.ext

    def set_arg(self, f: fm.Fac) -> None:
        self.mem[ARG:ARG + 6] = [f.e, (f.m >> 24) & 0xFF, (f.m >> 16) & 0xFF, (f.m >> 8) & 0xFF,
                                 f.m & 0xFF, 0xFF if f.sign else 0]
        self.mem[0xB7] = self.mem[ARG + 5] ^ self.mem[FAC + 5]

    def fac(self) -> fm.Fac:
        b = self.mem[FAC:FAC + 6]
        m = (b[1] << 24) | (b[2] << 16) | (b[3] << 8) | b[4]
        return fm.Fac(b[0], m, self.mem[FACEXT], b[5] >> 7)

    def poke(self, addr: int, data: bytes) -> None:
        self.mem[addr:addr + len(data)] = list(data)

    def peek(self, addr: int, n: int) -> bytes:
        return bytes(self.mem[addr:addr + n])

    # ---- whole operations, mirroring the model's API --------------------
    def binop(self, label: str, arg: fm.Fac, fac: fm.Fac) -> fm.Fac:
        self.set_fac(fac)
        self.set_arg(arg)
        self.call(label)
        return self.fac()

    def unop(self, label: str, fac: fm.Fac) -> fm.Fac:
        self.set_fac(fac)
        self.call(label)
        return self.fac()

    def fcomp(self, p: bytes, fac: fm.Fac) -> int:
        self.poke(0x0310, p)
        self.set_fac(fac)
        self.call("FCOMP", a=0x10, y=0x03)
        return {0x01: 1, 0x00: 0, 0xFF: -1}[self.cpu.a]

    def fin(self, text: str) -> tuple[fm.Fac, int]:
        data = text.encode("latin-1") + b"\0"
        self.poke(TEXT, data)
        self.mem[TXTPTR], self.mem[TXTPTR + 1] = TEXT & 0xFF, TEXT >> 8
        self.call("FIN")
        return self.fac(), (self.mem[TXTPTR] | self.mem[TXTPTR + 1] << 8) - TEXT

    def fout(self, fac: fm.Fac) -> str:
        self.set_fac(fac)
        self.call("FOUT")
        addr = self.cpu.a | self.cpu.y << 8
        out = []
        while self.mem[addr]:
            out.append(chr(self.mem[addr]))
            addr += 1
        return "".join(out)
