"""The new monitor ROM's object, device, tape and TTY code on the CPU, with the
system VIA, the cassette decks and the teletype at its pins, and the entry points of
the rest of the monitor (the core: terminal, display and printer drivers, hex I/O,
address entry, the command loop) modelled in Python after the reference (A1-A5).

It runs a conformance `.keys` text and gives the three-section transcript, so the
object commands can be checked against the genuine transcripts before the core's
6502 code exists. Only what those cases need is modelled: no ESC, no RCHEK pauses,
the M / SPACE / `/` commands and the prompt loop; L, D, 3, 1 and 2 run in the ROM.
A Python model may call ROM routines (`call`), and ROM code calls the models by
JSR to their entry addresses (a trap runs the model, then an RTS)."""
from __future__ import annotations

import re

from aim65.core.bus import Bus, Region
from aim65.core.cpu import CPU
from aim65.devices.cassette import CassetteDecks
from aim65.firmware.build import monitor_rom
from aim65.core.irq import IrqLine
from aim65.core.scheduler import Scheduler
from aim65.devices.via6522 import VIA6522

CR, SPACE = 0x0D, 0x20
CARRY, ZERO, DECIMAL = 0x01, 0x02, 0x08
SENTINEL = 0xDFF0           # return address of Python -> ROM calls (nothing is there)

# RAM (reference A12)
TSPEED, GAP, NPUL, TIMG = 0xA408, 0xA409, 0xA40A, 0xA40B
PRIFLG, INFLG, OUTFLG = 0xA411, 0xA412, 0xA413
CURPO2, CURPOS, ADDR, CKSUM, SAVS = 0xA415, 0xA416, 0xA41C, 0xA41E, 0xA424
HEXBUF, DIBUFF, IBUFM = 0xA429, 0xA438, 0xA460

# the message table KEP prints from (reference A4), bit 7 ends a message
MESSAGES = {
    0x00: "FROM=", 0x05: "TO=", 0x08: " **** PS AA XX YY SS", 0x1C: "MORE?", 0x21: "ON ",
    0x24: "OFF", 0x27: "BRK", 0x2A: "IN=", 0x2D: "OUT=", 0x31: " MEM FAIL ",
    0x3B: " PRINTER DOWN", 0x48: " SRCH", 0x4D: " F=", 0x50: "T=", 0x5F: "A=", 0x61: "BLK= ",
    0x6C: "EDITOR", 0x72: "END",
}
RAW_MESSAGES = {0x52: " ERROR      ", 0x66: " LOAD"}     # all bit 7, ended by ';'


def message_table() -> bytes:
    table = bytearray(0x75)
    for offset, text in MESSAGES.items():
        data = text.encode()
        if offset != 0x48:              # ' SRCH' runs on into ' F='
            data = data[:-1] + bytes([data[-1] | 0x80])
        table[offset:offset + len(data)] = data
    for offset, text in RAW_MESSAGES.items():
        data = bytes(b | 0x80 for b in text.encode()) + b";"
        table[offset:offset + len(data)] = data
    return bytes(table)


KEY_NAMES = {"RETURN": CR, "SPACE": SPACE, "ESC": 0x1B, "DEL": 0x7F, "F1": 0x5B, "F2": 0x5D, "F3": 0x5E}


def parse_keys(text: str) -> list[tuple[str, int | None]]:
    """A .keys text as (notation, code) events; REWIND has code None."""
    events = []
    for m in re.finditer(r"\{([A-Z0-9 -]+)\}|(.)", text, re.S):
        if m.group(1) is not None:
            name = m.group(1)
            if name == "REWIND":
                events.append(("{REWIND}", None))
            elif name in KEY_NAMES:
                events.append(("{" + name + "}", KEY_NAMES[name]))
            else:
                raise ValueError(f"the rig does not model {{{name}}}")
        else:
            ch = m.group(2)
            if ch == "\n":
                events.append(("{RETURN}", CR))
            elif ch == " ":
                events.append(("{SPACE}", SPACE))
            else:
                events.append((ch, ord(ch)))
    return events


