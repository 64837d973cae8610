"""Our 6502 float core against the Python model, over random values.

The routines are called directly on py65 (basic/floatharness.py). The ROM is
the whole BASIC ROM when it assembles, else the float core alone with stubs.
"""
from __future__ import annotations

import random

import pytest

from basic import floatmodel as fm
from basic.floatharness import BasicError, FloatHarness, standalone_rom
from test_float_model import ERROR_EXAMPLES, EXAMPLES, check_worked_example

ERRORS = {fm.FloatOverflow: "OVERR", fm.DivisionByZero: "DZERR", fm.IllegalQuantity: "FCERR"}


def _rom():
    try:
        from basic.build import basic_rom
        rom = basic_rom()
        if all(rom.image[rom.labels[n] - 0xB000] != 0 for n in ("FADDT", "FOUT", "CHRGETROM")):
            return rom
    except Exception:       # another part does not assemble right now
        pass
    return standalone_rom()


@pytest.fixture(scope="module")
def h() -> FloatHarness:
    return FloatHarness(_rom())


def rand_fac(rng: random.Random, ext: bool = True, erange=(1, 255)) -> fm.Fac:
    kind = rng.random()
    if kind < 0.04:
        return fm.Fac(0, rng.getrandbits(32), 0, 0)
    e = rng.randint(*erange)
    if kind < 0.25:        # mantissas with zero bytes (multiplication quirk, byte shifts)
        m = 0x80000000 | sum(rng.choice([0, rng.getrandbits(8)]) << s for s in (0, 8, 16, 24))
    elif kind < 0.35:      # all ones / near overflow of rounding
        m = 0xFFFFFFFF - rng.randint(0, 3)
    else:
        m = 0x80000000 | rng.getrandbits(31)
    x = rng.choice([0, 0x80, 0xFF, 0x7F, rng.getrandbits(8)]) if ext else 0
    return fm.Fac(e, m, x, rng.getrandbits(1))


def near(rng: random.Random, a: fm.Fac) -> fm.Fac:
    """A second operand close to the first (equal exponents, cancellation)."""
    f = rand_fac(rng)
    if a.e == 0 or rng.random() < 0.3:
        return f
    e = max(1, min(255, a.e + rng.randint(-2, 2)))
    m = (a.m + rng.randint(-300, 300)) & 0xFFFFFFFF | 0x80000000
    return fm.Fac(e, m, f.ext, rng.getrandbits(1))


def expect(fn, *args):
    try:
        return fn(*args)
    except tuple(ERRORS) as exc:
        return ERRORS[type(exc)]


def got(h, fn, *args):
    try:
        return fn(*args)
    except BasicError as exc:
        return exc.name


def same(a, b) -> bool:
    if isinstance(a, str) or isinstance(b, str):
        return a == b
    return (a.e, a.m, a.ext, a.sign) == (b.e, b.m, b.ext, b.sign)


def round_arg(f: fm.Fac) -> fm.Fac:
    """An operand as it sits in ARG: rounded, no extension byte."""
    try:
        return fm.Fac(*(lambda r: (r.e, r.m, 0, r.sign))(fm.round_(f)))
    except fm.FloatOverflow:
        return fm.Fac(f.e, f.m, 0, f.sign)


BINOPS = {"FADDT": fm.fadd, "FSUBT": fm.fsub, "FMULTT": fm.fmul, "FDIVT": fm.fdiv}


@pytest.mark.parametrize("label", list(BINOPS))
def test_binary_operations(h, label):
    rng = random.Random(label)
    model = BINOPS[label]
    for _ in range(700 if label != "FDIVT" else 400):
        arg = round_arg(rand_fac(rng))
        fac = near(rng, arg) if label in ("FADDT", "FSUBT") else rand_fac(rng)
        want = expect(model, arg, fac)
        have = got(h, h.binop, label, arg, fac)
        assert same(want, have), f"{label} {arg} {fac}: model {want}, rom {have}"


@pytest.mark.parametrize("label", ["ROUND", "MUL10", "DIV10", "NEGOP", "ABS", "INT", "SGN"])
def test_unary_operations(h, label):
    rng = random.Random(label)
    model = {"ROUND": fm.round_, "MUL10": fm.mul10, "DIV10": fm.div10, "NEGOP": fm.negate,
             "ABS": fm.abs_, "INT": fm.int_, "SGN": lambda f: fm.float_byte(fm.fcomp(fm.ZERO, f))}[label]
    for _ in range(300):
        fac = rand_fac(rng)
        want = expect(model, fac)
        have = got(h, h.unop, label, fac)
        if label in ("NEGOP", "ABS") and not isinstance(have, str):
            have = fm.Fac(have.e, have.m, have.ext, have.sign)
        assert same(want, have), f"{label} {fac}: model {want}, rom {have}"


def test_int_charac(h):
    rng = random.Random("charac")
    for _ in range(200):
        fac = rand_fac(rng, erange=(0x70, 0x9F))
        h.unop("INT", fac)
        assert h.mem[0x06] == fm.qint(fac) & 0xFF, fac


