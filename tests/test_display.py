"""The display: five DL1416 chips decoded from the PIA's port writes."""
from rigs import assemble_monitor

from aim65.devices.display import Display
from aim65.config import MachineConfig
from aim65.machine import Machine


def write_position(display, x, data):
    """The monitor's sequence (hardware section 5)."""
    select = ~((4 << (x // 4)) | (x % 4)) & 0x7F
    display.set_port_a(select | 0x80)        # /W high
    display.set_port_b(data)
    display.set_port_a(select)               # /W low: the chip takes it
    display.set_port_a(0xFF & ~0x80 | 0x7C)  # deselect
    display.set_port_a(0xFF)                 # /W high


def test_display_positions_and_cursor():
    d = Display()
    for x, ch in enumerate("HELLO AIM 65 WORLD!!"):
        write_position(d, x, 0x80 | ord(ch))
    assert d.text == "HELLO AIM 65 WORLD!!"
    write_position(d, 7, 0x01)               # cursor control write
    assert d.cursor == 7
    write_position(d, 7, 0x00)
    assert d.cursor is None
    assert d.text == "HELLO AIM 65 WORLD!!"


DISPLAY_ROM = """
    ldx #$ff
    txs
    lda #$00
    sta $ac01
    sta $ac03
    lda #$ff
    sta $ac00
    sta $ac02
    lda #$04
    sta $ac01
    sta $ac03
    lda #$bc                 ; position 19: NOT((4 << 4) OR 3), /W high
    sta $ac00
    lda #$da                 ; 'Z' with PB7 = 1
    sta $ac02
    lda #$3c                 ; /W low
    sta $ac00
    lda #$ff
    sta $ac00
done:
    jmp done
"""


def test_display_through_the_pia():
    m = Machine(MachineConfig().with_rom('Z23+Z22', assemble_monitor(DISPLAY_ROM)))
    m.run(2000)
    assert m.display.text == " " * 19 + "Z"
