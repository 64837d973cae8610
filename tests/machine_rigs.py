"""Small test ROMs for the machine tests, assembled with Ophis (cached like the real ROMs).

A test "monitor" is 8 KiB at $E000 whose reset vector points at the given code;
the NMI and IRQ vectors point at the labels `nmi` / `irq` if the code has them,
else at a lone RTI.
"""
from __future__ import annotations

import hashlib
import tempfile
from pathlib import Path

from aim65.firmware.assemble import assemble

CONSTANTS = """
.alias TERMOUT $A7F0
.alias PRINTER $A7F1
.alias DRA2    $A480
.alias DDRA2   $A481
.alias DRB2    $A482
.alias DDRB2   $A483
.alias VIA     $A000
"""


def assemble_monitor(code: str, irq: bool = False, nmi: bool = False) -> bytes:
    """Assemble `code` (entered at reset) into an 8 KiB image for $E000."""
    source = CONSTANTS + ".org $E000\nreset:\n" + code + "\nlone_rti: rti\n"
    source += ".advance $FFFA\n"
    source += f".word {'nmi' if nmi else 'lone_rti'}, reset, {'irq' if irq else 'lone_rti'}\n"
    name = "testmon-" + hashlib.sha256(source.encode()).hexdigest()[:12]
    with tempfile.TemporaryDirectory() as d:
        (Path(d) / "main.oph").write_text(source)
        return assemble(Path(d), "main.oph", 0xE000, 0x2000, name).image


EMPTY_BASIC = bytes(0x2000)

# waits for a key (idle polls with all columns strobed), writes '*' per key
KEY_ECHO = """
    ldx #$ff
    txs
    lda #$ff
    sta DDRA2
    lda #$00
    sta DDRB2
loop:
    lda #$00
    sta DRA2
wait:
    lda DRB2
    cmp #$ff
    beq wait
    lda #$2a
    sta TERMOUT
release:
    lda DRB2
    cmp #$ff
    bne release
    jmp loop
"""
