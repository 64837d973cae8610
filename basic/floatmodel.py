"""Bit-exact Python model of AIM 65 BASIC V1.1's 5-byte floating point.

Written from ../shared/reference/aim65-basic-math.md (sections 1-9). It is the
oracle our 6502 routines are tested against; the function models
(floatmodel_funcs.py) are built on it.

Values are `Fac` objects: the unpacked accumulator FAC (exponent, 32-bit
mantissa, extension byte, sign). ARG is a `Fac` with ext = 0. A zero has e = 0;
its mantissa bytes are kept because stored zeros carry them (math 2.5).

API (all functions are pure; errors raise the exceptions below):
    unpack(bytes5) -> Fac          pack(fac) -> bytes (rounds first)
    round_(fac)    normalise(e, v40, sign)
    fadd(arg, fac) fsub(arg, fac) fmul(arg, fac) fdiv(arg, fac)   FAC := ARG op FAC
    mul10(fac) div10(fac)          fcomp(p, fac) -> +1 / 0 / -1 (FAC vs P)
    qint(fac) -> unsigned 32-bit   int_(fac) -> Fac   ayint(fac) -> signed 16-bit
    givayf(hi, lo) linflt(hi, lo) float_byte(a)       integer -> Fac
    fin(text) -> (Fac, chars consumed)                fout(fac) -> str
    to_float(fac) -> Python float (exact value incl. ext)
"""
from __future__ import annotations

from dataclasses import dataclass, replace

MASK32 = 0xFFFFFFFF
MASK40 = (1 << 40) - 1


class FloatOverflow(Exception):
    """?OV ERROR."""


class DivisionByZero(Exception):
    """?/0 ERROR."""


class IllegalQuantity(Exception):
    """?FC ERROR."""


@dataclass(frozen=True)
class Fac:
    """The accumulator: e (0 = zero), m (32 bits, top bit set if e), ext (X), sign (0 +, 1 -)."""

    e: int
    m: int
    ext: int = 0
    sign: int = 0

    @property
    def v(self) -> int:
        """The 40-bit long mantissa M*256 + X."""
        return (self.m << 8) | self.ext

    @property

    def __repr__(self) -> str:
        return f"Fac({self.e:02X} {self.m:08X} x={self.ext:02X} {'-' if self.sign else '+'})"


ZERO = Fac(0, 0, 0, 0)


def _zero_keep(f: Fac) -> Fac:
    """A zero made by clearing only E and the sign (math 2.5)."""
    return replace(f, e=0, sign=0)


def unpack(b: bytes | list[int]) -> Fac:
    """Memory -> FAC/ARG: M1 gets its top bit, the sign is byte 1's bit 7, X = 0."""
    return Fac(b[0], ((b[1] | 0x80) << 24) | (b[2] << 16) | (b[3] << 8) | b[4], 0, b[1] >> 7)


def pack(f: Fac) -> bytes:
    """Round(FAC), then the 5 stored bytes."""
    r = round_(f)
    m = r.m
    return bytes([r.e, ((m >> 24) & 0x7F) | (r.sign << 7), (m >> 16) & 0xFF, (m >> 8) & 0xFF, m & 0xFF])


def round_(f: Fac) -> Fac:
    """Math 2.2: round half up on X's top bit; X is left shifted up by one."""
    if f.e == 0:
        return f
    bit = f.ext >> 7
    x = (f.ext << 1) & 0xFF
    if not bit:
        return replace(f, ext=x)
    m, e = f.m + 1, f.e
    if m > MASK32:
        m, e, x = 0x80000000, e + 1, x & 0x7F
        if e == 256:
            raise FloatOverflow
    return Fac(e, m, x, f.sign)


def normalise(e: int, v: int, sign: int) -> Fac:
    """Math 2.1: byte steps (32 -> zero), bit steps, then underflow to zero."""
    count = 0
    while (v >> 32) == 0:
        v = (v << 8) & MASK40
        count += 8
        if count == 32:
            return Fac(0, v >> 8, v & 0xFF, 0)
    while not (v >> 39):
        v <<= 1
        count += 1
    if count >= e:
        return Fac(0, v >> 8, v & 0xFF, 0)
    return Fac(e - count, v >> 8, v & 0xFF, sign)


