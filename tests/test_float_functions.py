"""The float package's functions (LOG, EXP, ^, SQR, SIN, COS, TAN, RND): 6502 code against the
bit-exact model.

Each routine of basic/src/{polynomial,logexp,power,trig,rnd}.oph is called on a bare
py65 CPU (the BASIC ROM at $B000, a JSR stub in RAM), with FAC (and ARG for ^) poked
in, and FAC read back with its extension byte. The model is basic/floatmodel_funcs.py;
the ROM examples are those of aim65-basic-math.md sections 10-11.
"""
from __future__ import annotations

import random
from dataclasses import replace

import pytest
from py65.devices.mpu6502 import MPU

from basic import floatmodel as fm
from basic import floatmodel_funcs as ff
from basic.build import basic_rom

FAC, FACSIGN, ARG, FACEXT, CPRMASK, CHARAC, RNDSEED = 0xA9, 0xAE, 0xB1, 0xB8, 0x0F, 0x06, 0xD7
STUB, STUB_END = 0x0400, 0x0403
ERRORS = {"FCERR": fm.IllegalQuantity, "OVERR": fm.FloatOverflow, "DZERR": fm.DivisionByZero}


class Cpu:
    """The ROM image on a py65 CPU, with FAC/ARG accessors and a JSR stub."""

    def __init__(self) -> None:
        rom = basic_rom()
        self.labels = rom.labels
        self.mem = [0] * 0x10000
        self.mem[0xB000:0xB000 + len(rom.image)] = list(rom.image)
        self.cpu = MPU(memory=self.mem)
        self.stops = {rom.labels[name]: exc for name, exc in ERRORS.items() if name in rom.labels}

    def put_fac(self, f: fm.Fac) -> None:
        m = f.m
        self.mem[FAC:FAC + 6] = [f.e, m >> 24, (m >> 16) & 0xFF, (m >> 8) & 0xFF, m & 0xFF,
                                 0x80 if f.sign else 0]
        self.mem[FACEXT] = f.ext

    def put_arg(self, f: fm.Fac) -> None:
        m = f.m
        self.mem[ARG:ARG + 6] = [f.e, m >> 24, (m >> 16) & 0xFF, (m >> 8) & 0xFF, m & 0xFF,
                                 0x80 if f.sign else 0]
        self.mem[0xB7] = (0x80 if f.sign else 0) ^ self.mem[FACSIGN]

    def fac(self) -> fm.Fac:
        e, m1, m2, m3, m4, s = self.mem[FAC:FAC + 6]
        return fm.Fac(e, (m1 << 24) | (m2 << 16) | (m3 << 8) | m4, self.mem[FACEXT], s >> 7)

    def call(self, name: str, max_steps: int = 400_000) -> fm.Fac:
        """JSR to the label; raise the model's exception if a BASIC error routine is reached."""
        target = self.labels[name]
        self.mem[STUB:STUB_END] = [0x20, target & 0xFF, target >> 8]
        cpu, mem, stops = self.cpu, self.mem, self.stops
        cpu.pc, cpu.sp = STUB, 0xFF
        for _ in range(max_steps):
            pc = cpu.pc
            if pc == STUB_END:
                return self.fac()
            if pc in stops:
                raise stops[pc]
            if mem[pc] == 0x00:
                raise AssertionError(f"BRK at ${pc:04X} (an unwritten stub?) calling {name}")
            cpu.step()
        raise AssertionError(f"{name} did not return")


@pytest.fixture(scope="module")
def cpu() -> Cpu:
    return Cpu()


def lit(text: str) -> fm.Fac:
    """A literal as FIN leaves it (unrounded)."""
    return fm.fin(text)[0]


def stored(f: fm.Fac) -> bytes:
    return fm.pack(f)


def same(a: fm.Fac, b: fm.Fac) -> bool:
    """Bit-identical FACs (exponent, mantissa, extension, sign)."""
    return (a.e, a.m, a.ext, a.sign) == (b.e, b.m, b.ext, b.sign)


def run1(cpu: Cpu, name: str, x: fm.Fac):
    """One call: the 6502 result, or the exception class it raised."""
    cpu.put_fac(x)
    try:
        return cpu.call(name)
    except (fm.FloatOverflow, fm.IllegalQuantity, fm.DivisionByZero) as exc:
        return type(exc)


def model1(fn, *args):
    try:
        return fn(*args)
    except (fm.FloatOverflow, fm.IllegalQuantity, fm.DivisionByZero) as exc:
        return type(exc)


def check(got, want, what: str) -> None:
    if isinstance(want, type) or isinstance(got, type):
        assert got == want, f"{what}: 6502 {got}, model {want}"
    else:
        assert same(got, want), f"{what}: 6502 {got}, model {want}"


