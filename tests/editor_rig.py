"""A bare 6502 running the new monitor ROM's text editor, with the monitor
routines it calls played in Python as the monitor reference describes them.

The machine: 4 KiB of RAM at $0000, RIOT RAM at $A400-$A47F, the ROM at
$E000; everything else reads $FF and ignores writes. When the CPU reaches an
entry point the editor calls (OUTPUT, RDRUB, CRCK, FROM, GCNT, ...), the rig
does what the reference says that routine does and returns as its RTS would.
Reaching any other address outside the editor's stretch is an error.

The terminal is modelled as in reference A1: the display driver's stream
(every character sent to it, bit 7 cleared, $0D and $8D as a newline, a
rubout as a backspace), the 20 display positions, and the printer lines. A
mini monitor prompt (`<`, key, `>`) lets whole conformance key files run:
E and T enter the editor, anything else ends the run.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from py65.devices.mpu6502 import MPU

from aim65.firmware.build import new_monitor_rom

RAM_TOP = 0x1000
RIOT_RAM = range(0xA400, 0xA480)
CR, LF, ESC, DEL, RUB = 0x0D, 0x0A, 0x1B, 0x7F, 0x08
RETURN_TO = 0xFFF0          # where a routine called with call() returns to

# RAM the editor and the played routines share (reference A12, page 0).
INFLG, OUTFLG, COUNT, S1, ADDR, CKSUM = 0xA412, 0xA413, 0xA419, 0xA41A, 0xA41C, 0xA41E
NOWLN, BOTLN, TEXT, END, STRING = 0xDF, 0xE1, 0xE3, 0xE5, 0xEB

# KEP's message table (reference A4), by offset.
MESSAGES = {0x00: "FROM=", 0x05: "TO=", 0x2A: "IN=", 0x2D: "OUT=",
            0x31: " MEM FAIL ", 0x6C: "EDITOR", 0x72: "END"}

# The routines of other parts of the ROM that the editor may call.
CALLED = ("OUTPUT OUTALL OUTDP1 INALL RDRUB READ CRLF CRLOW CRCK KEP FROM TO QM "
          "EQUAL PSL1 BLANK2 CLR LL WHEREI WHEREO GCNT DONE RCHEK PSLS MEMERR WRAX "
          "TTYTST COMIN DU11").split()


class MonitorExit(Exception):
    """The editor left for the monitor (COMIN, MEMERR, ESC in READ)."""

    def __init__(self, why: str):
        super().__init__(why)
        self.why = why


class OutOfKeys(Exception):
    """The editor waits for a key and none is left."""


class Memory(list):
    """64 KiB: RAM where the machine has it, $FF and no writes elsewhere."""

    def __init__(self, rom: bytes):
        super().__init__([0xFF] * 0x10000)
        for a in range(RAM_TOP):
            self[a] = 0
        for a in RIOT_RAM:
            self[a] = 0
        list.__setitem__(self, slice(0xE000, 0x10000), list(rom))

    def __setitem__(self, addr, value):
        if addr < RAM_TOP or 0xA400 <= addr < 0xA480:
            list.__setitem__(self, addr, value & 0xFF)


def glyph(code: int) -> str:
    """What the printer prints for a buffer byte: the glyph of bits 0-5."""
    c = code & 0x3F
    return chr(c + 0x40 if c < 0x20 else c)


@dataclass
class Terminal:
    """Display driver, display chips and printer as reference A1 describes them."""

    stream: list[str] = field(default_factory=list)
    line: list[int] = field(default_factory=lambda: [0x20] * 60)
    shown: list[str] = field(default_factory=lambda: [" "] * 20)
    curpo2: int = 0
    prbuf: list[int] = field(default_factory=lambda: [0x20] * 20)
    curpos: int = 0
    printed: list[str] = field(default_factory=list)

    def display(self, c: int) -> None:
        if c == 0x0D:
            self.stream.append("\n")
            self.curpo2 = 0
            self.shown = [" "] * 20
            return
        if c == 0x8D:
            self.stream.append("\n")
            if self.curpo2 < 20:
                self.shown[self.curpo2] = " "
            self.curpo2 = self.curpos = 0
            return
        self.stream.append(chr(c & 0x7F))
        if self.curpo2 >= 60:
            return
        self.line[self.curpo2] = c
        self.curpo2 += 1
        col = self.curpo2 - 1
        if col < 20:
            self.shown[col] = chr(c & 0x7F)
            if not c & 0x80:
                for i in range(col + 1, 20):
                    self.shown[i] = " "
        else:
            self.shown = [chr(b & 0x7F) for b in self.line[self.curpo2 - 20:self.curpo2]]

    def print_line(self) -> None:
        self.printed.append("".join(glyph(b) for b in self.prbuf).rstrip())

    def printer(self, c: int) -> None:
        if c == 0x0D:
            for i in range(self.curpos, 20):
                self.prbuf[i] = 0x20
            self.curpos = 0
            self.print_line()
            return
        if self.curpos == 20:
            self.print_line()
            self.curpos = 0
        self.prbuf[self.curpos] = c
        self.curpos += 1
        if not c & 0x80:
            for i in range(self.curpos, 20):
                self.prbuf[i] = 0x20

    def output(self, c: int) -> None:
        self.printer(c)
        self.display(c)

    def crck(self) -> None:
        if self.curpos:
            self.printer(CR)
        self.display(0x8D)

    def rubout(self) -> None:
        self.stream.append("\b")
        self.curpo2 -= 1
        col = self.curpo2
        if col < 20:
            self.line[col] = 0x20
            self.shown[col:] = [" "] * (20 - col)
        else:
            self.shown = [chr(b & 0x7F) for b in self.line[col - 20:col]]
        part = col - col % 20
        self.curpos = col - part
        self.prbuf = self.line[part:part + self.curpos] + [0x20] * (20 - self.curpos)

    def view(self, cursor: bool = False) -> str:
        """The 20 positions as the transcripts write them (`{XX}` outside $20-$7E)."""
        view = [ch if " " <= ch <= "~" else f"{{{ord(ch):02X}}}" for ch in self.shown]
        if cursor and self.curpo2 < 20:
            view[self.curpo2] = "^"
        return "".join(view)

    def text(self) -> str:
        return "".join(self.stream)


def key_codes(keys: str) -> list[int]:
    """A conformance key file's text -> key codes (the notation the editor tests need)."""
    names = {"RETURN": CR, "SPACE": 0x20, "ESC": ESC, "DEL": DEL}
    out, i = [], 0
    while i < len(keys):
        ch = keys[i]
        if ch == "{":
            j = keys.index("}", i)
            out.append(names[keys[i + 1:j]])
            i = j + 1
            continue
        out.append(CR if ch == "\n" else ord(ch))
        i += 1
    return out


