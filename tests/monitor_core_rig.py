"""The real machine with our monitor ROM, for every monitor test.

`CoreRig` builds an AIM 65 from a `MachineConfig`: the monitor ROM
(aim65/firmware/monitor/), the keyboard matrix and its typist, the display
chips, the thermal print head and the two cassette decks on the system VIA,
the RUN/STEP switch following `{STEP}`/`{RUN}`; optionally our BASIC and a
teletype. Nothing of the monitor is played in Python: every routine a test
reaches is the ROM's. It can:
  - boot cold (the genuine power-up: greeting, printer on) or warm with the
    printer off (the monitor RAM preset as a cold start leaves it, but PRIFLG
    0), which skips the slow printed lines of the greeting;
  - type keys in the monitor notation and run until the next key wait;
  - call one routine as a subroutine (`call`) with given registers and stop
    when it returns, to check an entry point's contract;
  - show what the machine did: the display stream, the display, the paper,
    the lines the firmware asked to print, the entries of chosen routines in
    order, the stores made while recording, the teletype's line.

Printing a line takes the print head about 250 ms of machine time, so tests
keep PRIFLG off unless the paper is what they check. `print_requests` is the
cheap view: every time the firmware asks for its printer buffer to be printed
(it always does through IPST, which prints only if PRIFLG bit 7 is set), the
buffer as the head would print it. With the printer on, the paper is exactly
these lines.
"""
from __future__ import annotations

from contextlib import contextmanager

from aim65.config import MachineConfig
from aim65.devices.teletype import CPU_HZ, Teletype
from aim65.firmware.build import monitor_rom
from aim65.firmware.entries import MONITOR_RAM
from aim65.frontend.scripted import end_label
from aim65.machine import Machine

RUN_LIMIT = 200_000_000
SENTINEL = 0x0F00              # a RAM address the routine under test returns to
NMIV2 = MONITOR_RAM["NMIV2"]
PRIFLG = MONITOR_RAM["PRIFLG"]
IBUFM = MONITOR_RAM["IBUFM"]
CNTH30, CNTL30 = MONITOR_RAM["CNTH30"], MONITOR_RAM["CNTL30"]
FLAG_C, FLAG_Z, FLAG_D, FLAG_V = 0x01, 0x02, 0x08, 0x40
RIOT_RAM = range(0xA400, 0xA480)


def rom():
    return monitor_rom()


def label(name: str) -> int:
    """The address of a label of the monitor ROM."""
    return rom().labels[name.upper()]


def printed_text(codes) -> str:
    """What the printer prints for buffer bytes: the glyph of bits 0-5 of each
    ($00-$1F print as $40-$5F), trailing spaces removed (reference A1)."""
    return "".join(chr(c & 0x3F | (0x40 if not c & 0x20 else 0)) for c in codes).rstrip()


def tty_bit_count(baud: float) -> int:
    """CNTH30/CNTL30 as the reset's BAUD leaves them for a terminal at `baud` when its
    quirk does not strike: the start bit as BAUD's loops time it, less 44 (reference B6)."""
    return round(CPU_HZ / baud) + 4 - 44