# ---- ROM examples (math 10-11) ----------------------------------------------------
EXAMPLES = [
    ("SIN", "1", "80 57 6A A4 78"),
    ("COS", "1", "80 0A 51 40 7E"),
    ("TAN", "1", "81 47 59 22 E5"),
    ("COS", "0", "80 7F FF FF FF"),
    ("SIN", "0", "00 49 0F DA A2"),
    ("LOG", "10", "82 13 5D 8D DE"),
    ("LOG", "2", "80 31 72 17 F8"),
    ("EXP", "1", "82 2D F8 54 59"),
    ("EXP", "0", "81 00 00 00 00"),
    ("SQR", "2", "81 35 04 F3 34"),
]


@pytest.mark.parametrize("name,arg,want", EXAMPLES)
def test_rom_examples(cpu, name, arg, want):
    got = run1(cpu, name, lit(arg))
    assert stored(got).hex(" ").upper() == want


def test_log_one_is_zero(cpu):
    assert run1(cpu, "LOG", lit("1")).e == 0


@pytest.mark.parametrize("arg,text", [("3.14159265", " 3.6572952E-09")])
def test_sin_pi_digits(cpu, arg, text):
    assert fm.fout(run1(cpu, "SIN", lit(arg))) == text


def test_exp_range(cpu):
    assert fm.fout(run1(cpu, "EXP", lit("88"))) == " 1.65163625E+38"
    assert fm.fout(run1(cpu, "EXP", fm.negate(lit("88")))) == " 6.05460193E-39"
    assert run1(cpu, "EXP", lit("88.5")) is fm.FloatOverflow
    assert stored(run1(cpu, "EXP", fm.negate(lit("89")))).hex(" ").upper() == "00 00 66 5D 22"


def power(cpu: Cpu, x: fm.Fac, y: fm.Fac):
    """x ^ y as the evaluator calls FPWRT: ARG = Round(x), FAC = y."""
    cpu.put_fac(y)
    cpu.put_arg(ff.rounded(x))
    try:
        return cpu.call("FPWRT")
    except (fm.FloatOverflow, fm.IllegalQuantity, fm.DivisionByZero) as exc:
        return type(exc)


@pytest.mark.parametrize("x,y,want", [
    ("10", "2", "87 48 00 00 01"),
    ("2", ".5", "81 35 04 F3 34"),
    ("-2", "3", "84 80 00 00 00"),
    ("0", "3", "00 40 00 00 00"),
    ("0", "0", "81 00 00 00 00"),
    ("10", "-2", "7A 23 D7 0A 3D"),
])
def test_power_examples(cpu, x, y, want):
    got = power(cpu, lit(x), lit(y))
    assert stored(got).hex(" ").upper() == want


def test_power_errors(cpu):
    assert power(cpu, lit("-8"), fm.fdiv(lit("1"), lit("3"))) is fm.IllegalQuantity
    assert run1(cpu, "SQR", fm.negate(lit("1"))) is fm.IllegalQuantity
    assert run1(cpu, "LOG", lit("0")) is fm.IllegalQuantity
    assert run1(cpu, "LOG", fm.negate(lit("2"))) is fm.IllegalQuantity


def test_exp_of_log(cpu):
    assert stored(run1(cpu, "EXP", run1(cpu, "LOG", lit("2")))).hex(" ").upper() == "82 00 00 00 00"


def test_rnd_sequence(cpu):
    cpu.mem[RNDSEED:RNDSEED + 5] = [0x80, 0x4F, 0xC7, 0x52, 0x00]
    texts, seeds = [], []
    for _ in range(3):
        texts.append(fm.fout(run1(cpu, "RND", lit("1"))))
        seeds.append(bytes(cpu.mem[RNDSEED:RNDSEED + 5]).hex(" ").upper())
    assert texts == [" .270011996", " .139756248", " .690102028"]
    assert seeds == ["7F 0A 3F 03 27", "7E 0F 1C 43 0E", "80 30 AA 86 CB"]
    assert fm.fout(run1(cpu, "RND", fm.negate(lit("1")))) == " 2.99196472E-08"
    assert bytes(cpu.mem[RNDSEED:RNDSEED + 5]).hex(" ").upper() == "68 00 81 00 00"
    assert fm.fout(run1(cpu, "RND", fm.negate(lit("2.5")))) == " 3.73711373E-08"
    assert fm.fout(run1(cpu, "RND", lit("0"))) == " 3.73711373E-08"


# ---- many arguments: 6502 against the model --------------------------------------------
def random_fac(rng: random.Random, lo_e: int, hi_e: int, signed: bool = True) -> fm.Fac:
    """A random FAC with exponent in [lo_e, hi_e] and a random extension byte."""
    m = rng.getrandbits(32) | 0x80000000
    if rng.random() < 0.2:                      # values with short mantissas too
        m &= 0xFFFF0000 if rng.random() < 0.5 else 0xFFFFFF00
    return fm.Fac(rng.randint(lo_e, hi_e), m, rng.getrandbits(8), rng.getrandbits(1) if signed else 0)