def test_compare(h):
    rng = random.Random("cmp")
    for _ in range(1500):
        fac = rand_fac(rng)
        p = near(rng, fac)
        if rng.random() < 0.3:      # equal down to M3, M4 close (the rounding-aware path)
            p = fm.Fac(fac.e, (fac.m & ~0xFF) | ((fac.m + rng.randint(-1, 2)) & 0xFF), 0, fac.sign)
        packed = fm.pack(fm.Fac(p.e, p.m, 0, p.sign)) if p.e else bytes([0]) + bytes(4)
        want = fm.fcomp(fm.unpack(packed), fac)
        assert h.fcomp(packed, fac) == want, f"{packed.hex()} vs {fac}"


def test_compare_quirk(h):
    fac = fm.Fac(0x81, 0x800000FF, 0x80, 0)
    p = bytes([0x81, 0x00, 0x00, 0x00, 0x00])
    assert h.fcomp(p, fac) == 0 == fm.fcomp(fm.unpack(p), fac)


def test_qint_ayint_and_integers(h):
    rng = random.Random("int")
    for _ in range(600):
        fac = rand_fac(rng, erange=(0x70, 0xA0))
        h.set_fac(fac)
        h.call("QINT")
        assert h.peek(0xAA, 4) == fm.qint(fac).to_bytes(4, "big"), fac
        want = expect(fm.ayint, fac)
        try:
            h.set_fac(fac)
            h.call("AYINT")
            have = int.from_bytes(h.peek(0xAC, 2), "big", signed=True)
        except BasicError as exc:
            have = exc.name
        assert want == have, fac
    for n in list(range(-300, 300)) + [rng.randint(-32768, 32767) for _ in range(200)] + [-32768, 32767]:
        hi, lo = (n >> 8) & 0xFF, n & 0xFF
        h.call("GIVAYF", a=hi, y=lo)
        assert same(h.fac(), fm.givayf(hi, lo)), n
        h.call("LINFLT", a=hi, x=lo)
        assert same(h.fac(), fm.linflt(hi, lo)), n
        h.call("FLOAT", a=lo)
        assert same(h.fac(), fm.float_byte(lo)), n
    for n in (0, 1, 200, 255):
        h.call("SNGFLT", y=n)
        assert same(h.fac(), fm.linflt(0, n))


def test_ayint_quirks(h):
    for bytes5, want in [(bytes([0x90, 0x80, 0x00, 0x00, 0x20]), 32767),
                         (bytes([0x90, 0x80, 0x00, 0x00, 0x00]), "FCERR"),
                         (bytes([0x8F, 0xFF, 0xFF, 0x00, 0x00]), -32768),
                         (bytes([0x90, 0x80, 0x00, 0x00, 0x1F, 0x80]), 32767),
                         (bytes([0x90, 0x80, 0x00, 0x00, 0x1F, 0x7F]), "FCERR"),
                         (bytes([0x90, 0x00, 0x00, 0x00, 0x20]), "FCERR")]:
        f = fm.unpack(bytes5[:5])
        if len(bytes5) > 5:
            f = fm.Fac(f.e, f.m, bytes5[5], f.sign)
        assert expect(fm.ayint, f) == want
        h.set_fac(f)
        try:
            h.call("AYINT")
            have = int.from_bytes(h.peek(0xAC, 2), "big", signed=True)
        except BasicError as exc:
            have = exc.name
        assert have == want


def test_pack_unpack(h):
    rng = random.Random("pack")
    for _ in range(300):
        fac = rand_fac(rng)
        h.set_fac(fac)
        have = got(h, lambda: (h.call("MOVMF", x=0x20, y=0x03), h.peek(0x0320, 5))[1])
        assert have == expect(fm.pack, fac), fac
        packed = bytes(rng.getrandbits(8) for _ in range(5))
        h.poke(0x0330, packed)
        h.call("MOVFM", a=0x30, y=0x03)
        assert same(h.fac(), fm.unpack(packed))


def rand_number_text(rng: random.Random) -> str:
    digits = "".join(rng.choice("0123456789") for _ in range(rng.randint(1, 12)))
    if rng.random() < 0.6:
        p = rng.randint(0, len(digits))
        digits = digits[:p] + "." + digits[p:]
    if rng.random() < 0.4:
        digits += "E" + rng.choice(["", "-", "+"]) + str(rng.randint(0, 45))
    return rng.choice(["", "", "-", "+"]) + digits


FIN_CASES = ["1 2 3X", "  -4.5E 2", "1E", "7E+", "2.5E\xa51", "3E\xa42", "1.5.5", "9E99", "1E-999",
             "." + "0" * 40 + "1E-90", "1" + "0" * 30, "4294967295", "4294967296", "-.", "E5", "+0"]


def test_fin(h):
    rng = random.Random("fin")
    for i in range(250 + len(FIN_CASES)):
        text = FIN_CASES[i] if i < len(FIN_CASES) else rand_number_text(rng)
        want = expect(fm.fin, text)
        have = got(h, h.fin, text)
        if isinstance(want, str) or isinstance(have, str):
            assert want == have, text
        else:
            assert same(want[0], have[0]) and want[1] == have[1], f"{text}: {want} {have}"


