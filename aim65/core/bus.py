"""The address bus: RAM, ROMs, open bus and I/O, dispatched per 256-byte page.

The CPU sees a `Bus` as its memory. What sits where is given as regions (RAM,
ROM, open bus, a device's registers with their mirroring), from which the bus
builds three page tables:

- `readers` / `writers`: per page, `None` means plain storage in `ram` (the
  fast path: one list index), otherwise a function of the address. ROM pages get
  a writer that drops the write. Open bus reads $FF (its backing store holds
  $FF, so it reads through the fast path too) and drops writes. A page shared by
  several regions (the RIOT's RAM and registers in $A400-$A4FF) gets a function
  that dispatches on the low byte.
- `fetchers`: per page, how the CPU fetches an opcode. `None` means from `ram`
  with the operand bytes after it (the fast path); the machine installs a
  function where something must happen at an opcode fetch (a hook at an entry
  point, the STEP switch's NMI, code running from a device's registers), see
  `aim65/machine.py`.

A device is given the register offset (address minus the region's start, masked
by its mirror mask), the same way for every chip.

The tables have 257 entries: py65's WordAt reads `addr + 1` without masking, so
a word read at $FFFF asks for $10000, which page 256 wraps back to $0000.

Read and write side effects are the devices' business; `peek`/`poke` bypass
them (for debuggers and loaders).
"""
from __future__ import annotations

from dataclasses import dataclass

PAGES = 257
OPEN_BUS = 0xFF


def _drop_write(addr: int, value: int) -> None:
    pass


def _open_read(addr: int) -> int:
    return OPEN_BUS


@dataclass(frozen=True)
class Region:
    """start..end inclusive; kind "ram", "rom", "open" or "io" (then device and mask)."""

    start: int
    end: int
    kind: str
    name: str = ""
    device: object = None
    mask: int = 0xFFFF

    def __contains__(self, addr: int) -> bool:
        return self.start <= addr <= self.end