# (routine, model, exponent range, signed, count)
SWEEPS = [
    ("LOG", ff.log, (0x01, 0xFF), True, 120),
    ("EXP", ff.exp, (0x60, 0x89), True, 90),
    ("SQR", ff.sqr, (0x01, 0xFF), True, 80),
    ("SIN", ff.sin, (0x50, 0xA8), True, 90),
    ("COS", ff.cos, (0x50, 0xA8), True, 60),
    ("TAN", ff.tan, (0x60, 0x98), True, 60),
]


@pytest.mark.parametrize("name,fn,erange,signed,count", SWEEPS, ids=[s[0] for s in SWEEPS])
def test_sweep(cpu, name, fn, erange, signed, count):
    rng = random.Random(sum(map(ord, name)) * 1981)
    for i in range(count):
        x = random_fac(rng, *erange, signed=signed)
        check(run1(cpu, name, x), model1(fn, x), f"{name}({x}) #{i}")


EDGES = ["88", "88.02", "88.03", "-88.7", "-88.72", "-88.73", "-89", "-90", "127", "-127",
         "1E-30", "-1E-30", "1E30", "1.5707963", "1.57079633", "4.71238898", "3.14159265", "6.28318531",
         ".785398163", "2.35619449", "-.785398163", "1E9", "-1E9", "2147483647", "2147483648",
         ".5", ".25", "4", "1024", "1E-38", "3E-39", "1.70141183E38", ".999999999", "1.00000001"]


@pytest.mark.parametrize("name,fn", [("LOG", ff.log), ("EXP", ff.exp), ("SQR", ff.sqr), ("SIN", ff.sin),
                                     ("COS", ff.cos), ("TAN", ff.tan)])
def test_edges(cpu, name, fn):
    for text in EDGES:
        for x in (lit(text), fm.negate(lit(text)), replace(lit(text), ext=0xC1)):
            check(run1(cpu, name, x), model1(fn, x), f"{name}({x})")


def test_sweep_power(cpu):
    rng = random.Random(7)
    for i in range(60):
        x = random_fac(rng, 0x70, 0x90, signed=False)
        y = random_fac(rng, 0x78, 0x86, signed=True)
        if rng.random() < 0.3:                  # negative bases with integer powers
            x = fm.negate(x)
            y = fm.from_int(rng.randint(-9, 9))
        xr = ff.rounded(x)
        check(power(cpu, x, y), model1(ff.fpwrt, xr, y), f"{x} ^ {y} #{i}")


def test_sweep_rnd(cpu):
    rng = random.Random(11)
    seed = ff.RND_SEED0[:4] + bytes([0x00])
    cpu.mem[RNDSEED:RNDSEED + 5] = list(seed)
    for i in range(150):
        x = lit("1") if rng.random() < 0.8 else random_fac(rng, 0x01, 0xFF)
        want, seed = ff.rnd(x, seed)
        check(run1(cpu, "RND", x), want, f"RND({x}) #{i}")
        assert bytes(cpu.mem[RNDSEED:RNDSEED + 5]) == seed


def test_poly_and_odd_direct(cpu):
    """POLY and ODD on the EXP and LOG tables, entered with A/Y = the table."""
    rng = random.Random(5)
    for name, fn, table_label, table in (("POLY", ff.poly, "POLY_EXP", ff.POLY_EXP),
                                         ("ODD", lambda x, t: ff.odd(x, t)[0], "POLY_LOG", ff.POLY_LOG)):
        addr = cpu.labels[table_label]
        for _ in range(6):
            x = random_fac(rng, 0x78, 0x80)
            cpu.put_fac(x)
            cpu.cpu.a, cpu.cpu.y = addr & 0xFF, addr >> 8
            check(cpu.call(name), fn(x, table), f"{name}({x})")


def test_tan_clears_and_sin_toggles_flag(cpu):
    cpu.mem[CPRMASK] = 0
    run1(cpu, "SIN", lit("2"))                  # 2 rad is in the second quarter turn
    assert cpu.mem[CPRMASK] == 0xFF
    cpu.mem[CPRMASK] = 0x55
    got = run1(cpu, "TAN", lit("2"))
    check(got, ff.tan(lit("2")), "TAN(2)")


def test_unrounded_argument_counts(cpu):
    """The extension byte of the argument reaches the first Round."""
    x = replace(lit("1"), ext=0x80)             # rounds up to 1 + 2^-31
    check(run1(cpu, "SIN", x), ff.sin(x), "SIN(1+)")
    assert not same(ff.sin(x), ff.sin(lit("1")))