def negate(f: Fac) -> Fac:
    """NEGOP: flip the sign, only if FAC <> 0."""
    return f if f.e == 0 else replace(f, sign=f.sign ^ 1)


def abs_(f: Fac) -> Fac:
    return replace(f, sign=0)


def fadd(arg: Fac, fac: Fac) -> Fac:
    """FAC := ARG + FAC (math 3). ARG's ext is ignored (ARG has none)."""
    if fac.e == 0:
        return Fac(arg.e, arg.m, 0, arg.sign)
    if arg.e == 0:
        return fac
    d = arg.e - fac.e
    va, vf = arg.m << 8, fac.v
    plus1 = 0
    if d > 0:
        e, sign, big, small = arg.e, arg.sign, va, vf >> d if d < 40 else 0
    else:
        e, sign, big = fac.e, fac.sign, vf
        small = va >> -d if -d < 40 else 0
        plus1 = 1 if d == 0 else 0
    if arg.sign == fac.sign:
        t = big + small + plus1
        if t >> 40:
            e += 1
            if e == 256:
                raise FloatOverflow
            t >>= 1
        return Fac(e, t >> 8, t & 0xFF, sign)
    t = big - small
    if t < 0:
        t, sign = (-t) & MASK40, sign ^ 1
    return normalise(e, t, sign)


def fsub(arg: Fac, fac: Fac) -> Fac:
    """FAC := ARG - FAC."""
    return fadd(arg, replace(fac, sign=fac.sign ^ 1))


def fmul(arg: Fac, fac: Fac) -> Fac:
    """FAC := ARG * FAC (math 4), with the zero-byte double halving quirk."""
    if fac.e == 0:
        return fac
    if arg.e == 0:
        return _zero_keep(fac)
    s = arg.e + fac.e
    if s >= 384:
        raise FloatOverflow
    if s < 128:
        return _zero_keep(fac)
    e = s - 128
    sign = arg.sign ^ fac.sign
    c = 1 if s < 256 else 0
    r, xr = 0, 0
    multiplier = [fac.ext, fac.m & 0xFF, (fac.m >> 8) & 0xFF, (fac.m >> 16) & 0xFF, fac.m >> 24]
    for i, byte in enumerate(multiplier):
        if byte == 0 and i < 4:
            r, xr = r >> 8, r & 0xFF
            if c == 0:
                r >>= 1
            c = 0
            continue
        for bit in range(8):
            k = 0
            if (byte >> bit) & 1:
                r += arg.m
                k, r = r >> 32, r & MASK32
            p = ((k << 40) | (r << 8) | xr) >> 1
            r, xr = p >> 8, p & 0xFF
        c = 1
    return normalise(e, (r << 8) | xr, sign)


def fdiv(arg: Fac, fac: Fac) -> Fac:
    """FAC := ARG / FAC (math 5): the divisor is rounded; 34 quotient bits."""
    if fac.e == 0:
        raise DivisionByZero
    fac = round_(fac)
    if arg.e == 0:
        return _zero_keep(fac)
    d = arg.e - fac.e
    if d >= 127:
        raise FloatOverflow
    if d <= -129:
        return _zero_keep(fac)
    e = d + 129
    sign = 0 if d == -128 else arg.sign ^ fac.sign
    r, dv, out, q = arg.m, fac.m, 0, 0
    for _ in range(34):
        bit = 1 if (r >= dv or out) else 0
        if bit:
            r = (r - dv) & MASK32
        r <<= 1
        out, r = r >> 32, r & MASK32
        q = (q << 1) | bit
    return normalise(e, q << 6, sign)


TEN = Fac(0x84, 0xA0000000)
HALF = Fac(0x80, 0x80000000)
ONE = Fac(0x81, 0x80000000)