class Bus:
    """64 KiB of address space; `bus[addr]` reads and writes as the CPU does."""

    def __init__(self) -> None:
        self.ram = [OPEN_BUS] * 0x10001         # open bus until something is mapped
        self.readers: list = [None] * PAGES
        self.writers: list = [_drop_write] * PAGES
        self.fetchers: list = [None] * PAGES
        self.regions: list[Region] = []
        self._page_regions: list[list[Region]] = [[] for _ in range(256)]
        self.readers[256] = self._wrap_read
        self.writers[256] = self._wrap_write
        self.rom_patch_listeners: list = []     # callback(addr) after a poke into ROM storage

    # -- building the map -------------------------------------------------

    def map(self, region: Region, image: bytes | None = None) -> None:
        """Put a region on the bus (later regions replace earlier ones where they overlap)."""
        if region.kind == "rom":
            if image is None or len(image) != region.end - region.start + 1:
                raise ValueError(f"{region.name}: the image must fill ${region.start:04X}-${region.end:04X}")
            self.ram[region.start:region.end + 1] = list(image)
        elif region.kind == "open":
            self.ram[region.start:region.end + 1] = [OPEN_BUS] * (region.end - region.start + 1)
        elif region.kind == "ram":
            self.ram[region.start:region.end + 1] = [0] * (region.end - region.start + 1)
        self.regions = [r for r in self.regions if not (r.start >= region.start and r.end <= region.end)]
        self.regions.append(region)
        for page in range(region.start >> 8, (region.end >> 8) + 1):
            self._page_regions[page] = [r for r in self._page_regions[page]
                                        if not (r.start >= region.start and r.end <= region.end)]
            self._page_regions[page].append(region)
            self._build_page(page)

    def region_at(self, addr: int) -> Region | None:
        """The region that decodes addr (the last mapped wins), None if nothing does (open bus)."""
        for region in reversed(self._page_regions[(addr & 0xFFFF) >> 8]):
            if addr in region:
                return region
        return None

    def page_is_plain(self, page: int) -> bool:
        """Whether a whole page is RAM or ROM, so code there can run from the backing store."""
        regions = self._page_regions[page]
        lo, hi = page << 8, (page << 8) | 0xFF
        return any(r.kind in ("ram", "rom") and r.start <= lo and r.end >= hi for r in regions)

    def _build_page(self, page: int) -> None:
        lo, hi = page << 8, (page << 8) | 0xFF
        whole = [r for r in self._page_regions[page] if r.start <= lo and r.end >= hi]
        if whole and whole[-1] is self._page_regions[page][-1]:
            self.readers[page], self.writers[page] = self._handlers(whole[-1])
            return
        # a page shared by several regions: dispatch on the low byte
        readers = [_open_read] * 256
        writers = [_drop_write] * 256
        for region in self._page_regions[page]:
            rd, wr = self._handlers(region)
            rd = rd or self.ram.__getitem__
            wr = wr or self.ram.__setitem__
            for addr in range(max(lo, region.start), min(hi, region.end) + 1):
                readers[addr & 0xFF] = rd
                writers[addr & 0xFF] = wr

        def read(addr, _table=readers):
            return _table[addr & 0xFF](addr)

        def write(addr, value, _table=writers):
            _table[addr & 0xFF](addr, value)

        self.readers[page], self.writers[page] = read, write

    def _handlers(self, region: Region):
        """(reader, writer) of one region; None = plain storage."""
        if region.kind == "ram":
            return None, None
        if region.kind in ("rom", "open"):
            return None, _drop_write
        device, start, mask = region.device, region.start, region.mask
        dev_read, dev_write = device.read, device.write

        def read(addr):
            return dev_read((addr - start) & mask)

        def write(addr, value):
            dev_write((addr - start) & mask, value)

        return read, write

    # -- CPU access (with device side effects) ----------------------------

    def __getitem__(self, addr):
        if isinstance(addr, slice):
            return [self[a] for a in range(*addr.indices(0x10000))]
        rd = self.readers[addr >> 8]
        if rd is None:
            return self.ram[addr]
        return rd(addr)

    def __setitem__(self, addr, value) -> None:
        wr = self.writers[addr >> 8]
        if wr is None:
            self.ram[addr] = value
        else:
            wr(addr, value & 0xFF)

    def __len__(self) -> int:
        return 0x10000

    def _wrap_read(self, addr: int) -> int:
        return self[addr & 0xFFFF]

    def _wrap_write(self, addr: int, value: int) -> None:
        self[addr & 0xFFFF] = value

    # -- debugger access (no side effects) --------------------------------

    def peek(self, addr: int) -> int:
        """The byte at addr as the CPU would read it, without device side effects.

        Registers give the device's `peek(offset)` if it has one, else 0.
        """
        addr &= 0xFFFF
        region = self.region_at(addr)
        if region is None or region.kind != "io":
            return self.ram[addr]
        peek = getattr(region.device, "peek", None)
        return peek((addr - region.start) & region.mask) & 0xFF if peek is not None else 0

    def poke(self, addr: int, value: int) -> None:
        """Store into RAM or ROM storage (loaders may patch ROM); registers and open bus are ignored."""
        addr &= 0xFFFF
        region = self.region_at(addr)
        if region is not None and region.kind in ("ram", "rom"):
            self.ram[addr] = value & 0xFF
            if region.kind == "rom":
                for listener in self.rom_patch_listeners:
                    listener(addr)

    def load(self, addr: int, data: bytes) -> None:
        for i, b in enumerate(data):
            self.poke(addr + i, b)

    def low_pages_hooked(self) -> bool:
        """Whether something (a debugger's watch) hooks page 0 or 1, which the CPU's
        fast paths would otherwise reach directly."""
        r, w = self.readers, self.writers
        return r[0] is not None or r[1] is not None or w[0] is not None or w[1] is not None
