"""The bus: regions (RAM, ROM, open bus, registers), page dispatch, the $10000 wrap, peek/poke."""
import pytest

from aim65.core.bus import OPEN_BUS, Bus, Region


class CountingDevice:
    def __init__(self):
        self.reads, self.writes = [], []

    def read(self, offset):
        self.reads.append(offset)
        return offset & 0xFF

    def write(self, offset, value):
        self.writes.append((offset, value))

    def peek(self, offset):
        return 0x42


def bus_with_ram(top=0x1000):
    bus = Bus()
    bus.map(Region(0, top - 1, "ram"))
    return bus


def test_ram_below_the_top_and_open_bus_above():
    bus = bus_with_ram()
    bus[0x0FFF] = 0x12
    assert bus[0x0FFF] == 0x12
    bus[0x1000] = 0x34                      # first byte past the RAM: lost
    assert bus[0x1000] == OPEN_BUS == 0xFF
    assert bus[0x9FFF] == 0xFF
    assert bus.readers[0x10] is None        # open bus reads through the fast path


def test_ram_starts_at_zero():
    bus = bus_with_ram()
    assert bus[0x0000] == 0 and bus[0x0FFF] == 0


def test_rom_is_write_protected_but_poke_patches_it():
    bus = Bus()
    bus.map(Region(0xE000, 0xFFFF, "rom", "monitor"), bytes(range(256)) * 32)
    bus[0xE005] = 0xFF
    assert bus[0xE005] == 5
    bus.poke(0xE005, 0x99)                  # loaders and debuggers may patch it
    assert bus[0xE005] == 0x99


def test_a_rom_must_fill_its_region():
    with pytest.raises(ValueError):
        Bus().map(Region(0xE000, 0xFFFF, "rom", "monitor"), bytes(100))


def test_registers_get_the_offset_of_their_mirrored_region_and_peek_has_no_side_effect():
    bus = Bus()
    dev = CountingDevice()
    bus.map(Region(0xA000, 0xA3FF, "io", "user VIA", dev, 0x0F))
    assert bus[0xA3F1] == 0x01
    bus[0xA01A] = 7
    assert dev.reads == [0x01] and dev.writes == [(0x0A, 7)]
    assert bus.peek(0xA000) == 0x42
    bus.poke(0xA000, 1)
    assert dev.reads == [0x01] and dev.writes == [(0x0A, 7)]


def test_a_page_shared_by_ram_and_registers_dispatches_on_the_low_byte():
    bus = Bus()
    dev = CountingDevice()
    bus.map(Region(0xA400, 0xA47F, "ram", "RIOT RAM"))
    bus.map(Region(0xA480, 0xA49F, "io", "RIOT", dev, 0x1F))
    bus[0xA410] = 0x5A
    assert bus[0xA410] == 0x5A and bus.ram[0xA410] == 0x5A     # plain storage, code can run there
    assert bus[0xA482] == 0x02 and dev.reads == [0x02]
    assert bus[0xA4A0] == 0xFF                                  # nothing behind it
    assert not bus.page_is_plain(0xA4)
    assert bus.region_at(0xA485).name == "RIOT" and bus.region_at(0xA4F0) is None


def test_word_read_at_ffff_wraps_to_zero():
    bus = bus_with_ram()
    bus.map(Region(0xFF00, 0xFFFF, "rom"), bytes(255) + b"\x34")
    bus[0x0000] = 0x12
    assert bus[0x10000] == 0x12
    assert bus[0xFFFF] | bus[0x10000] << 8 == 0x1234


def test_slices_and_load():
    bus = bus_with_ram()
    bus.load(0x0200, b"\x01\x02\x03")
    assert bus[0x0200:0x0203] == [1, 2, 3]
    assert bus.peek(0x1234) == 0xFF