def mul10(f: Fac) -> Fac:
    """Exactly 10 * Round(f), low bits in X (math 5)."""
    r = replace(round_(f), ext=0)
    if r.e == 0:
        return r
    if r.e + 2 >= 256:
        raise FloatOverflow
    t = fadd(replace(r, e=r.e + 2), r)
    if t.e + 1 >= 256:
        raise FloatOverflow
    return replace(t, e=t.e + 1)


def div10(f: Fac) -> Fac:
    """Round(|f|) / 10."""
    r = replace(round_(f), ext=0, sign=0)
    return fdiv(r, TEN)


def fcomp(p: Fac, fac: Fac) -> int:
    """Compare FAC with P (math 6): +1 FAC > P, 0 equal, -1 FAC < P. P's ext is ignored."""
    fsgn = -1 if fac.sign else 1
    if p.e == 0:
        return 0 if fac.e == 0 else fsgn
    if p.sign != fac.sign:
        return fsgn
    pb = [p.e, p.m >> 24 | 0x80, (p.m >> 16) & 0xFF, (p.m >> 8) & 0xFF]
    fb = [fac.e, fac.m >> 24, (fac.m >> 16) & 0xFF, (fac.m >> 8) & 0xFF]
    for a, b in zip(pb, fb):
        if a != b:
            return fsgn if b > a else -fsgn
    d = (p.m & 0xFF) - (fac.m & 0xFF) - (1 if fac.ext >= 0x80 else 0)
    if d % 256 == 0:
        return 0
    return fsgn if d < 0 else -fsgn


def qint(f: Fac) -> int:
    """Math 7: floor(value) mod 2^32 from the whole 40-bit V (callers keep e <= 160)."""
    if f.e == 0:
        return 0
    v = -f.v if f.sign else f.v
    return (v >> (168 - f.e)) & MASK32


def _float_int(e: int, m: int, signed: bool) -> Fac:
    """An integer in M1.. at exponent e -> FAC, negated first if signed and M1 bit 7 is set."""
    v = m << 8
    if signed and (m >> 31):
        return normalise(e, (-v) & MASK40, 1)
    return normalise(e, v, 0)


def int_(f: Fac) -> Fac:
    """INT: unchanged from E >= $A0, else QINT of the unrounded FAC, refloated.
    CHARAC (the low byte of the integer) is qint(f) & 0xFF."""
    if f.e >= 0xA0:
        return f
    return _float_int(0xA0, qint(f), True)


CON_M32768 = unpack(bytes([0x90, 0x80, 0x00, 0x00, 0x20]))


def ayint(f: Fac) -> int:
    """FAC -> signed 16-bit (math 7): -32768 itself gives ?FC, the quirk value 32767."""
    if f.e >= 0x90 and fcomp(CON_M32768, f) != 0:
        raise IllegalQuantity
    n = qint(f) & 0xFFFF
    return n - 0x10000 if n & 0x8000 else n


def givayf(hi: int, lo: int) -> Fac:
    """Signed 16-bit (A = hi, Y = lo) -> FAC."""
    return _float_int(0x90, (hi << 24) | (lo << 16), True)


def linflt(hi: int, lo: int) -> Fac:
    """Unsigned 16-bit -> FAC (line numbers)."""
    return _float_int(0x90, (hi << 24) | (lo << 16), False)


def float_byte(a: int) -> Fac:
    """FLOAT: signed byte -> FAC (E = $88)."""
    return _float_int(0x88, (a & 0xFF) << 24, True)


def from_int(n: int) -> Fac:
    """Convenience: a signed 16-bit integer -> FAC (as GIVAYF)."""
    return givayf((n >> 8) & 0xFF, n & 0xFF)


TK_PLUS, TK_MINUS = "\xa4", "\xa5"