def key_name(code: int) -> str:
    return {CR: "{RETURN}", 0x20: "{SPACE}", ESC: "{ESC}", DEL: "{DEL}"}.get(code, chr(code))


class EditorRig:
    """The editor of the new monitor ROM on a bare py65 CPU."""

    def __init__(self, keys: str | list[int] = ""):
        self.rom = new_monitor_rom()
        self.labels = self.rom.labels
        self.mem = Memory(self.rom.image)
        self.mpu = MPU(memory=self.mem)
        self.term = Terminal()
        self.keys = key_codes(keys) if isinstance(keys, str) else list(keys)
        self.key_log: list[str] = []        # display section: the display at each key wait
        self.tape_out: list[int] = []
        self.tape_in: list[int] = []
        self.tape_closed = 0
        self.rchek_calls = 0
        self.tty = False                      # the KB/TTY switch (TTYTST)
        self.esc_at_rchek: int | None = None  # ESC pressed at this RCHEK call (1 = first)
        self.mem[INFLG] = self.mem[OUTFLG] = CR
        lo, hi = self.labels["EDIT"], self.labels["MNEENT"]
        self.editor = range(lo, hi)
        self.traps = {self.labels[name]: getattr(self, "_" + name.lower()) for name in CALLED}
        self.calls: list[str] = []

    # ---- running ---------------------------------------------------------
    def word(self, addr: int) -> int:
        return self.mem[addr] | self.mem[addr + 1] << 8

    def set_word(self, addr: int, value: int) -> None:
        self.mem[addr] = value & 0xFF
        self.mem[addr + 1] = value >> 8

    def push(self, value: int) -> None:
        self.mem[0x100 + self.mpu.sp] = value
        self.mpu.sp = (self.mpu.sp - 1) & 0xFF

    def pull(self) -> int:
        self.mpu.sp = (self.mpu.sp + 1) & 0xFF
        return self.mem[0x100 + self.mpu.sp]

    def flag(self, mask: int, on: bool) -> None:
        self.mpu.p = (self.mpu.p | mask) if on else (self.mpu.p & ~mask)

    def run_from(self, addr: int, limit: int = 20_000_000) -> None:
        """Run from addr until it returns to RETURN_TO (pushed first)."""
        self.push((RETURN_TO - 1) >> 8)
        self.push((RETURN_TO - 1) & 0xFF)
        self.mpu.pc = addr
        for _ in range(limit):
            pc = self.mpu.pc
            if pc == RETURN_TO:
                return
            trap = self.traps.get(pc)
            if trap is not None:
                name = trap.__name__[1:].upper()
                self.calls.append(name)
                if trap() is None:
                    lo = self.pull()
                    self.mpu.pc = ((self.pull() << 8) | lo) + 1
                continue
            if pc not in self.editor:
                raise AssertionError(f"the editor ran to ${pc:04X}")
            self.mpu.step()
        raise AssertionError("the editor did not finish")

    def call(self, name: str, a: int = 0, x: int = 0, y: int = 0) -> None:
        self.mpu.a, self.mpu.x, self.mpu.y = a, x, y
        self.run_from(self.labels[name])

    def enter(self, name: str) -> str:
        """Enter EDIT or REENTR as the monitor does; run until the editor
        leaves for the monitor or waits for a key that is not there."""
        try:
            self.run_from(self.labels[name])
        except MonitorExit as leave:
            return leave.why
        except OutOfKeys:
            return "end"
        raise AssertionError(f"{name} returned")

    def session(self) -> str:
        """Power-up output, then the monitor prompt: E and T enter the editor,
        any other key ends the run. Returns why it ended."""
        t = self.term
        t.output(CR)
        for ch in "  ROCKWELL AIM 65":
            t.output(ord(ch))
        t.output(CR)
        t.output(CR)
        while True:
            t.crck()
            t.output(0xBC)
            try:
                key = self.read_key(cursor=False)
            except OutOfKeys:
                return "end"
            if key != CR:
                t.output(key)
            t.output(ord(">"))
            if key not in (ord("E"), ord("T")):
                return "unknown"
            self.mem[INFLG] = self.mem[OUTFLG] = CR
            why = self.enter("EDIT" if key == ord("E") else "REENTR")
            if why == "end":
                return why

    # ---- the text ----------------------------------------------------------
    def text(self) -> bytes:
        """The text from TEXT up to and including its $00."""
        start, bot = self.word(TEXT), self.word(BOTLN)
        return bytes(self.mem[start:bot + 1])

    def lines(self) -> list[str]:
        body = self.text()
        assert body.endswith(b"\x00"), body
        return [ln.decode() for ln in body[:-1].split(b"\r")[:-1]] if len(body) > 1 else []

    def current(self) -> int:
        """Index of the current line (len(lines) = past the end)."""
        start, now = self.word(TEXT), self.word(NOWLN)
        return self.mem[start:now].count(CR)

    def load_text(self, lines: list[str], start: int = 0x0200, end: int = 0x0400) -> None:
        body = b"".join(ln.encode() + b"\r" for ln in lines) + b"\x00"
        for i, b in enumerate(body):
            self.mem[start + i] = b
        self.set_word(TEXT, start)
        self.set_word(NOWLN, start)
        self.set_word(BOTLN, start + len(body) - 1)
        self.set_word(END, end)

    # ---- keys ------------------------------------------------------------
    def read_key(self, cursor: bool) -> int:
        view = self.term.view(cursor)
        if not self.keys:
            self.key_log.append(f"|{view}| (end)")
            raise OutOfKeys
        key = self.keys.pop(0)
        self.key_log.append(f"|{view}| {key_name(key)}")
        if key == ESC:
            self.escape()
        return key & 0x7F

    def escape(self) -> None:
        """READ's ESC (reference A1): devices to the terminal, the printer
        buffer printed, pointers 0, one space, pointers 0, the monitor."""
        t = self.term
        self.mem[INFLG] = self.mem[OUTFLG] = CR
        t.print_line()
        t.curpo2 = t.curpos = 0
        t.output(0x20)
        t.curpo2 = t.curpos = 0
        raise MonitorExit("esc")

    def display_section(self) -> str:
        return "\n".join(self.key_log) + "\n"

    def transcript(self) -> str:
        """The three sections of a conformance transcript."""
        printed = "".join(line + "\n" for line in self.term.printed)
        return (self.term.text() + "\n=== printer ===\n" + printed
                + "=== display ===\n" + self.display_section())

    # ---- the monitor routines, as the reference describes them -------------
    def out(self, c: int) -> None:
        self.term.output(c)

    def outall(self, c: int) -> None:
        dev = self.mem[OUTFLG]
        if dev == ord("X"):
            return
        if dev == ord("P"):
            self.term.printer(c)
        elif dev == ord("T"):
            self.tape_out.append(c)
        else:
            self.out(c)

    def text_out(self, s: str) -> None:
        for ch in s:
            self.out(ord(ch))

    def rdrub(self) -> int:
        while True:
            key = self.read_key(cursor=True)
            if key in (DEL, RUB):
                if self.mpu.y > 0:
                    self.mpu.y -= 1
                    self.term.rubout()
                continue
            if key != CR:
                self.out(key)
            return key

    def echo_key(self) -> int:
        """One key with cursor, echoed unless RETURN (REDOUT)."""
        key = self.read_key(cursor=True)
        if key != CR:
            self.out(key)
        return key

    def _output(self):
        self.out(self.mpu.a)

    def _outall(self):
        self.outall(self.mpu.a)

    def _outdp1(self):
        self.term.display(self.mpu.a)

    def _inall(self):
        if self.mem[INFLG] == ord("T"):
            self.mpu.a = self.tape_in.pop(0)
        else:
            self.mpu.a = self.rdrub()

    def _rdrub(self):
        self.mpu.a = self.rdrub()

    def _read(self):
        self.mpu.a = self.read_key(cursor=False)

    def _crlf(self):
        self.outall(CR)

    def _crlow(self):
        self.out(CR)

    def _crck(self):
        self.term.crck()

    def _kep(self):
        text = MESSAGES[self.mpu.y]
        self.text_out(text)
        self.mpu.y += len(text)

    def _addne(self, prompt: str):
        self.text_out(prompt)
        typed: list[int] = []
        while True:
            key = self.read_key(cursor=True)
            if key in (DEL, RUB):
                if typed:
                    typed.pop()
                    self.term.rubout()
                continue
            if key == CR:
                break
            self.out(key)
            if key == 0x20:
                break
            typed.append(key)
            if len(typed) == 11:
                break
        if not typed:
            self.set_word(ADDR, 0x0200)
            self.mem[CKSUM] = 2
            self.flag(MPU.CARRY, False)
            return
        digits = "".join(chr(c) for c in typed[-4:]).rjust(4, "0")
        try:
            value = int(digits, 16)
        except ValueError:
            for ch in " ERROR      ":
                self.out(ord(ch) | 0x80)
            self.term.crck()
            self.flag(MPU.CARRY, True)
            return
        self.set_word(ADDR, value)
        self.mem[CKSUM] = 0
        self.flag(MPU.CARRY, False)

    def _from(self):
        self._addne("FROM=")

    def _to(self):
        self._addne("TO=")

    def _qm(self):
        self.out(ord("?"))

    def _equal(self):
        self.out(ord("="))

    def _psl1(self):
        self.out(ord("/"))

    def _blank2(self):
        self.text_out("  ")

    def _clr(self):
        self.term.curpo2 = self.term.curpos = 0

    def _ll(self):
        self.mem[INFLG] = self.mem[OUTFLG] = CR

    def _wherei(self):
        self.text_out("IN=")
        self.mem[INFLG] = self.echo_key()

    def _whereo(self):
        self.text_out("OUT=")
        key = self.echo_key()
        self.mem[OUTFLG] = key
        if key == ord("P"):
            self.term.printer(CR)       # prints the pending line
        elif key not in (ord("T"), ord("U"), ord("K")):
            self.out(CR)                # CRLOW (the terminal and X)

    def _gcnt(self):
        first = self.echo_key()
        hexd = "0123456789ABCDEF"
        if chr(first) in hexd:
            second = self.echo_key()
            count = int(chr(first) + chr(second), 16) if chr(second) in hexd else second ^ 0x0C
        elif first == ord("."):
            count = 0x2C
        else:
            count = first ^ 0x0C
        self.mem[COUNT] = count

    def _done(self):
        count = self.mem[COUNT]
        if count != 0x2C:
            value = (count >> 4) * 10 + (count & 0x0F)
            value = (value - 1) % 100
            count = (value // 10) << 4 | value % 10
            self.mem[COUNT] = count
        self.flag(MPU.ZERO, count == 0)

    def _rchek(self):
        self.rchek_calls += 1
        if self.esc_at_rchek == self.rchek_calls:
            self.escape()

    def _psls(self):
        self.term.rubout()

    def _memerr(self):
        self.term.crck()
        addr = self.word(ADDR) + self.mpu.y
        self.text_out(f" MEM FAIL {addr:04X}")
        raise MonitorExit("memfail")

    def _wrax(self):
        for ch in f"{self.mpu.a:02X}{self.mpu.x:02X}":
            self.outall(ord(ch))

    def _ttytst(self):
        self.flag(MPU.ZERO, self.tty)

    def _comin(self):
        raise MonitorExit("comin")

    def _du11(self):
        self.tape_closed += 1
        self.out(CR)                    # DU13: CRLOW, both devices the terminal
        self.mem[INFLG] = self.mem[OUTFLG] = CR
