"""py65's NMOS 6502, specialised for the page-table bus.

py65 reaches memory through `ByteAt` (reads), `self.memory[addr] = v` (writes)
and its addressing-mode helpers. This subclass keeps py65's instruction
semantics and cycle counts and changes only how memory is reached:

- data reads and writes go through the bus's page tables, so device side
  effects happen exactly once per CPU access; the hot stores (STA/STX/STY,
  INC/DEC) dispatch on the page themselves instead of paying for a Python
  `__setitem__`;
- operand bytes (the bytes after the opcode), zero-page pointers and the stack
  come from the bus's backing store directly: pages 0 and 1 are always RAM, and
  code runs from RAM or ROM (unmapped pages' backing store holds their open-bus
  value). Only code executed from an I/O page would see a difference. The
  hottest instructions (zero-page loads, stores, shifts, binary ADC/SBC,
  branches, immediates, register steps) are single functions (FAST_INSTRUCTIONS).
  `set_plain_access(True)` turns all this off while a debugger hooks pages 0/1.

Undefined opcodes get a nonzero cycle count, so a runaway never freezes time.
"""
from __future__ import annotations

from py65.devices.mpu6502 import MPU

UNKNOWN_OPCODE_CYCLES = 2
CARRY, ZERO, NEGATIVE = MPU.CARRY, MPU.ZERO, MPU.NEGATIVE
NZ = ZERO | NEGATIVE
NZC = NZ | CARRY

# The N and Z bits of a result v are written out as (v & 0x80 if v else 0x02) in
# the hot paths below: a helper call per instruction costs more than the test.
# Likewise p & 0x7D clears N and Z, p & 0x7C clears N, Z and C there.