class Stop(Exception):
    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


class MonitorRig:
    """The ROM with the core modelled. `decks` and `via` are the real models."""

    def __init__(self, keys: str = "", ram_kib: int = 4) -> None:
        rom = monitor_rom()
        self.labels = rom.labels
        self.scheduler = Scheduler()
        self.irq = IrqLine(self.scheduler)
        self.bus = bus = Bus()                      # open bus reads $FF
        bus.map(Region(0, ram_kib * 1024 - 1, "ram", "RAM"))
        bus.map(Region(0xA400, 0xA47F, "ram", "RIOT RAM"))
        self.cpu = CPU(bus)
        self.scheduler.cpu = self.cpu
        self.via = VIA6522(self.scheduler, self.irq, name="system VIA")
        bus.map(Region(0xA800, 0xABFF, "io", "system VIA", self.via, 0x0F))
        self.via.set_input("B", 0x48, 0x48)         # PB3 = KB, PB6 idle
        bus.map(Region(0xE000, 0xFFFF, "rom", "monitor"), rom.image)
        bus.load(0xE000, message_table())
        self.decks = CassetteDecks(self.via, self.scheduler)
        self.events = parse_keys(keys)
        self.stream: list[str] = []
        self.printed: list[str] = []
        self.display_lines: list[str] = []
        self.shown = [SPACE] * 20
        self.end_reason: str | None = None
        self._no_crck = False
        self.traps = {self.labels[name]: getattr(self, "_" + name.lower()) for name in (
            "START", "COMIN", "OUTPUT", "OUTALL", "INALL", "CRCK", "CRLF", "CRLOW", "KEP", "KEPR",
            "REDOUT", "RED1", "CUREAD", "READ", "RDRUB", "PSLS", "HEX", "PACK", "NUMA", "NOUT",
            "WRAX", "ADDIN", "ADDNE", "FROM", "TO", "BLANK", "BLANK2", "QM", "EQUAL", "PSL1",
            "SEMI", "SADDR", "LDAY", "MEMERR", "CLR", "CLRCK", "RCHEK", "LL", "INLOW", "OUTLOW")}
        self.traps[SENTINEL] = self._run            # a marker: `_run` returns there
        self._cold_start()

    # ------------------------------------------------------------------ memory and CPU

    def mem(self, addr: int) -> int:
        return self.bus[addr & 0xFFFF]

    def store(self, addr: int, value: int) -> None:
        self.bus[addr & 0xFFFF] = value & 0xFF

    def _set_flag(self, flag: int, on: bool) -> None:
        self.cpu.p = (self.cpu.p | flag) if on else (self.cpu.p & ~flag & 0xFF)

    def _push(self, value: int) -> None:
        self.store(0x100 + self.cpu.sp, value)
        self.cpu.sp = (self.cpu.sp - 1) & 0xFF

    def _rts(self) -> None:
        cpu = self.cpu
        lo = self.mem(0x100 + ((cpu.sp + 1) & 0xFF))
        hi = self.mem(0x100 + ((cpu.sp + 2) & 0xFF))
        cpu.sp = (cpu.sp + 2) & 0xFF
        cpu.pc = ((hi << 8) | lo) + 1 & 0xFFFF
        cpu.processorCycles += 12

    def _run(self, until_sp: int | None = None) -> None:
        """Run until the PC reaches SENTINEL with S = until_sp (a finished `call`)."""
        cpu, traps, sched = self.cpu, self.traps, self.scheduler
        readers, ram = self.bus.readers, self.bus.ram
        instruct, cycletime, extracycles = cpu.instruct, cpu.cycletime, cpu.extracycles
        while True:
            if sched.stop_reason:
                raise Stop(sched.stop_reason)
            pc = cpu.pc
            handler = traps.get(pc)
            if handler is not None:
                if pc == SENTINEL:
                    if cpu.sp != until_sp:
                        raise RuntimeError("a ROM routine returned to the wrong level")
                    return
                handler()
                continue
            rd = readers[pc >> 8]
            op = ram[pc] if rd is None else rd(pc)
            cpu.pc = (pc + 1) & 0xFFFF
            cpu.excycles = 0
            cpu.addcycles = extracycles[op]
            instruct[op](cpu)
            cpu.pc &= 0xFFFF
            cpu.processorCycles += cycletime[op] + cpu.excycles
            if cpu.processorCycles >= sched.deadline:
                sched.run_due()

    def call(self, addr: int, a: int | None = None, x: int | None = None, y: int | None = None) -> int:
        """Call a ROM routine from a Python model; returns A."""
        cpu = self.cpu
        here = cpu.pc
        sp = cpu.sp
        self._push((SENTINEL - 1) >> 8)
        self._push((SENTINEL - 1) & 0xFF)
        if a is not None:
            cpu.a = a
        if x is not None:
            cpu.x = x
        if y is not None:
            cpu.y = y
        cpu.pc = addr
        self._run(until_sp=sp)
        cpu.pc = here
        return cpu.a

    def then(self, action, keys: str = "") -> "MonitorRig":
        """At the next key wait, call action(rig), then type keys (before run)."""
        self.events.append(("", action))
        self.events.extend(parse_keys(keys))
        return self

    def run(self) -> str:
        """Run the keys; returns the transcript."""
        self.cpu.pc = self.labels["START"]
        try:
            self._run()
        except Stop as stop:
            self.end_reason = stop.reason
        self.display_lines.append(f"|{self._shown_text(False)}| ({self.end_reason})")
        return self.transcript()

    def transcript(self) -> str:
        return ("".join(self.stream) + "\n=== printer ===\n" + "".join(line + "\n" for line in self.printed)
                + "=== display ===\n" + "".join(line + "\n" for line in self.display_lines))

    # ------------------------------------------------------------------ display and printer

    def _shown_text(self, cursor: bool) -> str:
        cells = list(self.shown)
        if cursor and self.mem(CURPO2) < 20:
            cells[self.mem(CURPO2)] = ord("^")
        return "".join(chr(c) if 0x20 <= c <= 0x7E else f"{{{c:02X}}}" for c in cells)

    def outdis(self, c: int) -> None:
        self.stream.append("\n" if c & 0x7F == CR else chr(c & 0x7F))
        pos = self.mem(CURPO2)
        if c == CR:
            self.store(CURPO2, 0)
            self.shown = [SPACE] * 20
        elif c == CR | 0x80:
            if pos < 20:
                self.shown[pos] = SPACE
            self.store(CURPO2, 0)
            self.store(CURPOS, 0)
        elif pos < 60:
            self.store(DIBUFF + pos, c)
            self.store(CURPO2, pos + 1)
            if pos < 20:
                self.shown[pos] = c & 0x7F
                if not c & 0x80:
                    self.shown[pos + 1:] = [SPACE] * (19 - pos)
            else:
                self.shown = [self.mem(DIBUFF + i) & 0x7F for i in range(pos - 19, pos + 1)]

    def outpri(self, c: int, forced: bool = False) -> None:
        pos = self.mem(CURPOS)
        if c == CR:
            for i in range(pos, 20):
                self.store(IBUFM + i, SPACE)
            self.store(CURPOS, 0)
            self._print_line(forced)
            return
        if pos >= 20:
            self._print_line(forced)
            pos = 0
        self.store(IBUFM + pos, c)
        pos += 1
        if not c & 0x80:
            for i in range(pos, 20):
                self.store(IBUFM + i, SPACE)
        self.store(CURPOS, pos)

    def _print_line(self, forced: bool) -> None:
        if forced or self.mem(PRIFLG) & 0x80:
            glyphs = []
            for i in range(20):
                g = self.mem(IBUFM + i) & 0x3F
                glyphs.append(chr(g + 0x40 if g < 0x20 else g))
            self.printed.append("".join(glyphs).rstrip())

    def output(self, c: int) -> None:
        if not self.mem(PRIFLG) & 1:
            self.outpri(c)
        self.outdis(c)

    def outall(self, c: int) -> None:
        flag = self.mem(OUTFLG)
        if flag == ord("T"):
            self.call(self.labels["TOBYTE"], a=c)
        elif flag == ord("K"):
            self.call(self.labels["OUTTAP"], a=c)
        elif flag == ord("P"):
            self.outpri(c, forced=True)
        elif flag == ord("X"):
            pass
        else:
            self.output(c)

    def crlf(self) -> None:
        self.outall(CR)

    def crlow(self) -> None:
        flag = self.mem(OUTFLG)
        self.store(OUTFLG, CR)
        self.crlf()
        self.store(OUTFLG, flag)

    def crck(self) -> None:
        if self.mem(INFLG) == ord("L"):
            return
        if self.mem(CURPOS):
            self.outpri(CR)
        self.outdis(CR | 0x80)

    def kep(self, y: int) -> int:
        while True:
            b = self.mem(0xE000 + y)
            self.output(b & 0x7F)
            y = (y + 1) & 0xFF
            if b & 0x80:
                return y

    def wrax(self, a: int, x: int) -> None:
        self.numa(a)
        self.numa(x)

    def numa(self, a: int) -> None:
        for nibble in (a >> 4, a & 15):
            self.outall(ord("0123456789ABCDEF"[nibble]))

    # ------------------------------------------------------------------ keys

    def wait_key(self, cursor: bool) -> int:
        while True:
            if not self.events:
                raise Stop("end")
            name, code = self.events.pop(0)
            if callable(code):              # a test's action between keys, not a key
                code(self)
                continue
            self.display_lines.append(f"|{self._shown_text(cursor and code is not None)}| {name}")
            if code is None:
                self.decks.rewind()
                continue
            if code == 0x1B:
                raise Stop("ESC is not modelled by the rig")
            return code

    def redout(self) -> int:
        key = self.wait_key(True)
        if key != CR:
            self.output(key)
        return key

    def rdrub(self) -> int:
        while True:
            key = self.wait_key(True)
            if key in (0x08, 0x7F):
                if self.cpu.y > 0:
                    self.cpu.y -= 1
                    self.psls()
                continue
            if key != CR:
                self.output(key)
            return key

    def psls(self) -> None:
        self.stream.append("\b")
        pos = max(0, self.mem(CURPO2) - 1)
        self.store(CURPO2, pos)
        if pos < 20:
            self.shown[pos:] = [SPACE] * (20 - pos)
            self.store(CURPOS, pos)

    def addne(self) -> bool:
        """Address entry; returns C (True = error)."""
        chars: list[int] = []
        while True:
            key = self.wait_key(True)
            if key in (0x08, 0x7F):
                if chars:
                    chars.pop()
                    self.psls()
                continue
            if key == CR:
                break
            self.output(key)
            if key == SPACE:
                break
            chars.append(key)
            if len(chars) == 11:
                break
        if not chars:
            self.store(ADDR, 0x00)
            self.store(ADDR + 1, 0x02)
            self.store(CKSUM, 0x02)
            return False
        text = "".join(chr(c) for c in chars[-4:]).rjust(4, "0")
        try:
            value = int(text, 16)
        except ValueError:
            for ch in RAW_MESSAGES[0x52]:
                self.output(ord(ch) | 0x80)
            self.crck()
            return True
        self.store(ADDR, value & 0xFF)
        self.store(ADDR + 1, value >> 8)
        self.store(CKSUM, 0)
        return False

    # ------------------------------------------------------------------ the command loop

    def _cold_start(self) -> None:
        for addr, value in ((0xA402, 0x7B), (0xA403, 0xE0), (TSPEED, 0xC7), (GAP, 0x08), (NPUL, 0x02),
                            (TIMG, 0xCA), (TIMG + 1, 0x03), (TIMG + 2, 0x80), (PRIFLG, 0x80),
                            (INFLG, CR), (OUTFLG, CR), (SAVS, 0xFF)):
            self.store(addr, value)
        for reg, value in ((0xE, 0x7F), (0xD, 0xFF), (0xC, 0xE1), (0xB, 0x00), (0x2, 0x37), (0x0, 0x34)):
            self.via.write(0xA800 + reg, value)
        self.crlow()
        for ch in "  ROCKWELL AIM 65":
            self.output(ord(ch))
        self.crlf()
        self.crlf()

    ROM_COMMANDS = {"L": "LOAD", "D": "DUMP", "3": "VERIFY", "1": "TOGTA1", "2": "TOGTA2"}

    def _start(self) -> None:
        cpu = self.cpu
        cpu.p &= ~DECIMAL & 0xFF
        if not self._no_crck:
            self.crck()
        self._no_crck = False
        self.output(0xBC)
        key = self.wait_key(False)
        if key != CR:
            self.output(key)
        self.output(ord(">"))
        command = chr(key)
        if command in self.ROM_COMMANDS:
            start = self.labels["START"] - 1
            self._push(start >> 8)
            self._push(start & 0xFF)
            cpu.pc = self.labels[self.ROM_COMMANDS[command]]
            return
        if command == "M":
            self.output(ord("="))
            if not self.addne():
                self._four_bytes()
        elif command == " ":
            self.output(SPACE)
            addr = (self.mem(ADDR) | self.mem(ADDR + 1) << 8) + 4 & 0xFFFF
            self.store(ADDR, addr & 0xFF)
            self.store(ADDR + 1, addr >> 8)
            self.wrax(addr >> 8, addr & 0xFF)
            self._four_bytes()
        elif command == "/":
            self._alter()
            self._no_crck = True
        else:
            self.output(ord("?"))
            self._comin()
            return
        cpu.pc = self.labels["START"]

    def _four_bytes(self) -> None:
        addr = self.mem(ADDR) | self.mem(ADDR + 1) << 8
        for i in range(4):
            self.output(SPACE)
            self.numa(self.mem(addr + i))

    def _alter(self) -> None:
        addr = self.mem(ADDR) | self.mem(ADDR + 1) << 8
        self.output(SPACE)
        self.wrax(addr >> 8, addr & 0xFF)
        passed = 0
        for _ in range(4):
            self.output(SPACE)
            first = self.redout()
            if first in (SPACE, ord(".")):
                self.output(SPACE)
                passed += 1
                continue
            if chr(first) not in "0123456789ABCDEF":
                break
            second = self.redout()
            if chr(second) not in "0123456789ABCDEF":
                break
            self.store(addr + passed, int(chr(first) + chr(second), 16))
            passed += 1
        addr = addr + passed & 0xFFFF
        self.store(ADDR, addr & 0xFF)
        self.store(ADDR + 1, addr >> 8)
        self.crlf()

    def _comin(self) -> None:
        self.cpu.p &= ~DECIMAL & 0xFF
        self.store(INFLG, CR)
        self.store(OUTFLG, CR)
        self.cpu.sp = self.mem(SAVS)
        self.cpu.pc = self.labels["START"]

    # ------------------------------------------------------------------ the traps

    def _output(self):
        self.output(self.cpu.a)
        self._rts()

    def _outall(self):
        flag = self.mem(OUTFLG)
        if flag == ord("T"):
            self.cpu.pc = self.labels["TOBYTE"]
        elif flag == ord("K"):
            self.cpu.pc = self.labels["OUTTAP"]
        else:
            self.outall(self.cpu.a)
            self._rts()

    def _inall(self):
        flag = self.mem(INFLG)
        if flag == ord("T"):
            self.cpu.pc = self.labels["TIBYTE"]
        elif flag == ord("K"):
            self.cpu.pc = self.labels["GETTAP"]
        elif flag == ord("L"):
            self.cpu.pc = self.labels["GETTTY"]
        else:
            self.cpu.a = self.rdrub()
            self._rts()

    def _crck(self):
        self.crck()
        self._rts()

    def _crlf(self):
        flag = self.mem(OUTFLG)
        if flag in (ord("T"), ord("K")):
            self.cpu.a = CR
            self._outall()
        else:
            self.crlf()
            self._rts()

    def _crlow(self):
        self.crlow()
        self._rts()

    def _kep(self):
        self.cpu.y = self.kep(self.cpu.y)
        self._rts()

    def _kepr(self):
        self.cpu.y = self.kep(self.cpu.y)
        self.cpu.a = self.redout()
        self._rts()

    def _redout(self):
        self.cpu.a = self.redout()
        self._rts()

    def _red1(self):
        key = self.wait_key(False)
        if key != CR:
            self.output(key)
        self.cpu.a = key
        self._rts()

    def _curead(self):
        self.cpu.a = self.wait_key(True)
        self._rts()

    def _read(self):
        self.cpu.a = self.wait_key(False)
        self._rts()

    def _rdrub(self):
        self.cpu.a = self.rdrub()
        self._rts()

    def _psls(self):
        self.psls()
        self._rts()

    def _pack_digit(self, clear: bool) -> None:
        a = self.cpu.a
        if clear:
            self.store(HEXBUF, 0)
        ch = chr(a) if a < 0x80 else ""
        if ch and ch in "0123456789ABCDEF":
            value = (self.mem(HEXBUF) << 4 | int(ch, 16)) & 0xFF
            self.store(HEXBUF, value)
            self.cpu.a = value
            self._set_flag(CARRY, False)
        else:
            self._set_flag(CARRY, True)
        self._rts()

    def _hex(self):
        self._pack_digit(True)

    def _pack(self):
        self._pack_digit(False)

    def _numa(self):
        a = self.cpu.a
        flag = self.mem(OUTFLG)
        self.numa(a)
        self.cpu.a = a
        if flag == ord("K"):
            self.cpu.y = 0
        self._rts()

    def _nout(self):
        self.outall(ord("0123456789ABCDEF"[self.cpu.a & 15]))
        self._rts()

    def _wrax(self):
        self.wrax(self.cpu.a, self.cpu.x)
        self._rts()

    def _addin(self):
        self.output(ord("="))
        self._addne()

    def _addne(self):
        self._set_flag(CARRY, self.addne())
        self._rts()

    def _from(self):
        self.kep(0x00)
        self._addne()

    def _to(self):
        self.kep(0x05)
        self._addne()

    def _blank(self):
        self.output(SPACE)
        self._rts()

    def _blank2(self):
        self.output(SPACE)
        self.output(SPACE)
        self._rts()

    def _qm(self):
        self.output(ord("?"))
        self._rts()

    def _equal(self):
        self.output(ord("="))
        self._rts()

    def _psl1(self):
        self.output(ord("/"))
        self._rts()

    def _semi(self):
        self.cpu.a = ord(";")
        self._outall()

    def _saddr(self):
        addr = (self.mem(ADDR) | self.mem(ADDR + 1) << 8) + self.cpu.y
        self.store(addr, self.cpu.a)
        self._set_flag(ZERO, self.mem(addr) == self.cpu.a)
        self._rts()

    def _lday(self):
        base = 0xA400 + self.cpu.a
        pointer = self.mem(base) | self.mem(base + 1) << 8
        self.cpu.a = self.mem(pointer + self.cpu.y)
        self._rts()

    def _memerr(self):
        self.crck()
        addr = (self.mem(ADDR) | self.mem(ADDR + 1) << 8) + self.cpu.y & 0xFFFF
        self.store(ADDR, addr & 0xFF)
        self.store(ADDR + 1, addr >> 8)
        self.kep(0x31)
        self.wrax(addr >> 8, addr & 0xFF)
        self._comin()

    def _clr(self):
        self.store(CURPO2, 0)
        self.store(CURPOS, 0)
        self._rts()

    def _clrck(self):
        self.store(CKSUM, 0)
        self.store(CKSUM + 1, 0)
        self._rts()

    def _rchek(self):
        self._rts()

    def _ll(self):
        self.store(INFLG, CR)
        self.store(OUTFLG, CR)
        self._rts()

    def _inlow(self):
        self.store(INFLG, CR)
        self._rts()

    def _outlow(self):
        self.store(OUTFLG, CR)
        self._rts()
