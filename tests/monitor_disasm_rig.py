"""The new monitor's disassembler and mnemonic entry in a bare py65 MPU.

The routines they call in other parts of the monitor (terminal output, the
address and count dialogues, the rubout reader, memory access, hex digits)
are emulated in Python after the monitor reference: when the CPU reaches one
of their entry points the rig does what the routine would do and returns as
its RTS would. What reaches the terminal is kept as one text stream in the
conformance transcripts' notation (bit 7 cleared, every end of line a
newline, a rubout a backspace), so parts of the genuine transcripts can be
compared with it directly.
"""
from collections import deque

from py65.devices.mpu6502 import MPU
from py65.disassembler import Disassembler

from aim65.firmware.build import monitor_rom

RETURN_TRAP = 0xFFF0           # an address the ROM never executes: "the call returned"
CR, SPACE, DEL, BS, ESC = 0x0D, 0x20, 0x7F, 0x08, 0x1B

SAVPS, SAVPC, ADDR, CKSUM, HEXBUF, REGF = 0xA420, 0xA425, 0xA41C, 0xA41E, 0xA429, 0xA40E
LENGTH = 0xEA

ERROR_TEXT = " ERROR      "


class Escape(Exception):
    """ESC was read: the genuine READ goes back to the monitor."""


class OutOfKeys(Exception):
    """The routine waited for a key and none was left."""


class WatchedMemory(list):
    """64 KiB that remembers which addresses the CPU wrote."""

    def __init__(self, data):
        super().__init__(data)
        self.writes = set()
        self.read_only = []

    def __setitem__(self, addr, value):
        self.writes.add(addr)
        self.store(addr, value)

    def store(self, addr, value):
        """A write that is not the CPU's own (an emulated routine's, or the test's)."""
        if any(lo <= addr <= hi for lo, hi in self.read_only):
            return
        super().__setitem__(addr, value)


def py65_line(opcode, operand, at):
    """The genuine DISASM line for an instruction, derived from py65's disassembler,
    and the instruction's length."""
    mpu = MPU()
    mpu.memory[at:at + 3] = [opcode, *operand]
    length, text = Disassembler(mpu).instruction_at(at)
    mnemonic, _, arg = text.partition(" ")
    if mpu.disassemble[opcode][1] == "acc":
        arg = ".A"
    return f" {at:04X} {opcode:02X} {mnemonic} {arg.replace('$', '').upper()}", length


def _hex(n, digits):
    return f"{n:0{digits}X}"