class CPU(MPU):
    cycletime = [c or UNKNOWN_OPCODE_CYCLES for c in MPU.cycletime]

    def __init__(self, bus) -> None:
        # set before MPU.__init__ so they share the instance layout of py65's own fields
        self._ram = bus.ram
        self._readers = bus.readers
        self._writers = bus.writers
        self._plain = False
        MPU.__init__(self, memory=bus, pc=0)

    def set_plain_access(self, plain: bool) -> None:
        """plain = True: every access, even to pages 0 and 1 and operand bytes, goes
        through the page tables (py65's generic paths), so that hooks a debugger puts
        on those pages see them all. False: the fast paths (the default)."""
        if plain == self._plain:
            return
        self._plain = plain
        if plain:
            for name in _FAST_PATHS:
                setattr(self, name, getattr(MPU, name).__get__(self))
            self.instruct = MPU.instruct
        else:
            for name in _FAST_PATHS + ("instruct",):
                delattr(self, name)

    # -- data access through the page tables ------------------------------

    def ByteAt(self, addr):
        rd = self._readers[addr >> 8]
        if rd is None:
            return self._ram[addr]
        return rd(addr)

    def write(self, addr, value):
        wr = self._writers[addr >> 8]
        if wr is None:
            self._ram[addr] = value
        else:
            wr(addr, value)

    def opSTA(self, x):
        self.write(x(), self.a)

    def opSTX(self, y):
        self.write(y(), self.x)

    def opSTY(self, x):
        self.write(x(), self.y)

    def opINCR(self, x):
        if x is None:
            value = self.a = (self.a + 1) & 0xFF
        else:
            addr = x()
            value = (self.ByteAt(addr) + 1) & 0xFF
            self.write(addr, value)
        self.p = (self.p & ~(ZERO | NEGATIVE)) | (value & NEGATIVE if value else ZERO)

    def opDECR(self, x):
        if x is None:
            value = self.a = (self.a - 1) & 0xFF
        else:
            addr = x()
            value = (self.ByteAt(addr) - 1) & 0xFF
            self.write(addr, value)
        self.p = (self.p & ~(ZERO | NEGATIVE)) | (value & NEGATIVE if value else ZERO)

    def _shift(self, x, rotate_in, left):
        """ASL/ROL (left) or LSR/ROR on A (x is None) or memory; rotate_in = carry bit to shift in."""
        value = self.a if x is None else self.ByteAt(addr := x())
        if left:
            carry = value >> 7
            value = ((value << 1) | rotate_in) & 0xFF
        else:
            carry = value & 1
            value = (value >> 1) | (rotate_in << 7)
        self.p = (self.p & ~NZC) | carry | (value & 0x80 if value else 0x02)
        if x is None:
            self.a = value
        else:
            self.write(addr, value)

    def opASL(self, x):
        self._shift(x, 0, True)

    def opROL(self, x):
        self._shift(x, self.p & CARRY, True)

    def opLSR(self, x):
        self._shift(x, 0, False)

    def opROR(self, x):
        self._shift(x, self.p & CARRY, False)

    # -- operand fetches at PC, zero-page pointers, the stack -------------

    def ImmediateByte(self):
        return self._ram[self.pc]

    ZeroPageAddr = ImmediateByte

    def ZeroPageXAddr(self):
        return (self.x + self._ram[self.pc]) & 0xFF

    def ZeroPageYAddr(self):
        return (self.y + self._ram[self.pc]) & 0xFF

    def IndirectXAddr(self):
        ram = self._ram
        zp = (ram[self.pc] + self.x) & 0xFF
        return ram[zp] | ram[(zp + 1) & 0xFF] << 8

    def IndirectYAddr(self):
        ram = self._ram
        zp = ram[self.pc]
        a1 = ram[zp] | ram[(zp + 1) & 0xFF] << 8
        a2 = (a1 + self.y) & 0xFFFF
        if self.addcycles and (a1 ^ a2) & 0xFF00:
            self.excycles += 1
        return a2

    def AbsoluteAddr(self):
        pc, ram = self.pc, self._ram
        return ram[pc] | ram[pc + 1] << 8

    def AbsoluteXAddr(self):
        pc, ram = self.pc, self._ram
        a1 = ram[pc] | ram[pc + 1] << 8
        a2 = (a1 + self.x) & 0xFFFF
        if self.addcycles and (a1 ^ a2) & 0xFF00:
            self.excycles += 1
        return a2

    def AbsoluteYAddr(self):
        pc, ram = self.pc, self._ram
        a1 = ram[pc] | ram[pc + 1] << 8
        a2 = (a1 + self.y) & 0xFFFF
        if self.addcycles and (a1 ^ a2) & 0xFF00:
            self.excycles += 1
        return a2

    def stPush(self, z):
        sp = self.sp
        self._ram[0x100 + sp] = z & 0xFF
        self.sp = (sp - 1) & 0xFF

    def stPop(self):
        sp = self.sp = (self.sp + 1) & 0xFF
        return self._ram[0x100 + sp]


# -- the hottest instructions in one call each --------------------------------
# (zero-page operands, branches, immediates: page 0 is always RAM and code runs
# from RAM or ROM; the same results and cycle counts as py65's generic paths)

def _lda_zp(cpu):
    ram = cpu._ram
    v = cpu.a = ram[ram[cpu.pc]]
    cpu.p = (cpu.p & 0x7D) | (v & 0x80 if v else 0x02)
    cpu.pc += 1


def _ldx_zp(cpu):
    ram = cpu._ram
    v = cpu.x = ram[ram[cpu.pc]]
    cpu.p = (cpu.p & 0x7D) | (v & 0x80 if v else 0x02)
    cpu.pc += 1


def _ldy_zp(cpu):
    ram = cpu._ram
    v = cpu.y = ram[ram[cpu.pc]]
    cpu.p = (cpu.p & 0x7D) | (v & 0x80 if v else 0x02)
    cpu.pc += 1


def _lda_zpx(cpu):
    ram = cpu._ram
    v = cpu.a = ram[(ram[cpu.pc] + cpu.x) & 0xFF]
    cpu.p = (cpu.p & 0x7D) | (v & 0x80 if v else 0x02)
    cpu.pc += 1


def _sta_zp(cpu):
    ram = cpu._ram
    ram[ram[cpu.pc]] = cpu.a
    cpu.pc += 1


