"""The bus: RAM, open bus, ROM protection, I/O page dispatch, the $10000 wrap, peek/poke."""
import pytest

from aim65.core.bus import Bus


class CountingDevice:
    def __init__(self):
        self.reads, self.writes = [], []

    def read(self, addr):
        self.reads.append(addr)
        return addr & 0xFF

    def write(self, addr, value):
        self.writes.append((addr, value))

    def peek(self, addr):
        return 0x42


def test_ram_below_the_top_and_open_bus_above():
    bus = Bus(ram_kib=4)
    bus[0x0FFF] = 0x12
    assert bus[0x0FFF] == 0x12
    bus[0x1000] = 0x34                      # first byte past 4 KiB: lost
    assert bus[0x1000] == 0x10              # reads give the address high byte
    assert bus[0x9FFF] == 0x9F


@pytest.mark.parametrize("kib", [1, 16, 40])
def test_ram_size(kib):
    bus = Bus(ram_kib=kib)
    top = kib * 1024
    bus[top - 1] = 0x55
    bus[top] = 0x55
    assert bus[top - 1] == 0x55
    assert bus[top] == top >> 8


@pytest.mark.parametrize("kib", [0, 41])
def test_ram_size_out_of_range(kib):
    with pytest.raises(ValueError):
        Bus(ram_kib=kib)


def test_rom_is_write_protected():
    bus = Bus()
    bus.map_rom(0xE000, bytes(range(256)) * 32)
    bus[0xE005] = 0xFF
    assert bus[0xE005] == 5
    bus.poke(0xE005, 0x99)                  # loaders and debuggers may patch it
    assert bus[0xE005] == 0x99


def test_device_pages_get_the_full_address_and_peek_has_no_side_effect():
    bus = Bus()
    dev = CountingDevice()
    bus.map_device(0xA0, 0xA4, dev.read, dev.write, dev)
    assert bus[0xA3F1] == 0xF1
    bus[0xA010] = 7
    assert dev.reads == [0xA3F1] and dev.writes == [(0xA010, 7)]
    assert bus.peek(0xA000) == 0x42
    bus.poke(0xA000, 1)
    assert dev.reads == [0xA3F1] and dev.writes == [(0xA010, 7)]


def test_word_read_at_ffff_wraps_to_zero():
    bus = Bus()
    bus.map_rom(0xFF00, bytes(255) + b"\x34")
    bus[0x0000] = 0x12
    assert bus[0x10000] == 0x12
    assert bus[0xFFFF] | bus[0x10000] << 8 == 0x1234


def test_slices_and_load():
    bus = Bus()
    bus.load(0x0200, b"\x01\x02\x03")
    assert bus[0x0200:0x0203] == [1, 2, 3]
    assert bus.peek(0x1234) == 0x12
