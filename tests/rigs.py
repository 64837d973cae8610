"""What several test files share: a chip on a bare scheduler, the robot on a bare VIA,
small test ROMs, running a subcommand in-process (fixtures for them are in conftest.py)."""
from __future__ import annotations

import argparse
import hashlib
import io
import tempfile
from pathlib import Path

from aim65.core.irq import IrqLine
from aim65.core.scheduler import Scheduler
from aim65.devices.via6522 import VIA6522
from aim65.firmware.assemble import assemble
from peripherals.robot import Robot

ORB, ORA, DDRB, DDRA = 0x0, 0x1, 0x2, 0x3          # VIA register offsets


class FakeCpu:
    """A CPU that is only a cycle counter."""

    def __init__(self):
        self.processorCycles = 0


def chip_rig(chip_class, **options):
    """(scheduler, irq line, chip_class(scheduler, irq, **options)) at cycle 0."""
    sched = Scheduler()
    sched.cpu = FakeCpu()
    irq = IrqLine(sched)
    return sched, irq, chip_class(sched, irq, **options)


def at(sched, cycle):
    """Advance emulated time to cycle and run due events (as the run loop would)."""
    sched.cpu.processorCycles = cycle
    sched.run_due()


class RobotRig:
    """The robot on the real VIA model, on a scheduler whose CPU is just a cycle counter,
    so tests can POKE the VIA and let emulated time pass."""

    def __init__(self, trace: bool = False, **robot_options) -> None:
        self.scheduler = Scheduler()
        self.cpu = FakeCpu()
        self.scheduler.cpu = self.cpu
        self.via = VIA6522(self.scheduler)
        self.trace = io.StringIO() if trace else None
        self.robot = Robot(self.via, self.scheduler, trace=self.trace, **robot_options)

    @property
    def now(self) -> int:
        return self.cpu.processorCycles

    def advance(self, cycles: int) -> None:
        """Let emulated time pass, running scheduled events as the run loop would."""
        target = self.now + cycles
        while self.scheduler.next_event() <= target:
            self.cpu.processorCycles = max(self.now, int(self.scheduler.next_event()))
            self.scheduler.run_due()
        self.cpu.processorCycles = target
        self.scheduler.run_due()

    def poke(self, reg: int, value: int, cycles: int = 4) -> None:
        self.via.write(reg, value)
        self.advance(cycles)

    def peek(self, reg: int) -> int:
        return self.via.read(reg)

    def load(self, k: int, n: int) -> None:
        """The thesis's procedure (lines 500-530 / 600-650): select 7, data, select K."""
        self.poke(DDRA, 255)
        self.poke(DDRB, 239)
        self.poke(ORB, 7)
        self.poke(ORA, n & 0xFF)
        self.poke(ORB, k | (n >> 8) << 6)

    def movement_complete(self) -> bool:
        return self.peek(ORB) & 0x10 != 0


# -- small test ROMs ----------------------------------------------------------------

ROM_CONSTANTS = """
.alias DRA2    $A480
.alias DDRA2   $A481
.alias DRB2    $A482
.alias DDRB2   $A483
.alias VIA     $A000
"""


def assemble_monitor(code: str, irq: bool = False, nmi: bool = False) -> bytes:
    """Assemble `code` (entered at reset) into an 8 KiB image for $E000; the NMI and IRQ
    vectors point at the labels `nmi` / `irq` if asked, else at a lone RTI."""
    source = ROM_CONSTANTS + ".org $E000\nreset:\n" + code + "\nlone_rti: rti\n"
    source += ".advance $FFFA\n"
    source += f".word {'nmi' if nmi else 'lone_rti'}, reset, {'irq' if irq else 'lone_rti'}\n"
    name = "testmon-" + hashlib.sha256(source.encode()).hexdigest()[:12]
    with tempfile.TemporaryDirectory() as d:
        (Path(d) / "main.oph").write_text(source)
        return assemble(Path(d), "main.oph", 0xE000, 0x2000, name).image


def rom_config(code: str, **options):
    """A MachineConfig with a test ROM as the monitor and nothing in the BASIC sockets."""
    from aim65.config import MachineConfig
    return MachineConfig(**options).with_rom("Z23+Z22", assemble_monitor(code), "test ROM")


# -- subcommands in-process ------------------------------------------------------------

def run_subcommand(name, argv, capsys):
    """`aim65 NAME *argv` in this process -> (exit code, stdout, stderr)."""
    from cli.main import build_parser
    parser = build_parser()
    args = parser.parse_args([name, *argv])
    code = args.run(args)
    out, err = capsys.readouterr()
    return code, out, err


def parser_for(register) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="aim65")
    register(parser.add_subparsers())
    return parser


def _key_table() -> str:
    """The monitor's key table as .byte lines: index = column * 8 + row (0 for modifiers/none)."""
    from aim65.devices.keyboard import KEY_CODE, MATRIX, MODIFIERS
    table = [0] * 64
    for name, (col, row) in MATRIX.items():
        if name not in MODIFIERS:
            table[col * 8 + row] = KEY_CODE[name]
    rows = (", ".join(f"${b:02X}" for b in table[i:i + 8]) for i in range(0, 64, 8))
    return "\n".join("        .byte " + row for row in rows)


# A firmware with the genuine monitor's entry points that matter to the front ends: GETKEY
# ($EC40: wait until the keyboard is empty, then GETKY), GETKY ($EC43: scan column by
# column, PA7 first, until a key is down; A = its code; modifiers are not decoded), OUTDIS
# ($EF05: the display driver, here only RTS) and PSLS ($E7DC: a rubout, which sends a blank
# to OUTDIS). The main loop echoes every key.
KEY_ECHO = """
    ldx #$ff
    txs
    lda #$ff
    sta DDRA2
    lda #$00
    sta DDRB2
echo:
    jsr GETKEY
    jsr OUTDIS
    jmp echo

empty:
    ldx #$00
    stx DRA2
wait_empty:
    lda DRB2
    cmp #$ff
    bne wait_empty
    rts

.advance $E7DC
PSLS:
    pha
    lda #$20
    jsr OUTDIS
    pla
    rts

.advance $EC40
GETKEY:
    jsr empty
GETKY:
scan:
    ldx #$07                 ; columns PA7 .. PA0
column:
    lda strobes,x
    sta DRA2
    lda DRB2
    cmp #$ff
    bne found
    dex
    bpl column
    bmi scan
found:
    ldy #$ff                 ; the row: the lowest 0 bit
row:
    iny
    lsr
    bcs row
    txa
    asl
    asl
    asl
    sta $a47e
    tya
    ora $a47e
    tax
    lda keys,x
    rts
strobes:
    .byte $fe, $fd, $fb, $f7, $ef, $df, $bf, $7f
keys:
""" + _key_table() + """

.advance $EF05
OUTDIS:
    rts
"""