class CoreRig:
    """One AIM 65 with our monitor (see the module docstring); `m` is the Machine."""

    def __init__(self, *, printer: bool = True, basic: bool = False, step: bool = False,
                 ram_kib: int = 4) -> None:
        config = MachineConfig(step=step, ram_kib=ram_kib, printer=printer)
        if basic:
            from basic.build import with_our_basic
            config = with_our_basic(config)
        self.m = m = Machine(config)
        self.head = m.printer                            # the print head on the system VIA
        self.tapes = m.cassettes                         # the two decks on the system VIA
        m.set_stop_on_open_bus(True)
        m.poke(SENTINEL, 0xEA)                          # NOP
        m.add_fetch_hook(SENTINEL, self._returned)
        m.add_fetch_hook(label("IPST"), self._print_requested)
        self.print_requests: list[str] = []
        self.teletype: Teletype | None = None
        self._tty_free_at = self._tty_last_start = float("-inf")   # see send
        self.reason: str | None = None

    # -- running ------------------------------------------------------------

    def _returned(self, pc: int) -> bool:
        # stop after the NOP there, letting the other hooks at this address run (the
        # typist releases a key when GETKY returns)
        self.m.scheduler.request_stop("returned")
        return False

    def run(self, limit: int = RUN_LIMIT) -> str:
        self.reason = self.m.run(limit)
        return self.reason

    def idle(self, cycles: int) -> None:
        """Let the machine run a loop of its own (JMP to itself, after SENTINEL) for cycles."""
        loop = SENTINEL + 1
        self.load(loop, [0x4C, loop & 0xFF, loop >> 8])
        self.m.cpu.pc = loop
        assert self.run(cycles) == "limit"

    def keys(self, notation: str, limit: int = RUN_LIMIT) -> str:
        """Type keys (monitor notation) and run until a key wait with none left."""
        self.m.type_keys(notation)
        return self.run(limit)

    def cold_boot(self) -> str:
        """Power up as the conformance machine does and run to the first key wait."""
        return self.run()

    def warm_boot(self, priflg: int = 0x00) -> str:
        """Preset the monitor RAM as a cold start leaves it but with PRIFLG = priflg,
        so RESET takes the warm path (no printed greeting with the printer off)."""
        table = rom().labels["RAMTAB"]
        image = rom().image
        for i in range(21):
            self.m.poke(NMIV2 + i, image[table - 0xE000 + i])
        self.m.poke(PRIFLG, priflg)
        return self.run()

    def call(self, routine, a: int = 0, x: int = 0, y: int = 0, p: int = 0x20,
             keys: str = "", limit: int = RUN_LIMIT) -> str:
        """Call a routine (label or address) with these registers; run until it returns
        to SENTINEL (reason "returned") or something else stops the machine."""
        m, cpu = self.m, self.m.cpu
        if keys:
            m.type_keys(keys)
        address = label(routine) if isinstance(routine, str) else routine
        cpu.sp = 0xFF
        ret = SENTINEL - 1
        m.poke(0x1FF, ret >> 8)
        m.poke(0x1FE, ret & 0xFF)
        cpu.sp = 0xFD
        cpu.a, cpu.x, cpu.y, cpu.p = a, x, y, p | 0x20
        cpu.pc = address
        return self.run(limit)

    # -- memory ----------------------------------------------------------------

    @property
    def cpu(self):
        return self.m.cpu

    def peek(self, addr: int) -> int:
        return self.m.peek(addr)

    def poke(self, addr: int, value: int) -> None:
        self.m.poke(addr, value)

    def load(self, addr: int, data) -> None:
        """Put bytes into memory from addr on."""
        for i, b in enumerate(data):
            self.m.poke(addr + i, b)

    def memory(self, addr: int, n: int) -> list[int]:
        return [self.m.peek(addr + i) for i in range(n)]

    def word(self, addr: int) -> int:
        """The 16-bit value at addr, low byte first."""
        return self.m.peek(addr) | self.m.peek(addr + 1) << 8

    def set_word(self, addr: int, value: int) -> None:
        self.m.poke(addr, value & 0xFF)
        self.m.poke(addr + 1, value >> 8 & 0xFF)

    # -- what the machine showed ---------------------------------------------

    @property
    def stream(self) -> str:
        """The display stream so far (conformance form: bit 7 off, CRs as newlines)."""
        return self.m.transcript

    @property
    def raw_stream(self) -> bytes:
        return bytes(self.m.stream.raw)

    def clear_stream(self) -> None:
        self.m.clear_transcript()

    @property
    def display(self) -> str:
        """The 20 display positions as the DL1416 chips hold them."""
        return self.m.display.transcript_text

    @property
    def display_lines(self) -> list[str]:
        """The display at every key event, as the transcripts' third section writes it."""
        return self.m.typist.lines

    @property
    def paper(self) -> list[str]:
        """The printed lines, trailing spaces removed."""
        return self.head.text().splitlines()

    def _print_requested(self, pc: int) -> bool:
        self.print_requests.append(printed_text(self.memory(IBUFM, 20)))
        return False

    def transcript(self) -> str:
        """The three sections of a conformance transcript."""
        m = self.m
        display = "".join(line + "\n" for line in m.typist.lines)
        display += f"|{m.display.transcript_text}| {end_label(self.reason or 'keywait')}\n"
        return f"{m.transcript}\n=== printer ===\n{self.head.text()}=== display ===\n{display}"

    def watch(self, *names: str) -> list[str]:
        """From now on, the names of these routines each time one is entered, in order."""
        entered: list[str] = []
        for name in names:
            self.m.add_fetch_hook(label(name), lambda pc, name=name: entered.append(name) and False)
        return entered

    @contextmanager
    def recording_stores(self):
        """Within the block, every CPU store into RAM (from $0000 up to the RAM top, and
        the RIOT RAM) as (address, PC after the storing opcode)."""
        bus, cpu = self.m.bus, self.m.cpu
        ram, stores, top = bus.ram, [], self.m.ram_kib * 1024
        pages = [*range(top >> 8), RIOT_RAM.start >> 8]
        saved = {page: bus.writers[page] for page in pages}

        def recorder(write):
            def store(addr, value):
                if addr < top or addr in RIOT_RAM:
                    stores.append((addr, cpu.pc))
                if write is None:
                    ram[addr] = value
                else:
                    write(addr, value)
            return store

        for page, write in saved.items():
            bus.writers[page] = recorder(write)
        try:
            yield stores
        finally:
            for page, write in saved.items():
                bus.writers[page] = write

    # -- the teletype ------------------------------------------------------------

    def attach_teletype(self, baud: float = 1200, switch: str = "KB",
                        wait_stops: bool = True) -> Teletype:
        """A teletype on the TTY lines (machine.teletype) with the bit time set for its rate,
        as the reset on TTY measures it. With wait_stops, the machine also stops
        ("ttywait") when GETTTY waits for a character and none is on its way (`send`)."""
        tty = self.teletype = self.m.teletype = Teletype(self.m.system_via, self.m.scheduler,
                                                         baud=baud, switch=switch)
        self.poke(CNTH30, tty_bit_count(baud) >> 8)
        self.poke(CNTL30, tty_bit_count(baud) & 0xFF)
        if wait_stops:
            self.m.add_fetch_hook(label("GETTTY"), self._tty_wait)
        return tty

    def _tty_wait(self, pc: int) -> bool:
        # no start bit can come once the last one sent has begun
        if self.m.scheduler.now >= self._tty_last_start + self.teletype.bit_cycles / 2:
            self.m.scheduler.request_stop("ttywait")
            return True
        return False

    def send(self, text: bytes | str, limit: int = RUN_LIMIT) -> str:
        """The teletype types text, each character when GETTTY waits for one (as a
        person types: the monitor echoes a character before it reads the next);
        run until the next wait with nothing left to type."""
        tty = self.teletype
        frame = (1 + tty.data_bits + tty.stop_bits + tty.char_gap) * tty.bit_cycles
        data = text.encode("latin-1") if isinstance(text, str) else bytes(text)
        reason = "ttywait"
        for byte in data:
            self._tty_last_start = max(self.m.scheduler.now, self._tty_free_at)
            self._tty_free_at = self._tty_last_start + frame
            tty.send(bytes([byte]))
            reason = self.run(limit)
            if reason != "ttywait":
                break
        return reason