def test_fout(h):
    rng = random.Random("fout")
    for i in range(250):
        fac = rand_fac(rng, erange=(1, 254) if i % 5 == 0 else (0x70, 0xB0))
        want = expect(fm.fout, fac)
        assert got(h, h.fout, fac) == want, fac


def test_linprt(h):
    for n in (0, 7, 10, 1234, 65535):
        h.output.clear()
        h.call("LINPRT", a=n >> 8, x=n & 0xFF)
        assert "".join(h.output) == f" {n}"


class RomBackend:
    """The worked examples' operations done by our 6502 routines."""

    ERRORS = {"OVERR": fm.FloatOverflow, "DZERR": fm.DivisionByZero, "FCERR": fm.IllegalQuantity}

    def __init__(self, h: FloatHarness) -> None:
        self.h = h

    def _run(self, fn, *args):
        try:
            return fn(*args)
        except BasicError as exc:
            raise self.ERRORS[exc.name] from exc

    def lit(self, text):
        value, used = self._run(self.h.fin, text)
        assert used == len(text)
        return value

    def _binop(self, label, a, b):
        def run():
            self.h.set_fac(a)
            self.h.call("MOVAF")        # the left operand is rounded when stacked
            self.h.set_fac(b)
            self.h.call(label)
            return self.h.fac()
        return self._run(run)

    def add(self, a, b):
        return self._binop("FADDT", a, b)

    def sub(self, a, b):
        return self._binop("FSUBT", a, b)

    def mul(self, a, b):
        return self._binop("FMULTT", a, b)

    def div(self, a, b):
        return self._binop("FDIVT", a, b)

    def neg(self, a):
        return self.h.unop("NEGOP", a)

    def int_(self, a):
        return self.h.unop("INT", a)

    def pack(self, a):
        self.h.set_fac(a)
        self.h.call("MOVMF", x=0x40, y=0x03)
        return self.h.peek(0x0340, 5)

    def fout(self, a):
        return self.h.fout(a)


@pytest.mark.parametrize("name,expr,stored,printed,printed_a", EXAMPLES, ids=[e[0] for e in EXAMPLES])
def test_worked_examples(h, name, expr, stored, printed, printed_a):
    check_worked_example(RomBackend(h), expr, stored, printed, printed_a)


@pytest.mark.parametrize("name,expr,error", ERROR_EXAMPLES, ids=[e[0] for e in ERROR_EXAMPLES])
def test_error_examples(h, name, expr, error):
    with pytest.raises(error):
        expr(RomBackend(h))


def test_moves_and_fcompa(h):
    rng = random.Random("moves")
    for _ in range(200):
        fac, other = rand_fac(rng), rand_fac(rng, ext=False)
        low = (other.m & 0xFFFFFF).to_bytes(3, "big")
        packed = bytes([other.e, (other.m >> 24) & 0x7F | other.sign << 7]) + low
        h.poke(0x0350, packed)
        h.set_fac(fac)
        h.call("CONUPK", a=0x50, y=0x03)
        assert h.cpu.a == fac.e
        arg = h.peek(0xB1, 6)
        assert arg[:5] == bytes([other.e, (other.m >> 24) | 0x80]) + low
        assert (arg[5] ^ (0xFF if fac.sign else 0)) & 0x80 == h.mem[0xB7] & 0x80
        h.call("FCOMPA")
        assert {0x01: 1, 0x00: 0, 0xFF: -1}[h.cpu.a] == fm.fcomp(fm.unpack(packed), fac)
        h.set_fac(fac)
        h.call("SIGN")
        assert h.cpu.a == {1: 0x01, 0: 0x00, -1: 0xFF}[fm.fcomp(fm.ZERO, fac)]
        want = expect(fm.round_, fac)
        if isinstance(want, str):
            continue
        h.call("MOVAF")
        assert h.peek(0xB1, 5) == h.peek(0xA9, 5) and h.mem[0xB8] == 0
        assert (h.fac().e, h.fac().m) == (want.e, want.m)
        h.set_fac(other)
        h.call("MOVFA")
        assert (h.fac().e, h.fac().m, h.fac().ext) == (want.e, want.m, 0)


def test_exponent_edges(h):
    """Exponent sums and differences at the ?OV and underflow limits of * and /."""
    rng = random.Random("edges")
    for _ in range(6):
        for ea in (1, 2, 64, 127, 128, 129, 130, 200, 254, 255):
            for d in (-129, -128, -127, 126, 127, 128, 255 - ea, 256 - ea, 383 - ea, 384 - ea):
                ef = ea - d if -129 <= d <= 128 else d
                if not 1 <= ef <= 255:
                    continue
                arg = round_arg(fm.Fac(ea, 0x80000000 | rng.getrandbits(31), 0, rng.getrandbits(1)))
                fac = fm.Fac(ef, 0x80000000 | rng.getrandbits(31), rng.getrandbits(8), rng.getrandbits(1))
                for label in ("FMULTT", "FDIVT", "FADDT"):
                    want = expect(BINOPS[label], arg, fac)
                    assert same(want, got(h, h.binop, label, arg, fac)), (label, arg, fac)
