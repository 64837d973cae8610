"""6502 code to Python source: one function per trace of straight-line code.

A trace starts at an address and follows the code as it runs when no branch is
taken: through conditional branches (a taken branch leaves the trace), JMP and
JSR to a known address, until RTS, RTI, JMP (ind), an instruction the
translator leaves to py65 (BRK, undefined opcodes), an address it must not run
(a hooked address, a page whose opcode fetch the machine watches), or
MAX_INSTRUCTIONS. The function it becomes keeps the registers in locals and
does what py65 (as `aim65.core.cpu.CPU` runs it) does, instruction by
instruction, with the same cycle counts, penalties included.

Code in ROM is translated with its operands as constants. Code in RAM may
change (BASIC's CHRGET increments its own operand), so its operand bytes are
read at run time, and the function first checks that its opcodes are still
those it was made from (else it returns INVALID and is translated again); a
store into a later opcode of the same trace ends the trace after the store.

What the function returns to the engine (`aim65/core/engine.py`):
- DONE: it ran to an exit, registers, PC and cycles are in the CPU;
- STEP: the instruction at the CPU's PC must be stepped by py65 (ADC/SBC with
  D = 1, whose decimal arithmetic stays py65's own);
- INVALID: RAM code changed under it; nothing was executed.

Any access to a page with a reader or writer (a device) is made with the CPU's
cycle count, PC and registers as stepping would have them, and the trace ends
after that instruction: the device may have moved the deadline or the IRQ line.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field

from py65.devices.mpu6502 import MPU

VERSION = 2                      # part of the disk cache's name: change it with the generated code
MAX_INSTRUCTIONS = 48
DONE, STEP, INVALID = 0, 1, 2

C, Z, IRQ_MASK, D, V, N = 0x01, 0x02, 0x04, 0x08, 0x40, 0x80
ALL_FLAGS = 0xFF
REGISTERS = ("a", "x", "y", "p", "sp")
STORE = "@store@"                 # where an exit writes the trace's registers back

_ASSIGNED = re.compile(r"(?<![\w.])(a|x|y|p|sp)\s*(?:[|&^+-]|>>|<<)?=(?!=)")
_USED = re.compile(r"(?<![\w.])(a|x|y|p|sp)(?!\w)")

# -- what py65 calls each opcode ----------------------------------------------
NAMES = [name for name, _ in MPU.disassemble]
MODES = [mode for _, mode in MPU.disassemble]
CYCLES = list(MPU.cycletime)
PENALTY = list(MPU.extracycles)        # 1: indexed reads pay a page crossing
SIZE = {"imp": 1, "acc": 1, "imm": 2, "zpg": 2, "zpx": 2, "zpy": 2, "inx": 2, "iny": 2,
        "rel": 2, "abs": 3, "abx": 3, "aby": 3, "ind": 3}

LOADS = {"LDA": "a", "LDX": "x", "LDY": "y"}
STORES = {"STA": "a", "STX": "x", "STY": "y"}
LOGIC = {"AND": "&", "ORA": "|", "EOR": "^"}
COMPARES = {"CMP": "a", "CPX": "x", "CPY": "y"}
SHIFTS = ("ASL", "LSR", "ROL", "ROR")
STEPS = {"INX": ("x", "+"), "INY": ("y", "+"), "DEX": ("x", "-"), "DEY": ("y", "-")}
TRANSFERS = {"TAX": ("x", "a"), "TAY": ("y", "a"), "TXA": ("a", "x"), "TYA": ("a", "y"),
             "TSX": ("x", "sp")}
FLAG_OPS = {"CLC": (C, 0), "SEC": (C, 1), "CLI": (IRQ_MASK, 0), "SEI": (IRQ_MASK, 1), "CLD": (D, 0),
            "SED": (D, 1), "CLV": (V, 0)}
BRANCHES = {"BPL": (N, False), "BMI": (N, True), "BVC": (V, False), "BVS": (V, True),
            "BCC": (C, False), "BCS": (C, True), "BNE": (Z, False), "BEQ": (Z, True)}
# the instructions that only set N and Z: their flag update is left out when a
# later instruction of the trace sets N and Z again before anything looks
NZ_ONLY = set(LOADS) | set(LOGIC) | set(STEPS) | set(TRANSFERS) - {"TSX"} | {"TSX", "PLA", "INC", "DEC"}
UNTRANSLATED = {"BRK", "???"}


def nz(r: str) -> str:
    """The expression of p with N and Z set from the 8-bit value in r."""
    return f"p = (p & 0x7D) | ({r} & 0x80 if {r} else 2)"


@dataclass
class Instr:
    addr: int
    op: int
    name: str
    mode: str
    size: int
    operand: int | None          # None: read from RAM at run time
    next: int = 0                # where the trace goes on after it (None: it ends here)
    live: int = ALL_FLAGS        # flags read before being set again, after it


@dataclass
class Trace:
    start: int
    instrs: list = field(default_factory=list)
    in_ram: bool = False
    end_pc: int | None = None    # where the trace goes on after its last instruction, if known


class CodeMap:
    """What the translator may assume about the address space, as the machine says:
    which pages hold ROM (constant code), which pages code may run on without a
    fetcher (plain RAM or ROM, no STEP switch), the hooked addresses, and the
    readers and writers of every page (None = plain storage)."""

    def __init__(self, rom_pages, code_pages, hooks, readers, writers, drop_write):
        self.rom_pages = rom_pages
        self.code_pages = code_pages
        self.hooks = hooks
        self.readers = readers
        self.writers = writers
        self.drop_write = drop_write

    def runnable(self, addr: int) -> bool:
        return self.code_pages[addr >> 8] and addr not in self.hooks


def decode(ram, addr: int, in_ram: bool) -> Instr:
    op = ram[addr]
    mode = MODES[op]
    size = SIZE[mode]
    operand = None
    if not in_ram and size > 1:
        operand = ram[addr + 1] if size == 2 else ram[addr + 1] | ram[addr + 2] << 8
    return Instr(addr, op, NAMES[op], mode, size, operand)


def form_trace(ram, start: int, cmap: CodeMap) -> Trace | None:
    """The trace from start, or None if the instruction there must be stepped."""
    if not cmap.runnable(start):
        return None
    trace = Trace(start, in_ram=not cmap.rom_pages[start >> 8])
    seen = set()
    pc = start
    while len(trace.instrs) < MAX_INSTRUCTIONS:
        if pc in seen or not cmap.runnable(pc) or cmap.rom_pages[pc >> 8] == trace.in_ram:
            break
        ins = decode(ram, pc, trace.in_ram)
        if ins.name in UNTRANSLATED or pc + ins.size > 0x10000:
            break
        last = pc + ins.size - 1
        if cmap.rom_pages[last >> 8] == trace.in_ram or not cmap.code_pages[last >> 8]:
            break                # operand bytes in another kind of memory: leave it to py65
        seen.add(pc)
        trace.instrs.append(ins)
        name = ins.name
        if name in ("RTS", "RTI") or (name == "JMP" and ins.mode == "ind"):
            ins.next = None
            return trace
        if name in ("JMP", "JSR"):
            if ins.operand is None:
                ins.next = None
                return trace
            ins.next = pc = ins.operand
            continue
        ins.next = pc = pc + ins.size
    if not trace.instrs:
        return None
    trace.end_pc = pc
    return trace


# -- flag liveness --------------------------------------------------------------

def _flags_used_set(ins: Instr) -> tuple[int, int]:
    """(flags the instruction reads, flags it sets regardless of their old value)."""
    n = ins.name
    if n in NZ_ONLY:
        return 0, N | Z
    if n in COMPARES or n in ("ASL", "LSR"):
        return 0, N | Z | C
    if n in ("ROL", "ROR"):
        return C, N | Z | C
    if n == "BIT":
        return 0, N | Z | V
    if n in ("ADC", "SBC"):
        return ALL_FLAGS, N | Z | C | V      # reads C and D (the decimal check is an exit)
    if n in FLAG_OPS:
        return 0, FLAG_OPS[n][0]
    if n in BRANCHES or n in ("PHP", "PLP", "RTI"):
        return ALL_FLAGS, 0
    return 0, 0


def mark_liveness(trace: Trace, may_exit) -> None:
    """Set each instruction's `live` mask: the flags someone reads after it.
    Every exit (the end, a taken branch, an access that may reach a device or
    code) reads all flags."""
    live = ALL_FLAGS
    for ins in reversed(trace.instrs):
        if may_exit(ins):
            live = ALL_FLAGS
        ins.live = live
        used, sets = _flags_used_set(ins)
        live = (live & ~sets) | used
        if may_exit(ins):
            live = ALL_FLAGS     # the device call also sees the flags before it


# -- code generation ------------------------------------------------------------

class Generator:
    """Writes the Python function of one trace."""

    def __init__(self, trace: Trace, cmap: CodeMap) -> None:
        self.t = trace
        self.cmap = cmap
        self.lines: list[str] = []
        self.cycles = 0            # static cycles before the current instruction
        self.penalties = False     # whether `e` (page-crossing cycles so far) is in use
        self.exits: list[int] = []  # the static cycle count at each exit, for the maximum
        self.max_penalty = 0
        self.pending_penalty = None
        self.opcode_addrs = [ins.addr for ins in trace.instrs]


    def emit(self, line: str, depth: int = 1) -> None:
        self.lines.append("    " * depth + line)

    def now(self, extra: int = 0) -> str:
        total = self.cycles + extra
        return f"c + {total} + e" if self.penalties else f"c + {total}"

    def sync(self, ins: Instr, depth: int) -> None:
        """The CPU's state as stepping would have it during the instruction's access."""
        pc = (ins.addr + 1) & 0xFFFF
        self.emit(f"{STORE}cpu.pc = {pc:#06x}; cpu.processorCycles = {self.now()}", depth)

    def exit(self, pc: str, extra: int, depth: int, code: int = DONE) -> None:
        """Leave the trace with PC = pc after `extra` more static cycles."""
        self.exits.append(self.cycles + extra)
        self.emit(f"{STORE}cpu.pc = {pc}; cpu.processorCycles = {self.now(extra)}", depth)
        self.emit(f"return {code}", depth)

    # operand bytes: constants in ROM, read at run time in RAM
    def byte(self, ins: Instr) -> str:
        return f"{ins.operand:#04x}" if ins.operand is not None else f"ram[{ins.addr + 1:#06x}]"

    def word(self, ins: Instr) -> str:
        if ins.operand is not None:
            return f"{ins.operand:#06x}"
        return f"(ram[{ins.addr + 1:#06x}] | ram[{ins.addr + 2:#06x}] << 8)"

    def address(self, ins: Instr) -> tuple[str, tuple | None]:
        """Emit the effective address of a memory operand (into `ea` unless it is a
        constant); returns (its expression, the pages it can fall in, or None if any)."""
        m, b = ins.mode, self.byte(ins)
        if m == "zpg":
            return b, (0,)
        if m in ("zpx", "zpy"):
            self.emit(f"ea = ({b} + {m[2]}) & 0xFF")
            return "ea", (0,)
        if m == "abs":
            if ins.operand is not None:
                return f"{ins.operand:#06x}", (ins.operand >> 8,)
            self.emit(f"ea = {self.word(ins)}")
            return "ea", None
        if m in ("abx", "aby"):
            r = m[2]
            penalty = PENALTY[ins.op]
            if ins.operand is not None:
                base = ins.operand
                wraps = base > 0xFF00           # past $FFFF only from the last page
                self.emit(f"ea = ({base:#06x} + {r}) & 0xFFFF" if wraps else f"ea = {base:#06x} + {r}")
                if penalty:
                    self.add_penalty(f"{r} > {0xFF - (base & 0xFF):#04x}")
                return "ea", (base >> 8, ((base + 0xFF) >> 8) & 0xFF)
            self.emit(f"b = {self.word(ins)}; ea = (b + {r}) & 0xFFFF")
            if penalty:
                self.add_penalty("(b ^ ea) & 0xFF00")
            return "ea", None
        if m == "inx":
            self.emit(f"b = ({b} + x) & 0xFF; ea = ram[b] | ram[(b + 1) & 0xFF] << 8")
            return "ea", None
        if m == "iny":
            if ins.operand is not None:
                zp = ins.operand
                self.emit(f"b = ram[{zp:#04x}] | ram[{(zp + 1) & 0xFF:#04x}] << 8; ea = (b + y) & 0xFFFF")
            else:
                self.emit(f"b = {b}; b = ram[b] | ram[(b + 1) & 0xFF] << 8; ea = (b + y) & 0xFFFF")
            if PENALTY[ins.op]:
                self.add_penalty("(b ^ ea) & 0xFF00")
            return "ea", None
        raise AssertionError(m)

    def add_penalty(self, condition: str) -> None:
        """A page-crossing cycle, counted once the instruction is done (during its
        access the CPU's count is still the one at its start)."""
        self.pending_penalty = condition

    def plain(self, table, pages) -> bool:
        """Whether every page the access can reach is plain storage in this table."""
        return pages is not None and all(table[page] is None for page in pages)

    def read(self, ins: Instr, target: str, ea=None) -> bool:
        """Emit target = the operand's value; True if the read may reach a device."""
        if ins.mode == "imm":
            self.emit(f"{target} = {self.byte(ins)}")
            return False
        ref, pages = ea or self.address(ins)
        if self.plain(self.cmap.readers, pages):
            self.emit(f"{target} = ram[{ref}]")
            return False
        self.emit(f"rd = readers[{ref} >> 8]")
        self.emit("if rd is None:")
        self.emit(f"{target} = ram[{ref}]", 2)
        self.emit("else:")
        self.sync(ins, 2)
        self.emit(f"{target} = rd({ref}); io = True", 2)
        return True

    def write(self, ins: Instr, value: str, ea) -> bool:
        """Emit the store of value at ea (from `address`); True if it may reach a
        device or a later opcode of this trace."""
        ref, pages = ea
        writers = self.cmap.writers
        if self.plain(writers, pages):
            self.emit(f"ram[{ref}] = {value}")
            return self.code_guard(ins, ref, 1)
        if pages is not None and all(writers[page] is self.cmap.drop_write for page in pages):
            self.emit("pass  # ROM: the write is dropped")
            return False
        self.emit(f"wr = writers[{ref} >> 8]")
        self.emit("if wr is None:")
        self.emit(f"ram[{ref}] = {value}", 2)
        self.code_guard(ins, ref, 2)
        self.emit("elif wr is not drop:")
        self.sync(ins, 2)
        self.emit(f"wr({ref}, {value}); io = True", 2)
        return True

    def code_guard(self, ins: Instr, ref: str, depth: int) -> bool:
        """In RAM code: a store into a later opcode of this trace ends it."""
        if not self.t.in_ram:
            return False
        later = self.opcode_addrs[self.t.instrs.index(ins) + 1:]
        if not later:
            return False
        test = f"{ref} in {set(later)!r}" if len(later) > 1 else f"{ref} == {later[0]:#06x}"
        self.emit(f"if {test}: io = True", depth)
        return True

    def pages_of(self, ins: Instr):
        """The pages a memory operand can fall in (None: any), without emitting code."""
        m, v = ins.mode, ins.operand
        if m in ("zpg", "zpx", "zpy"):
            return (0,)
        if v is None or m in ("inx", "iny"):
            return None
        if m == "abs":
            return (v >> 8,)
        return (v >> 8, ((v + 0xFF) >> 8) & 0xFF)

    def may_exit(self, ins: Instr) -> bool:
        """Whether the instruction may end the trace on its own: an access that may
        reach a device, or (in RAM code) a store that may reach a later opcode."""
        n = ins.name
        if ins.mode in ("imm", "imp", "acc", "rel") or n in ("JMP", "JSR"):
            return False
        pages = self.pages_of(ins)
        stores = n in STORES or n in SHIFTS or n in ("INC", "DEC")
        if stores and self.t.in_ram and ins is not self.t.instrs[-1]:
            return True
        if n not in STORES and not self.plain(self.cmap.readers, pages):
            return True
        return stores and not self.plain(self.cmap.writers, pages) and not (
            pages is not None and all(self.cmap.writers[pg] is self.cmap.drop_write for pg in pages))

    # -- the whole function -------------------------------------------------

    def generate(self) -> tuple[str, int]:
        """(the function's source, its maximum cycle count)."""
        t = self.t
        mark_liveness(t, self.may_exit)
        name = f"trace_{t.start:04x}"
        head = [f"def {name}(cpu=None, ram=None, readers=None, writers=None, drop=None):",
                f"    # {'RAM' if t.in_ram else 'ROM'} code from ${t.start:04X}, "
                f"{len(t.instrs)} instructions"]
        if t.in_ram:
            checks = " or ".join(f"ram[{i.addr:#06x}] != {i.op:#04x}" for i in t.instrs)
            head.append(f"    if {checks}: return {INVALID}")
        for ins in t.instrs:
            self.emit(f"# ${ins.addr:04X}  {ins.name} {self.describe(ins)}")
            self.instruction(ins)
        if t.instrs[-1].next is not None:
            self.exit(f"{t.end_pc:#06x}", 0, 1)
        # load the registers the code uses, write back those it assigns
        code = "\n".join(line for line in self.lines if not line.lstrip().startswith("#"))
        assigned = [r for r in REGISTERS if re.search(_ASSIGNED.pattern.replace("(a|x|y|p|sp)", r), code)]
        used = [r for r in REGISTERS
                if r in assigned or re.search(_USED.pattern.replace("(a|x|y|p|sp)", r), code)]
        loads = [f"{r} = cpu.{r}" for r in used] + ["c = cpu.processorCycles"]
        if self.penalties:
            loads.append("e = 0")
        head.append("    " + "; ".join(loads))
        store = "".join(f"cpu.{r} = {r}; " for r in assigned)
        body = head + [line.replace(STORE, store) for line in self.lines]
        maximum = max(self.exits) + self.max_penalty
        return "\n".join(body) + "\n", maximum

    def describe(self, ins: Instr) -> str:
        if ins.operand is None:
            return {"imp": "", "acc": "A"}.get(ins.mode, f"({ins.mode}, operand in RAM)")
        v = ins.operand
        return {"imp": "", "acc": "A", "imm": f"#${v:02X}", "zpg": f"${v:02X}", "zpx": f"${v:02X},X",
                "zpy": f"${v:02X},Y", "inx": f"(${v:02X},X)", "iny": f"(${v:02X}),Y",
                "rel": f"${(ins.addr + 2 + (v - 256 if v & 0x80 else v)) & 0xFFFF:04X}",
                "abs": f"${v:04X}", "abx": f"${v:04X},X", "aby": f"${v:04X},Y",
                "ind": f"(${v:04X})"}[ins.mode]

    def instruction(self, ins: Instr) -> None:
        n = ins.name
        cycles = CYCLES[ins.op]
        nz_live = ins.live & (N | Z)
        io = False
        if self.may_exit(ins):
            self.emit("io = False")
        if n in LOADS:
            r = LOADS[n]
            io = self.read(ins, r)
            if nz_live:
                self.emit(nz(r))
        elif n in STORES:
            io = self.write(ins, STORES[n], self.address(ins))
        elif n in LOGIC:
            io = self.read(ins, "v")
            self.emit(f"a {LOGIC[n]}= v")
            if nz_live:
                self.emit(nz("a"))
        elif n in COMPARES:
            io = self.read(ins, "v")
            self.emit(f"t = {COMPARES[n]} - v; p = (p & 0x7C) | (t & 0x80) | (0 if t else 2) | (t >= 0)")
        elif n == "BIT":
            io = self.read(ins, "v")
            self.emit("p = (p & 0x3D) | (v & 0xC0) | (0 if a & v else 2)")
        elif n in ("ADC", "SBC"):
            # decimal mode: py65's own routine (the engine steps this instruction)
            self.emit("if p & 0x08:")
            self.exit(f"{ins.addr:#06x}", 0, 2, STEP)
            self.exits.pop()
            io = self.read(ins, "v")
            if n == "ADC":
                self.emit("t = a + v + (p & 1); o = ~(a ^ v) & (a ^ t) & 0x80")
            else:
                self.emit("t = a + (v ^ 0xFF) + (p & 1); o = (a ^ v) & (a ^ t) & 0x80")
            self.emit("a = t & 0xFF; "
                      "p = (p & 0x3C) | (0x40 if o else 0) | (t > 0xFF) | (a & 0x80 if a else 2)")
        elif n in SHIFTS or n in ("INC", "DEC"):
            io = self.read_modify_write(ins)
        elif n in STEPS:
            r, sign = STEPS[n]
            self.emit(f"{r} = ({r} {sign} 1) & 0xFF")
            if nz_live:
                self.emit(nz(r))
        elif n in TRANSFERS:
            dst, src = TRANSFERS[n]
            self.emit(f"{dst} = {src}")
            if nz_live:
                self.emit(nz(dst))
        elif n == "TXS":
            self.emit("sp = x")
        elif n in FLAG_OPS:
            bit, value = FLAG_OPS[n]
            self.emit(f"p |= {bit:#04x}" if value else f"p &= {~bit & 0xFF:#04x}")
        elif n == "NOP":
            self.emit("pass")
        elif n == "PHA":
            self.emit("ram[0x100 + sp] = a; sp = (sp - 1) & 0xFF")
        elif n == "PHP":
            self.emit("ram[0x100 + sp] = p | 0x30; sp = (sp - 1) & 0xFF")
        elif n == "PLA":
            self.emit("sp = (sp + 1) & 0xFF; a = ram[0x100 + sp]")
            if nz_live:
                self.emit(nz("a"))
        elif n == "PLP":
            self.emit("sp = (sp + 1) & 0xFF; p = ram[0x100 + sp] | 0x30")
        elif n in BRANCHES:
            self.branch(ins)
        elif n == "JMP" and ins.mode == "abs":
            if ins.next is None:
                self.exit(self.word(ins), cycles, 1)
        elif n == "JMP":
            self.jump_indirect(ins)
        elif n == "JSR":
            ret = (ins.addr + 2) & 0xFFFF
            self.emit(f"ram[0x100 + sp] = {ret >> 8:#04x}; sp = (sp - 1) & 0xFF; "
                      f"ram[0x100 + sp] = {ret & 0xFF:#04x}; sp = (sp - 1) & 0xFF")
            if ins.next is None:
                self.exit(self.word(ins), cycles, 1)
        elif n == "RTS":
            self.emit("sp = (sp + 1) & 0xFF; t = ram[0x100 + sp]; sp = (sp + 1) & 0xFF; "
                      "t |= ram[0x100 + sp] << 8")
            self.exit("(t + 1) & 0xFFFF", cycles, 1)
        elif n == "RTI":
            self.emit("sp = (sp + 1) & 0xFF; p = ram[0x100 + sp] | 0x30; sp = (sp + 1) & 0xFF; "
                      "t = ram[0x100 + sp]; sp = (sp + 1) & 0xFF; t |= ram[0x100 + sp] << 8")
            self.exit("t", cycles, 1)
        else:
            raise AssertionError(n)
        if self.pending_penalty:
            self.emit(f"if {self.pending_penalty}: e += 1")
            self.penalties = True
            self.max_penalty += 1
            self.pending_penalty = None
        self.cycles += cycles
        if io:
            self.emit("if io:")
            self.exit(f"{(ins.addr + ins.size) & 0xFFFF:#06x}", 0, 2)

    def read_modify_write(self, ins: Instr) -> bool:
        """ASL/LSR/ROL/ROR/INC/DEC: py65 reads, then writes, each through the page tables."""
        n = ins.name
        if ins.mode == "acc":
            self.shift(n, "a")
            return False
        ea = self.address(ins)
        io = self.read(ins, "v", ea)
        if n in ("INC", "DEC"):
            self.emit(f"v = (v {'+' if n == 'INC' else '-'} 1) & 0xFF")
            if ins.live & (N | Z):
                self.emit(nz("v"))
        else:
            self.shift(n, "v")
        return self.write(ins, "v", ea) or io

    def shift(self, n: str, r: str) -> None:
        if n == "ASL":
            self.emit(f"t = {r} >> 7; {r} = ({r} << 1) & 0xFF")
        elif n == "ROL":
            self.emit(f"t = {r} >> 7; {r} = (({r} << 1) | (p & 1)) & 0xFF")
        elif n == "LSR":
            self.emit(f"t = {r} & 1; {r} >>= 1")
        else:
            self.emit(f"t = {r} & 1; {r} = ({r} >> 1) | ((p & 1) << 7)")
        self.emit(f"p = (p & 0x7C) | t | ({r} & 0x80 if {r} else 2)")

    def branch(self, ins: Instr) -> None:
        flag, when_set = BRANCHES[ins.name]
        test = f"p & {flag:#04x}" if when_set else f"not p & {flag:#04x}"
        after = (ins.addr + 2) & 0xFFFF
        self.emit(f"if {test}:")
        if ins.operand is not None:
            off = ins.operand
            target = (after + (off - 256 if off & 0x80 else off)) & 0xFFFF
            extra = 2 if (after ^ target) & 0xFF00 else 1
            self.exit(f"{target:#06x}", 2 + extra, 2)
            return
        # RAM: the offset may have changed; the penalty follows the target
        self.emit(f"t = ram[{ins.addr + 1:#06x}]; "
                  f"t = ({after} + t - 256 if t & 0x80 else {after} + t) & 0xFFFF", 2)
        self.emit(f"if (t ^ {after}) & 0xFF00: e += 1", 2)
        self.penalties = True
        self.max_penalty += 1
        self.exit("t", 3, 2)

    def jump_indirect(self, ins: Instr) -> None:
        """JMP (ind): the NMOS pointer's high byte comes from the start of the same page."""
        cycles = CYCLES[ins.op]
        if ins.operand is not None:
            ptr = ins.operand
            hi = (ptr & 0xFF00) | ((ptr + 1) & 0xFF)
            if self.cmap.readers[ptr >> 8] is None:
                self.exit(f"ram[{ptr:#06x}] | ram[{hi:#06x}] << 8", cycles, 1)
                return
            self.emit(f"ea = {ptr:#06x}")
        else:
            self.emit(f"ea = {self.word(ins)}")
        self.emit("if readers[ea >> 8] is None:")
        self.emit("t = ram[ea] | ram[(ea & 0xFF00) | ((ea + 1) & 0xFF)] << 8", 2)
        self.emit("else:")
        self.sync(ins, 2)
        self.emit("t = cpu.WrapAt(ea)", 2)
        self.exit("t", cycles, 1)


def translate(ram, start: int, cmap: CodeMap):
    """(source, function name, maximum cycles, trace) of the trace at start, or None."""
    trace = form_trace(ram, start, cmap)
    if trace is None:
        return None
    source, maximum = Generator(trace, cmap).generate()
    return source, f"trace_{start:04x}", maximum, trace
