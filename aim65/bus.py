"""The AIM-65 address bus: RAM, ROMs, open bus and I/O pages, dispatched per 256-byte page.

The CPU sees a `Bus` as its memory. Each page has a reader and a writer; `None`
means plain storage in `ram` (the fast path: one list index). RAM and the ROMs
live in the same list, ROM pages get a writer that drops the write. Pages with
nothing on them read the address's high byte (open bus: the 6502 leaves the last
byte of the address on the data lines) and drop writes; their backing store is
filled with that value, so they read through the fast path too.

The tables have 257 entries: py65's WordAt reads `addr + 1` without masking, so
a word read at $FFFF asks for $10000, which page 256 wraps back to $0000.

Read and write side effects are the devices' business; `peek`/`poke` bypass them
(for debuggers and loaders).
"""
from __future__ import annotations

PAGES = 257
RAM_TOP_MAX = 0xA000


def _drop_write(addr: int, value: int) -> None:
    pass


class Bus:
    """64 KiB of address space; `bus[addr]` reads and writes as the CPU does."""

    def __init__(self, ram_kib: int = 4) -> None:
        if not 1 <= ram_kib <= 40:
            raise ValueError(f"RAM must be 1..40 KiB, not {ram_kib}")
        self.ram_top = ram_kib * 1024
        self.ram = [0] * 0x10001
        self.readers: list = [None] * PAGES
        self.writers: list = [None] * PAGES
        # what each page holds, for peek/poke and the debugger's memory map
        self.page_kind = ["ram"] * PAGES
        self._devices: list = [None] * PAGES
        self.map_unmapped(self.ram_top >> 8, 0x100)
        self.readers[256] = self._wrap_read
        self.writers[256] = self._wrap_write
        self.page_kind[256] = "wrap"

    # -- building the map -------------------------------------------------

    def map_unmapped(self, first_page: int, end_page: int) -> None:
        for p in range(first_page, end_page):
            # the backing store holds the open-bus value, so reads take the fast path
            self.ram[p << 8:(p + 1) << 8] = [p] * 256
            self.readers[p] = None
            self.writers[p] = _drop_write
            self.page_kind[p] = "unmapped"
            self._devices[p] = None

    def map_rom(self, origin: int, image: bytes) -> None:
        if origin & 0xFF or len(image) & 0xFF:
            raise ValueError("ROMs are mapped in whole pages")
        self.ram[origin:origin + len(image)] = list(image)
        for p in range(origin >> 8, (origin + len(image)) >> 8):
            self.readers[p] = None
            self.writers[p] = _drop_write
            self.page_kind[p] = "rom"
            self._devices[p] = None

    def map_device(self, first_page: int, end_page: int, read, write, device=None) -> None:
        """Pages first_page..end_page-1 go to read(addr)/write(addr, value)."""
        for p in range(first_page, end_page):
            self.readers[p] = read
            self.writers[p] = write
            self.page_kind[p] = "io"
            self._devices[p] = device

    def map_ram(self, first_page: int, end_page: int) -> None:
        for p in range(first_page, end_page):
            self.readers[p] = None
            self.writers[p] = None
            self.page_kind[p] = "ram"
            self._devices[p] = None

    def low_pages_hooked(self) -> bool:
        """Whether something (a debugger's watch) hooks page 0 or 1, which the CPU's
        fast paths would otherwise reach directly."""
        r, w = self.readers, self.writers
        return r[0] is not None or r[1] is not None or w[0] is not None or w[1] is not None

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

        I/O pages give the device's `peek(addr)` if it has one, else 0.
        """
        addr &= 0xFFFF
        page = addr >> 8
        kind = self.page_kind[page]
        if kind in ("ram", "rom"):
            return self.ram[addr]
        if kind == "unmapped":
            return page
        dev = self._devices[page]
        peek = getattr(dev, "peek", None)
        return peek(addr) & 0xFF if peek is not None else 0

    def poke(self, addr: int, value: int) -> None:
        """Store into RAM or ROM storage (loaders may patch ROM); I/O and unmapped are ignored."""
        addr &= 0xFFFF
        if self.page_kind[addr >> 8] in ("ram", "rom"):
            self.ram[addr] = value & 0xFF

    def load(self, addr: int, data: bytes) -> None:
        for i, b in enumerate(data):
            self.poke(addr + i, b)