def fin(text: str) -> tuple[Fac, int]:
    """Text -> FAC (math 8), unrounded. Returns the value and how many characters
    were consumed (spaces are skipped like CHRGET does)."""
    pos = 0

    def cur() -> str:
        nonlocal pos
        while pos < len(text) and text[pos] == " ":
            pos += 1
        return text[pos] if pos < len(text) else "\0"

    fac = ZERO
    ndig = exp10 = 0
    point = expneg = minus = False
    ch = cur()
    if ch in "-+":
        minus = ch == "-"
        pos += 1
    while True:
        ch = cur()
        if ch.isdigit() and ch.isascii():
            if point:
                ndig += 1
            fac = fmul10_add(fac, int(ch))
            pos += 1
        elif ch == "." and not point:
            point = True
            pos += 1
        elif ch == "E":
            pos += 1
            ch = cur()
            if ch in ("-", TK_MINUS):
                expneg = True
                pos += 1
            elif ch in ("+", TK_PLUS):
                pos += 1
            while (ch := cur()).isdigit() and ch.isascii():
                if exp10 < 10:
                    exp10 = exp10 * 10 + int(ch)
                elif expneg:
                    exp10 = 100
                else:
                    raise FloatOverflow
                pos += 1
            break
        else:
            break
    k = ((-exp10 if expneg else exp10) - ndig) & 0xFF
    k = k - 256 if k >= 128 else k
    for _ in range(abs(k)):
        fac = mul10(fac) if k > 0 else div10(fac)
    if minus:
        fac = negate(fac)
    return fac, pos


def fmul10_add(fac: Fac, digit: int) -> Fac:
    """One FIN digit step: MUL10, then Round(FAC) + digit (ARG = the rounded FAC)."""
    fac = mul10(fac)
    arg = replace(round_(fac), ext=0)
    return fadd(arg, float_byte(digit))


CON_1E9 = unpack(bytes([0x9E, 0x6E, 0x6B, 0x28, 0x00]))
CON_FOUT_U = unpack(bytes([0x9E, 0x6E, 0x6B, 0x27, 0xFD]))
CON_FOUT_L = unpack(bytes([0x9B, 0x3E, 0xBC, 0x1F, 0xFD]))


def fout(f: Fac) -> str:
    """FAC -> text (math 9), as built at FBUFFR (leading space or '-')."""
    lead = "-" if f.sign else " "
    if f.e == 0:
        return lead + "0"
    f = replace(f, sign=0)
    k = 0
    if f.e <= 0x80:
        f = fmul(CON_1E9, f)
        k = -9
    while True:
        c = fcomp(CON_FOUT_U, f)
        if c == 0:
            break
        if c > 0:
            f, k = div10(f), k + 1
            continue
        while fcomp(CON_FOUT_L, f) <= 0:
            f, k = mul10(f), k - 1
        f = fadd(HALF, f)
        break
    digits = f"{qint(f):09d}"
    if -10 <= k <= 0:
        p = k + 9
        if p >= 1:
            body = digits[:p] + "." + digits[p:]
        else:
            body = ("." if p == 0 else ".0") + digits
        expo = ""
    else:
        body = digits[0] + "." + digits[1:]
        x = k + 8
        expo = f"E{'+' if x >= 0 else '-'}{abs(x):02d}"
    body = body.rstrip("0")
    if body.endswith("."):
        body = body[:-1]
    return lead + body + expo


def to_float(f: Fac) -> float:
    """The exact value (X included) as a Python float."""
    if f.e == 0:
        return 0.0
    val = f.v * 2.0 ** (f.e - 168)
    return -val if f.sign else val


def from_float(x: float) -> Fac:
    """Convenience for tests: the nearest FAC (ext holds the next 8 bits, truncated)."""
    if x == 0:
        return ZERO
    import math
    sign = 1 if x < 0 else 0
    mant, exp = math.frexp(abs(x))          # abs(x) = mant * 2^exp, mant in [0.5, 1)
    v = int(mant * (1 << 40))
    e = exp + 128
    if not 1 <= e <= 255:
        raise FloatOverflow if e > 255 else ValueError("underflow")
    return Fac(e, v >> 8, v & 0xFF, sign)