def _stx_zp(cpu):
    ram = cpu._ram
    ram[ram[cpu.pc]] = cpu.x
    cpu.pc += 1


def _sty_zp(cpu):
    ram = cpu._ram
    ram[ram[cpu.pc]] = cpu.y
    cpu.pc += 1


def _sta_zpx(cpu):
    ram = cpu._ram
    ram[(ram[cpu.pc] + cpu.x) & 0xFF] = cpu.a
    cpu.pc += 1


def _rol_zp(cpu):
    ram = cpu._ram
    addr = ram[cpu.pc]
    old = ram[addr]
    v = ram[addr] = ((old << 1) | (cpu.p & CARRY)) & 0xFF
    cpu.p = (cpu.p & 0x7C) | (old >> 7) | (v & 0x80 if v else 0x02)
    cpu.pc += 1


def _ror_zp(cpu):
    ram = cpu._ram
    addr = ram[cpu.pc]
    old = ram[addr]
    v = ram[addr] = (old >> 1) | ((cpu.p & CARRY) << 7)
    cpu.p = (cpu.p & 0x7C) | (old & 1) | (v & 0x80 if v else 0x02)
    cpu.pc += 1


def _ror_zpx(cpu):
    ram = cpu._ram
    addr = (ram[cpu.pc] + cpu.x) & 0xFF
    old = ram[addr]
    v = ram[addr] = (old >> 1) | ((cpu.p & CARRY) << 7)
    cpu.p = (cpu.p & 0x7C) | (old & 1) | (v & 0x80 if v else 0x02)
    cpu.pc += 1


def _asl_zp(cpu):
    ram = cpu._ram
    addr = ram[cpu.pc]
    old = ram[addr]
    v = ram[addr] = (old << 1) & 0xFF
    cpu.p = (cpu.p & 0x7C) | (old >> 7) | (v & 0x80 if v else 0x02)
    cpu.pc += 1


def _lsr_zp(cpu):
    ram = cpu._ram
    addr = ram[cpu.pc]
    old = ram[addr]
    v = ram[addr] = old >> 1
    cpu.p = (cpu.p & 0x7C) | (old & 1) | (v & 0x80 if v else 0x02)
    cpu.pc += 1


def _inc_zp(cpu):
    ram = cpu._ram
    addr = ram[cpu.pc]
    v = ram[addr] = (ram[addr] + 1) & 0xFF
    cpu.p = (cpu.p & 0x7D) | (v & 0x80 if v else 0x02)
    cpu.pc += 1


def _dec_zp(cpu):
    ram = cpu._ram
    addr = ram[cpu.pc]
    v = ram[addr] = (ram[addr] - 1) & 0xFF
    cpu.p = (cpu.p & 0x7D) | (v & 0x80 if v else 0x02)
    cpu.pc += 1


def _make_branch(flag, taken_when_set):
    def branch(cpu):
        if bool(cpu.p & flag) != taken_when_set:
            cpu.pc += 1
            return
        pc = cpu.pc
        offset = cpu._ram[pc]
        pc += 1
        target = pc + offset - 256 if offset & 0x80 else pc + offset
        cpu.excycles += 2 if (pc ^ target) & 0xFF00 else 1
        cpu.pc = target & 0xFFFF
    return branch


def _make_load_immediate(register):
    def load(cpu):
        v = cpu._ram[cpu.pc]
        setattr(cpu, register, v)
        cpu.p = (cpu.p & 0x7D) | (v & 0x80 if v else 0x02)
        cpu.pc += 1
    return load


def _lda_imm(cpu):
    v = cpu.a = cpu._ram[cpu.pc]
    cpu.p = (cpu.p & 0x7D) | (v & 0x80 if v else 0x02)
    cpu.pc += 1


def _make_compare_immediate(register):
    def compare(cpu):
        r = getattr(cpu, register)
        v = cpu._ram[cpu.pc]
        cpu.p = (cpu.p & 0x7C) | (CARRY if r >= v else 0) | (ZERO if r == v else 0) | ((r - v) & NEGATIVE)
        cpu.pc += 1
    return compare


