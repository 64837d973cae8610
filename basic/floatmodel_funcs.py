"""Bit-exact Python model of the float package's functions (LOG, EXP, ^, SQR, SIN, COS, TAN, RND).

POLY, ODD, LOG, EXP, ^ (FPWRT), SQR, SIN, COS, TAN and RND of AIM 65 BASIC V1.1,
written from ../shared/reference/aim65-basic-math.md section 10 on top of the core
model `basic.floatmodel`. Each step mirrors one call of our 6502 code
(basic/src/polynomial.oph, logexp.oph, power.oph, trig.oph, rnd.oph), with the
same operand in ARG, so the two can be compared byte for byte.

Two helpers name the ways a value moves:
- `store(f)`: MOVMF to a temporary and back, i.e. the packed Round(f) as a later
  MOVFM/FADD/FMULT sees it (X = 0); also what MOVAF puts in ARG;
- `rounded(f)`: FAC after MOVMF/MOVAF, Round(f) in place with X = 0.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

from basic.floatmodel import (
    Fac,
    FloatOverflow,
    IllegalQuantity,
    fadd,
    fcomp,
    fdiv,
    fmul,
    fsub,
    float_byte,
    int_,
    negate,
    normalise,
    pack,
    qint,
    round_,
    unpack,
)


def _c(*b: int) -> Fac:
    return unpack(bytes(b))


def _table(*rows: tuple[int, ...]) -> list[Fac]:
    return [_c(*r) for r in rows]


# ---- constants (math 10.2) ----------------------------------------------------
ONE = _c(0x81, 0x00, 0x00, 0x00, 0x00)
HALF = _c(0x80, 0x00, 0x00, 0x00, 0x00)
QUARTER = _c(0x7F, 0x00, 0x00, 0x00, 0x00)
SQRHALF = _c(0x80, 0x35, 0x04, 0xF3, 0x34)
SQR2 = _c(0x81, 0x35, 0x04, 0xF3, 0x34)
NEGHALF = _c(0x80, 0x80, 0x00, 0x00, 0x00)
LN2 = _c(0x80, 0x31, 0x72, 0x17, 0xF8)
LOG2E = _c(0x81, 0x38, 0xAA, 0x3B, 0x29)
HALFPI = _c(0x81, 0x49, 0x0F, 0xDA, 0xA2)
TWOPI = _c(0x83, 0x49, 0x0F, 0xDA, 0xA2)
RND_C1 = _c(0x98, 0x35, 0x44, 0x7A, 0x68)
RND_C2 = _c(0x68, 0x28, 0xB1, 0x46, 0x20)
RND_SEED0 = bytes([0x80, 0x4F, 0xC7, 0x52, 0x58])  # the ROM's bytes; cold start copies only 4

POLY_LOG = _table((0x7F, 0x5E, 0x56, 0xCB, 0x79), (0x80, 0x13, 0x9B, 0x0B, 0x64),
                  (0x80, 0x76, 0x38, 0x93, 0x16), (0x82, 0x38, 0xAA, 0x3B, 0x20))
POLY_EXP = _table((0x71, 0x34, 0x58, 0x3E, 0x56), (0x74, 0x16, 0x7E, 0xB3, 0x1B),
                  (0x77, 0x2F, 0xEE, 0xE3, 0x85), (0x7A, 0x1D, 0x84, 0x1C, 0x2A),
                  (0x7C, 0x63, 0x59, 0x58, 0x0A), (0x7E, 0x75, 0xFD, 0xE7, 0xC6),
                  (0x80, 0x31, 0x72, 0x18, 0x10), (0x81, 0x00, 0x00, 0x00, 0x00))
POLY_SIN = _table((0x84, 0xE6, 0x1A, 0x2D, 0x1B), (0x86, 0x28, 0x07, 0xFB, 0xF8),
                  (0x87, 0x99, 0x68, 0x89, 0x01), (0x87, 0x23, 0x35, 0xDF, 0xE1),
                  (0x86, 0xA5, 0x5D, 0xE7, 0x28), (0x83, 0x49, 0x0F, 0xDA, 0xA2))


def store(f: Fac) -> Fac:
    """The value a temporary holds after MOVMF, as unpacked again (X = 0)."""
    return unpack(pack(f))


def rounded(f: Fac) -> Fac:
    """FAC after MOVMF or MOVAF: Round(f) in place, X cleared."""
    return replace(round_(f), ext=0)


def sign(f: Fac) -> int:
    """SIGN: +1, 0, -1."""
    if f.e == 0:
        return 0
    return -1 if f.sign else 1


# ---- 10.1 polynomials -----------------------------------------------------------
def poly(x: Fac, table: list[Fac]) -> Fac:
    """Horner: z = Round(x); c0*z + c1, then (z*acc) + ci."""
    z = store(x)
    fac = fmul(table[0], rounded(x))
    fac = fadd(table[1], fac)
    for c in table[2:]:
        fac = fmul(z, fac)
        fac = fadd(c, fac)
    return fac


def odd(x: Fac, table: list[Fac]) -> tuple[Fac, Fac]:
    """x' * POLY(x'*x'), x' = Round(x). Returns (result, x' as left in TEMP1)."""
    xr = store(x)
    fac = fmul(xr, rounded(x))
    fac = poly(fac, table)
    return fmul(xr, fac), xr


# ---- 10.3 LOG, 10.4 EXP -----------------------------------------------------------
def log(x: Fac) -> Fac:
    if sign(x) != 1:
        raise IllegalQuantity
    n = x.e - 128
    fac = replace(x, e=0x80)
    fac = fadd(SQRHALF, fac)
    fac = fdiv(SQR2, fac)
    fac = fsub(ONE, fac)
    fac, _ = odd(fac, POLY_LOG)
    fac = fadd(NEGHALF, fac)
    t2 = store(fac)
    fac = float_byte(n & 0xFF)
    fac = fadd(t2, fac)
    return fmul(LN2, fac)


def exp(x: Fac) -> Fac:
    fac = fmul(LOG2E, x)
    e, m, xb = fac.e, fac.m, fac.ext + 0x50
    if xb > 0xFF:                       # the bias carries into the mantissa
        xb -= 0x100
        m += 1
        if m > 0xFFFFFFFF:
            m, e = 0x80000000, e + 1
            if e == 256:
                raise FloatOverflow
    v = Fac(e, m, 0, fac.sign)
    t1 = store(v)
    v = rounded(v)
    if v.e >= 0x88:
        if not v.sign:
            raise FloatOverflow
        return replace(v, e=0, sign=0)
    big_f = int_(v)
    j = qint(v) & 0xFF
    if j == 0x7F:
        raise FloatOverflow
    t2 = store(big_f)
    fac = replace(t1, ext=xb)
    fac = negate(fsub(t2, fac))
    fac = poly(fac, POLY_EXP)
    if j == 0x80:
        return replace(fac, e=0, sign=0)
    j = j - 256 if j & 0x80 else j
    e = fac.e + j
    if e >= 256:
        raise FloatOverflow
    if e <= 0:
        return replace(fac, e=0, sign=0)
    return replace(fac, e=e, sign=0)


# ---- 10.5 ^ and SQR -----------------------------------------------------------------
def fpwrt(arg: Fac, fac: Fac, charac: int = 0) -> Fac:
    """FAC := ARG ^ FAC. `charac` is CHARAC before the call: the parity of a
    negative base comes from it when INT returns early (|y| >= 2^31)."""
    if fac.e == 0:
        return ONE
    if arg.e == 0:
        return replace(fac, e=0, sign=0)
    t3 = store(fac)
    x = replace(arg, ext=0)
    t1 = store(x)
    odd_power = 0
    if x.sign:
        big_f = int_(t3)
        if fcomp(t3, big_f) != 0:
            raise IllegalQuantity
        if t3.e < 0xA0:
            charac = qint(t3) & 0xFF
        odd_power = charac & 1
    f = replace(t1, sign=0)
    f = log(f)
    f = fmul(t3, f)
    f = exp(f)
    return negate(f) if odd_power else f


def sqr(x: Fac) -> Fac:
    return fpwrt(rounded(x), HALF)


# ---- 10.6 SIN, COS, TAN -----------------------------------------------------------------
@dataclass(frozen=True)
class SinResult:
    value: Fac
    w: Fac              # Round(w) left in TEMP1
    flag: int           # CPRMASK after the call


def sin_full(x: Fac, flag: int = 0) -> SinResult:
    t1 = store(x)
    fac = fdiv(t1, TWOPI)
    u = store(fac)
    fac = int_(rounded(fac))
    fac = fsub(u, fac)
    fac = fsub(QUARTER, fac)
    if sign(fac) >= 0:
        fac = fadd(QUARTER, negate(fac))
    else:
        fac = fadd(HALF, fac)
        if sign(fac) < 0:
            fac = negate(fadd(QUARTER, fac))
        else:
            flag ^= 0xFF
            fac = negate(fadd(QUARTER, negate(fac)))
    value, w = odd(fac, POLY_SIN)
    return SinResult(value, w, flag)


def sin(x: Fac) -> Fac:
    return sin_full(x).value


def cos(x: Fac) -> Fac:
    return sin(fadd(HALFPI, x))


def tan(x: Fac) -> Fac:
    r = sin_full(rounded(x), 0)
    t3 = store(r.value)
    fac = fadd(QUARTER, negate(replace(r.w, sign=0)))
    if r.flag:
        fac = negate(fac)
    c, _ = odd(fac, POLY_SIN)
    return fdiv(t3, c)


# ---- 10.8 RND ---------------------------------------------------------------------------
def rnd(x: Fac, seed: bytes) -> tuple[Fac, bytes]:
    """RND(x) with the 5 seed bytes at $D7. Returns (FAC, new seed)."""
    s = sign(x)
    if s == 0:
        return unpack(seed), bytes(seed)
    fac = x
    if s > 0:
        fac = fadd(RND_C2, fmul(RND_C1, unpack(seed)))
    m1, m4 = fac.m >> 24, fac.m & 0xFF
    m = (m4 << 24) | (fac.m & 0x00FFFF00) | m1
    fac = normalise(0x80, (m << 8) | fac.e, 0)
    return rounded(fac), pack(fac)
