"""Display decoding of the PIA writes, the printer's 20-column paper, the host port and tapes."""
from rigs import assemble_monitor

from aim65.devices.display import Display
from aim65.devices.hostport import HostPort
from aim65.config import MachineConfig
from aim65.machine import Machine
from aim65.devices.printer import Printer
from aim65.devices.tape import TapeDeck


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


def test_printer_wraps_at_20_and_feeds_on_cr(tmp_path):
    path = tmp_path / "paper.txt"
    p = Printer(path)
    for ch in "ABCDEFGHIJKLMNOPQRSTUVWXYZ":
        p.put(ord(ch))
    assert p.lines == ["ABCDEFGHIJKLMNOPQRST"]
    assert p.pending == "UVWXYZ"
    p.put(0x0D)
    p.put(0x0D)                              # an empty line feeds paper too
    p.put(0xC1)                              # bit 7 ignored
    p.close()
    assert p.lines == ["ABCDEFGHIJKLMNOPQRST", "UVWXYZ", ""]
    assert path.read_text() == "ABCDEFGHIJKLMNOPQRST\nUVWXYZ\n\n"


def test_host_port_printer_and_terminal():
    host = HostPort()
    for b in b"HI\r":
        host.write(0xA7F1, b)
        host.write(0xA7F0, b)
    assert host.printer.lines == ["HI"]
    assert host.transcript == "HI\n"


def test_tape_write_then_read_back(tmp_path):
    host = HostPort(tape=TapeDeck(tmp_path))
    for ch in "PROG":
        host.write(0xA7F4, ord(ch))
    host.write(0xA7F3, 0x02)                 # open for writing
    for b in b"10 PRINT 1\r":
        host.write(0xA7F2, b)
    host.write(0xA7F3, 0x00)                 # close
    assert (tmp_path / "PROG.tap").read_bytes() == b"10 PRINT 1\r"
    for ch in "PROG":
        host.write(0xA7F4, ord(ch))
    host.write(0xA7F3, 0x01)
    assert host.read(0xA7F3) & 1 == 0
    data = bytes(host.read(0xA7F2) for _ in range(12))
    assert data == b"10 PRINT 1\r\x1a"       # $1A after the end


def test_tape_open_of_a_missing_file_fails(tmp_path):
    host = HostPort(tape=TapeDeck(tmp_path))
    for ch in "NONE":
        host.write(0xA7F4, ord(ch))
    host.write(0xA7F3, 0x01)
    assert host.read(0xA7F3) & 1 == 1
    assert host.read(0xA7F2) == 0x1A