def _make_step_register(register, delta):
    """DEX/DEY/INX/INY."""
    def step(cpu):
        v = (getattr(cpu, register) + delta) & 0xFF
        setattr(cpu, register, v)
        cpu.p = (cpu.p & 0x7D) | (v & 0x80 if v else 0x02)
    return step


def _dex(cpu):
    v = cpu.x = (cpu.x - 1) & 0xFF
    cpu.p = (cpu.p & 0x7D) | (v & 0x80 if v else 0x02)


def _operand_imm(cpu):
    return cpu._ram[cpu.pc]


def _operand_zp(cpu):
    ram = cpu._ram
    return ram[ram[cpu.pc]]


def _operand_zpx(cpu):
    ram = cpu._ram
    return ram[(ram[cpu.pc] + cpu.x) & 0xFF]


def _make_add(operand, py65_mode, subtract):
    """ADC/SBC in binary mode; decimal mode goes to py65's opADC/opSBC."""
    def add(cpu):
        if cpu.p & 0x08:
            mode = getattr(cpu, py65_mode)
            (cpu.opSBC if subtract else cpu.opADC)(mode)
            cpu.pc += 1
            return
        a = cpu.a
        data = operand(cpu)
        p = cpu.p
        if subtract:
            result = a + (data ^ 0xFF) + (p & 1)
            overflow = (a ^ data) & (a ^ result) & 0x80
        else:
            result = a + data + (p & 1)
            overflow = ~(a ^ data) & (a ^ result) & 0x80
        p = (p & 0x3C) | (0x40 if overflow else 0) | (1 if result > 0xFF else 0)
        result &= 0xFF
        cpu.p = p | (result & 0x80 if result else 0x02)
        cpu.a = result
        cpu.pc += 1
    return add


_FAST_PATHS = ("ImmediateByte", "ZeroPageAddr", "ZeroPageXAddr", "ZeroPageYAddr", "IndirectXAddr",
               "IndirectYAddr", "AbsoluteAddr", "AbsoluteXAddr", "AbsoluteYAddr", "stPush", "stPop")

FAST_INSTRUCTIONS = {
    0xA5: _lda_zp, 0xA6: _ldx_zp, 0xA4: _ldy_zp, 0xB5: _lda_zpx,
    0x85: _sta_zp, 0x86: _stx_zp, 0x84: _sty_zp, 0x95: _sta_zpx,
    0x26: _rol_zp, 0x66: _ror_zp, 0x76: _ror_zpx, 0x06: _asl_zp, 0x46: _lsr_zp,
    0xE6: _inc_zp, 0xC6: _dec_zp,
    0x10: _make_branch(NEGATIVE, False), 0x30: _make_branch(NEGATIVE, True),
    0x50: _make_branch(MPU.OVERFLOW, False), 0x70: _make_branch(MPU.OVERFLOW, True),
    0x90: _make_branch(CARRY, False), 0xB0: _make_branch(CARRY, True),
    0xD0: _make_branch(ZERO, False), 0xF0: _make_branch(ZERO, True),
    0xA9: _lda_imm, 0xA2: _make_load_immediate("x"), 0xA0: _make_load_immediate("y"),
    0xC9: _make_compare_immediate("a"), 0xE0: _make_compare_immediate("x"),
    0xC0: _make_compare_immediate("y"),
    0xCA: _dex, 0x88: _make_step_register("y", -1), 0xE8: _make_step_register("x", 1),
    0xC8: _make_step_register("y", 1),
    0x69: _make_add(_operand_imm, "ProgramCounter", False),
    0xE9: _make_add(_operand_imm, "ProgramCounter", True),
    0x65: _make_add(_operand_zp, "ZeroPageAddr", False),
    0xE5: _make_add(_operand_zp, "ZeroPageAddr", True),
    0x75: _make_add(_operand_zpx, "ZeroPageXAddr", False),
    0xF5: _make_add(_operand_zpx, "ZeroPageXAddr", True),
}
CPU.instruct = [FAST_INSTRUCTIONS.get(op, fn) for op, fn in enumerate(MPU.instruct)]