# ---- conformance transcripts: the functions on the 6502, the glue in the core model --------
class Rom6502Funcs:
    """The functions as the 6502 computes them; expressions around them use the core model."""

    def __init__(self, cpu: Cpu) -> None:
        self.cpu = cpu

    def __getattr__(self, name: str):
        return lambda x: self.cpu_call(name.upper(), x)

    def cpu_call(self, name: str, x: fm.Fac) -> fm.Fac:
        self.cpu.put_fac(x)
        return self.cpu.call(name)

    def fpwrt(self, x: fm.Fac, y: fm.Fac) -> fm.Fac:
        return power(self.cpu, x, y)


def transcript_tokens(name: str) -> list[str]:
    """The numbers a program printed after RUN in a genuine-ROM transcript."""
    from basic.conformance import conformance_dir
    text = (conformance_dir() / f"{name}.out").read_text(encoding="latin-1")
    return text.split("\nRUN\n", 1)[1].split()


def printed(values: list[fm.Fac]) -> list[str]:
    return [fm.fout(v).strip() for v in values]


def test_transcript_math_table(cpu):
    f, st, out = Rom6502Funcs(cpu), ff.store, []
    for i in range(1, 13):
        x = st(fm.fdiv(st(fm.from_int(i)), lit("7")))
        out += [f.sin(x), f.cos(x), f.sqr(x), f.log(x), f.exp(x), f.tan(x),
                f.fpwrt(x, lit("1.5")), fm.fmul(ff.rounded(fm.fmul(x, x)), x)]
    assert printed(out) == transcript_tokens("math_table")


def test_transcript_math_wide(cpu):
    f, st, out = Rom6502Funcs(cpu), ff.store, []
    for i in range(-5, 6):
        x = st(fm.fmul(st(fm.from_int(i)), lit("3.7")))
        out += [f.sin(x), f.cos(x), f.exp(fm.fdiv(x, lit("2")))]
    for i in range(1, 9):
        n = st(fm.from_int(i))
        x = st(fm.fadd(ff.rounded(f.fpwrt(lit("10"), n)), fm.fdiv(n, lit("3"))))
        out += [f.sqr(x), f.log(x)]
    assert printed(out) == transcript_tokens("math_wide")


def test_transcript_leg_math(cpu):
    """The leg-length arithmetic of the thesis program, operand by operand as BASIC evaluates it."""
    f, st, rd, out = Rom6502Funcs(cpu), ff.store, ff.rounded, []
    data = [0, 0, 0, 10, 5, -10, 30, -30, 15, -15, 20, 25]
    for j in range(4):
        angles = [st(lit(str(v))) for v in data[3 * j:3 * j + 3]]
        rad = [st(fm.fmul(rd(fm.fdiv(a, lit("180"))), lit("3.14159"))) for a in angles]
        s1, s2, s3 = (st(f.sin(r)) for r in rad)
        c1, c2, c3 = (st(f.cos(r)) for r in rad)
        left = fm.fmul(lit("9.5"), fm.fsub(rd(fm.fmul(c1, c3)), fm.fmul(rd(fm.fmul(s1, c2)), s3)))
        right = fm.fmul(lit(".75"), fm.fadd(rd(fm.fmul(c1, s3)), fm.fmul(rd(fm.fmul(s1, c2)), c3)))
        x = st(fm.fadd(rd(left), right))
        t1 = fm.fmul(rd(fm.fmul(lit("9.5"), s2)), s3)
        t2 = fm.fmul(rd(fm.fmul(lit(".75"), s2)), c3)
        z = st(fm.fadd(rd(fm.fsub(rd(t1), t2)), lit("20")))
        p1 = f.fpwrt(rd(fm.fsub(x, lit("1.78"))), lit("2"))
        p2 = f.fpwrt(rd(fm.fsub(lit(".75"), lit("2.43"))), lit("2"))
        length = st(f.sqr(fm.fadd(rd(fm.fadd(rd(p1), p2)), fm.fmul(z, z))))
        out += [length, fm.int_(fm.fmul(lit("32"), length))]
    assert printed(out) == transcript_tokens("leg_math")


@pytest.mark.parametrize("charac", [0, 1])
def test_power_parity_of_huge_exponent_is_stale_charac(cpu, charac):
    """(-x)^y with |y| >= 2^31: INT returns early, the sign comes from the old CHARAC (math 12)."""
    x, y = fm.negate(lit("1")), lit("4294967296")
    cpu.mem[CHARAC] = charac
    got = power(cpu, x, y)
    check(got, model1(ff.fpwrt, ff.rounded(x), y, charac), f"(-1)^2^32, CHARAC={charac}")
    assert got.sign == charac