class MonitorRig:
    """The assembled ROM at $E000 with 4 KiB of RAM and the RIOT RAM.

    `keys` is what the user types (a string; '\\n' is RETURN). `stream` is
    what was sent to the terminal. `tty` makes TTYTST answer "TTY".
    """

    def __init__(self, tty=False):
        rom = monitor_rom()
        self.labels = rom.labels
        data = [0] * 0x10000
        for a in range(0x1000, 0xA000):
            data[a] = 0xFF                          # no memory: reads $FF
        data[0xE000:0x10000] = list(rom.image)
        self.mem = WatchedMemory(data)
        self.mem.read_only = [(0x1000, 0x9FFF), (0xE000, 0xFFFF)]
        self.mpu = MPU(memory=self.mem)
        self.tty = tty
        self.keys = deque()
        self.out = []
        self.calls = []                             # names of emulated routines, in order
        self.count = 0
        self.forever = False
        self.rchek_hook = None
        self.traps = {}
        for name in ("OUTALL", "OUTPUT", "CRCK", "CRLOW", "CRLF", "WRAX", "NUMA", "BLANK",
                     "BLANK2", "PCLLD", "SADDR", "HEX", "PACK", "ADDIN", "GCNT", "DONE",
                     "RCHEK", "RDRUB", "CLR", "PSL1", "TTYTST", "REGLIN", "ERRMSG", "READ", "CUREAD"):
            self.traps[self.labels[name]] = (name, getattr(self, "_" + name.lower()))

    # ---- driving -------------------------------------------------------------
    @property
    def stream(self):
        return "".join(self.out)

    def type(self, text):
        self.keys.extend(ord(c) if c != "\n" else CR for c in text)

    def poke(self, addr, values):
        for i, v in enumerate(values):
            list.__setitem__(self.mem, addr + i, v)

    def word(self, addr):
        return self.mem[addr] | self.mem[addr + 1] << 8

    def set_word(self, addr, value):
        self.mem.store(addr, value & 0xFF)
        self.mem.store(addr + 1, value >> 8)

    def call(self, label, max_steps=5_000_000):
        """JSR to a label; returns 'rts', 'esc' or 'keys' (waited with no key left)."""
        mpu = self.mpu
        mpu.sp = 0xFD
        ret = RETURN_TRAP - 1
        self._push(ret >> 8)
        self._push(ret & 0xFF)
        mpu.pc = self.labels[label]
        try:
            for _ in range(max_steps):
                pc = mpu.pc
                if pc == RETURN_TRAP:
                    return "rts"
                trap = self.traps.get(pc)
                if trap is not None:
                    self.calls.append(trap[0])
                    trap[1]()
                    self._rts()
                else:
                    mpu.step()
        except Escape:
            return "esc"
        except OutOfKeys:
            return "keys"
        raise AssertionError(f"{label} did not return in {max_steps} steps")

    # ---- CPU helpers -----------------------------------------------------------
    def _push(self, v):
        self.mem[0x100 + self.mpu.sp] = v
        self.mpu.sp = (self.mpu.sp - 1) & 0xFF

    def _pull(self):
        self.mpu.sp = (self.mpu.sp + 1) & 0xFF
        return self.mem[0x100 + self.mpu.sp]

    def _rts(self):
        lo = self._pull()
        hi = self._pull()
        self.mpu.pc = ((hi << 8 | lo) + 1) & 0xFFFF

    def _flag(self, mask, on):
        if on:
            self.mpu.p |= mask
        else:
            self.mpu.p &= ~mask & 0xFF

    def _carry(self, on):
        self._flag(MPU.CARRY, on)

    def _zero(self, on):
        self._flag(MPU.ZERO, on)

    def _emit(self, text):
        self.out.append(text)

    def _key(self):
        if not self.keys:
            raise OutOfKeys
        k = self.keys.popleft()
        if k == ESC:
            raise Escape
        return k

    # ---- the emulated routines (monitor reference A1, A4, A11) ------------------
    def _outall(self):
        self._emit(chr(self.mpu.a & 0x7F))

    _output = _outall

    def _crck(self):
        self._emit("\n")

    _crlow = _crlf = _crck

    def _wrax(self):
        self._emit(_hex(self.mpu.a, 2) + _hex(self.mpu.x, 2))

    def _numa(self):
        self._emit(_hex(self.mpu.a, 2))

    def _blank(self):
        self._emit(" ")

    def _psl1(self):
        self._emit("/")

    def _blank2(self):
        self._emit("  ")

    def _pclld(self):
        self.mpu.a = self.mem[(self.word(SAVPC) + self.mpu.y) & 0xFFFF]

    def _saddr(self):
        addr = (self.word(ADDR) + self.mpu.y) & 0xFFFF
        self.mem.store(addr, self.mpu.a)
        self._zero(self.mem[addr] == self.mpu.a)

    def _hex(self):
        c = chr(self.mpu.a)
        if c in "0123456789ABCDEF":
            self.mem.store(HEXBUF, int(c, 16))
            self.mpu.a = self.mem[HEXBUF]
            self._carry(False)
        else:
            self._carry(True)

    def _pack(self):
        c = chr(self.mpu.a)
        if c in "0123456789ABCDEF":
            self.mem.store(HEXBUF, (self.mem[HEXBUF] << 4 | int(c, 16)) & 0xFF)
            self.mpu.a = self.mem[HEXBUF]
            self._carry(False)
        else:
            self._carry(True)

    def _read_echo(self, count):
        """RDRUB: a key with echo; DEL takes back one of `count` characters."""
        while True:
            k = self._key()
            if k in (DEL, BS):
                if count > 0:
                    count -= 1
                    self._emit("\b")
                continue
            if k != CR:
                self._emit(chr(k))
            return k, count

    def _rdrub(self):
        self.mpu.a, self.mpu.y = self._read_echo(self.mpu.y)

    def _read(self):
        self.mpu.a = self._key() & 0x7F

    _curead = _read

    def _addin(self):
        self._emit("=")
        typed = []
        while len(typed) < 11:
            k, n = self._read_echo(len(typed))
            del typed[n:]
            if k in (CR, SPACE):
                break
            typed.append(chr(k))
        if not typed:
            self.set_word(ADDR, 0x0200)
            self.mem.store(CKSUM, 2)
            self._carry(False)
            return
        digits = ("0000" + "".join(typed))[-4:]
        try:
            value = int(digits, 16)
        except ValueError:
            self._emit(ERROR_TEXT + "\n")
            self._carry(True)
            return
        self.set_word(ADDR, value)
        self.mem.store(CKSUM, 0)
        self._carry(False)

    def _gcnt(self):
        k = self._key()
        if k == CR:
            self.count = 1
        elif k in (SPACE, ord(".")):
            self._emit(chr(k))
            self.count, self.forever = 0x2C, True
        else:
            self._emit(chr(k))
            if chr(k) in "0123456789ABCDEF":
                k2 = self._key()
                self._emit(chr(k2) if k2 != CR else "")
                self.count = int(chr(k) + chr(k2), 16)
            else:
                self.count = k ^ 0x0C

    def _done(self):
        if self.forever:
            self._zero(False)
            return
        c = self.count
        lo, hi = c & 0xF, c >> 4
        if lo == 0:
            lo, hi = 9, (hi - 1) % 10
        else:
            lo -= 1
        self.count = hi << 4 | lo
        self._zero(self.count == 0)

    def _rchek(self):
        if self.rchek_hook:
            self.rchek_hook()

    def _clr(self):
        self._emit("")

    def _ttytst(self):
        self._zero(self.tty)

    def _reglin(self):
        regs = [self.mem[SAVPS + i] for i in range(5)]
        self._emit(" " + _hex(self.word(SAVPC), 4) + "".join(" " + _hex(r, 2) for r in regs))

    def _errmsg(self):
        self._emit(ERROR_TEXT)
