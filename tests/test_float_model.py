"""The float model (basic/floatmodel.py) against the worked examples of
aim65-basic-math.md (sections 2.5, 3-9 and 11), all measured on the genuine ROM.

EXAMPLES is shared with test_float_rom.py, which runs the same expressions
through our 6502 routines: each is a function of a backend offering lit (FIN),
the binary operators (left operand rounded, as when stacked), neg and int_.
"""
from __future__ import annotations

from dataclasses import replace

import pytest

from basic import floatmodel as fm


class ModelBackend:
    def lit(self, text):
        value, used = fm.fin(text)
        assert used == len(text)
        return value

    @staticmethod
    def _arg(left):
        return replace(fm.round_(left), ext=0)

    def add(self, a, b):
        return fm.fadd(self._arg(a), b)

    def sub(self, a, b):
        return fm.fsub(self._arg(a), b)

    def mul(self, a, b):
        return fm.fmul(self._arg(a), b)

    def div(self, a, b):
        return fm.fdiv(self._arg(a), b)

    def neg(self, a):
        return fm.negate(a)

    def int_(self, a):
        return fm.int_(a)

    def pack(self, a):
        return fm.pack(a)

    def fout(self, a):
        return fm.fout(a)


def _third_times_3(b):
    return b.mul(b.div(b.lit("1"), b.lit("3")), b.lit("3"))


def _49th_times_49(b):
    return b.mul(b.div(b.lit("1"), b.lit("49")), b.lit("49"))


# (expr, function of a backend, stored bytes, PRINT expr, PRINT A) - math section 11
EXAMPLES = [
    ("1/3", lambda b: b.div(b.lit("1"), b.lit("3")), "7F 2A AA AA AB", " .333333333", None),
    ("2/3", lambda b: b.div(b.lit("2"), b.lit("3")), "80 2A AA AA AB", " .666666667", None),
    ("0.1", lambda b: b.lit("0.1"), "7D 4C CC CC CD", " .1", None),
    (".1+.2", lambda b: b.add(b.lit(".1"), b.lit(".2")), "7F 19 99 99 9A", " .3", None),
    ("1E9-1", lambda b: b.sub(b.lit("1E9"), b.lit("1")), "9E 6E 6B 27 FC", " 999999999", None),
    ("999999999+.25", lambda b: b.add(b.lit("999999999"), b.lit(".25")), "9E 6E 6B 27 FD",
     " 999999999", None),
    ("999999999.5", lambda b: b.lit("999999999.5"), "9E 6E 6B 27 FE", " 1E+09", None),
    ("99999999.9", lambda b: b.lit("99999999.9"), "9B 3E BC 1F FD", " 99999999.9", None),
    ("99999999.95", lambda b: b.lit("99999999.95"), "9B 3E BC 1F FE", " 100000000", None),
    ("1234567890", lambda b: b.lit("1234567890"), "9F 13 2C 05 A4", " 1.23456789E+09", None),
    (".01", lambda b: b.lit(".01"), "7A 23 D7 0A 3E", " .01", None),
    ("1.70141183E38", lambda b: b.lit("1.70141183E38"), "FF 7F FF FF F8", " 1.70141183E+38", None),
    ("3E-39", lambda b: b.lit("3E-39"), "01 02 AB 1E 2A", " 3.00000001E-39", None),
    (".0123456789", lambda b: b.lit(".0123456789"), "7A 4A 45 87 C6", " .0123456789", None),
    ("1/47", lambda b: b.div(b.lit("1"), b.lit("47")), "7B 2E 4C 41 5D", " .0212765957",
     " .0212765958"),
    ("-1/3*3", lambda b: b.neg(_third_times_3(b)), "81 80 00 00 00", "-1", None),
    ("INT(-1/3*3)", lambda b: b.int_(b.neg(_third_times_3(b))), "82 80 00 00 00", "-2", None),
    ("INT(1/49*49)", lambda b: b.int_(_49th_times_49(b)), "00 00 00 00 00", " 0", None),
    ("2+1.64*1.92", lambda b: b.add(b.lit("2"), b.mul(b.lit("1.64"), b.lit("1.92"))),
     "83 24 C2 F8 38", " 5.1488", None),
    ("7*1.0000000005", lambda b: b.mul(b.lit("7"), b.lit("1.0000000005")), "83 60 00 00 01", " 7", None),
    ("3*1.00000000047", lambda b: b.mul(b.lit("3"), b.lit("1.00000000047")), "82 40 00 00 01", " 3", None),
    ("1.00000000047*3", lambda b: b.mul(b.lit("1.00000000047"), b.lit("3")), "82 40 00 00 03", " 3", None),
    ("1-1/3*3", lambda b: b.sub(b.lit("1"), _third_times_3(b)), "00 40 00 00 00", " 0", None),
    # section 2.5: zeros keep mantissa bytes
    ("3-3", lambda b: b.sub(b.lit("3"), b.lit("3")), "00 00 00 00 00", " 0", None),
    ("0*5", lambda b: b.mul(b.lit("0"), b.lit("5")), "00 20 00 00 00", " 0", None),
    ("5*0", lambda b: b.mul(b.lit("5"), b.lit("0")), "00 00 00 00 00", " 0", None),
    ("1E-30*1E-30", lambda b: b.mul(b.lit("1E-30"), b.lit("1E-30")), "00 22 42 5F F8", " 0", None),
    ("0/5", lambda b: b.div(b.lit("0"), b.lit("5")), "00 20 00 00 00", " 0", None),
    ("0.0", lambda b: b.lit("0.0"), "00 20 00 00 00", " 0", None),
    ("1-4294967295/4294967296", lambda b: b.sub(b.lit("1"), b.div(b.lit("4294967295"),
                                                                     b.lit("4294967296"))),
     None, " 0", None),
    # sections 8 and 9
    ("1.0000000005", lambda b: b.lit("1.0000000005"), "81 00 00 00 02", " 1", None),
    (".99999999976717", lambda b: b.lit(".99999999976717"), "81 00 00 00 00", " 1", None),
    ("1E-39", lambda b: b.lit("1E-39"), "00 20 00 00 00", " 0", None),
    ("1E005", lambda b: b.lit("1E005"), "91 43 50 00 00", " 100000", None),
    ("1E-100", lambda b: b.lit("1E-100"), "00 20 00 00 00", " 0", None),
    ("9.99999999E-3", lambda b: b.lit("9.99999999E-3"), None, " .01", None),
    (".0099999999", lambda b: b.lit(".0099999999"), None, " 9.9999999E-03", None),
]

ERROR_EXAMPLES = [
    ("1.7E38*1", lambda b: b.mul(b.lit("1.7E38"), b.lit("1")), fm.FloatOverflow),
    ("1E38*1.7", lambda b: b.mul(b.lit("1E38"), b.lit("1.7")), fm.FloatOverflow),
    ("1E38/.9", lambda b: b.div(b.lit("1E38"), b.lit(".9")), fm.FloatOverflow),
    ("1.70141184E38", lambda b: b.lit("1.70141184E38"), fm.FloatOverflow),
    ("0E100", lambda b: b.lit("0E100"), fm.FloatOverflow),
    ("1E99", lambda b: b.lit("1E99"), fm.FloatOverflow),
    ("1/0", lambda b: b.div(b.lit("1"), b.lit("0")), fm.DivisionByZero),
]


@pytest.mark.parametrize("name,expr,stored,printed,printed_a", EXAMPLES, ids=[e[0] for e in EXAMPLES])
def test_worked_examples(name, expr, stored, printed, printed_a):
    check_worked_example(ModelBackend(), expr, stored, printed, printed_a)


def check_worked_example(b, expr, stored, printed, printed_a):
    """One worked example on a backend (this model, or the ROM in test_float_rom.py)."""
    value = expr(b)
    if stored is not None:
        assert b.pack(value).hex(" ").upper() == stored
    assert b.fout(value) == printed
    assert b.fout(fm.unpack(b.pack(value))) == (printed_a or printed)


@pytest.mark.parametrize("name,expr,error", ERROR_EXAMPLES, ids=[e[0] for e in ERROR_EXAMPLES])
def test_error_examples(name, expr, error):
    with pytest.raises(error):
        expr(ModelBackend())


def test_addition_plus_one_quirk():
    # the unrounded product 82 C985F06E X=FF, then 2 + it (math 3)
    product = ModelBackend().mul(fm.fin("1.64")[0], fm.fin("1.92")[0])
    assert (product.e, product.m, product.ext) == (0x82, 0xC985F06E, 0xFF)


def test_division_one_tenth():
    q = fm.fdiv(fm.ONE, fm.TEN)
    assert (q.e, q.m, q.ext) == (0x7D, 0xCCCCCCCC, 0x80)


def test_round_overflow_and_shift():
    r = fm.round_(fm.Fac(0x81, 0xFFFFFFFF, 0xC0, 0))
    assert (r.e, r.m, r.ext) == (0x82, 0x80000000, 0x00)
    r = fm.round_(fm.Fac(0x81, 0x80000000, 0x7F, 0))
    assert (r.m, r.ext) == (0x80000000, 0xFE)
    with pytest.raises(fm.FloatOverflow):
        fm.round_(fm.Fac(0xFF, 0xFFFFFFFF, 0x80, 0))


def test_comparison():
    x = _49th_times_49(ModelBackend())
    assert fm.fcomp(fm.unpack(fm.pack(fm.ONE)), x) != 0          # X=1/49*49: X=1 is false
    assert fm.fcomp(fm.unpack(bytes([0x81, 0, 0, 0, 0])), fm.Fac(0x81, 0x800000FF, 0x80, 0)) == 0
    assert fm.fcomp(fm.ZERO, fm.Fac(0x81, 0x80000000, 0, 1)) == -1
    assert fm.fcomp(fm.unpack(bytes([0x82, 0x80, 0, 0, 0])), fm.ONE) == 1     # 1 > -2


def _integer_store(f):
    """A% = f: Round, then AYINT."""
    return fm.ayint(fm.round_(f))


def test_integer_conversions():
    b = ModelBackend()
    with pytest.raises(fm.IllegalQuantity):
        _integer_store(b.neg(b.lit("32768")))
    assert _integer_store(b.neg(b.lit("32767.5"))) == -32768
    assert _integer_store(b.sub(b.neg(b.lit("32768")), b.div(b.lit("1"), b.lit("2048")))) == 32767
    with pytest.raises(fm.IllegalQuantity):
        _integer_store(b.lit("32767.99999999"))
    assert _integer_store(b.neg(_third_times_3(b))) == -2
    assert _integer_store(_49th_times_49(b)) == 0
    assert fm.ayint(_49th_times_49(b)) == 0                       # 1 AND (1/49*49) -> 0
    assert ~fm.ayint(b.neg(_third_times_3(b))) == 1               # NOT -1/3*3 -> 1
    assert fm.ayint(b.neg(b.lit("0.5"))) & 1 == 1                 # -0.5 AND 1 -> 1
    assert fm.int_(fm.Fac(0xA0, 0x80000001, 0x55, 0)) == fm.Fac(0xA0, 0x80000001, 0x55, 0)


def test_integer_to_float():
    assert fm.pack(fm.givayf(0x80, 0x00)) == bytes([0x90, 0x80, 0, 0, 0])    # -32768
    assert fm.pack(fm.givayf(0xFF, 0xFF)) == bytes([0x81, 0x80, 0, 0, 0])    # -1
    assert fm.pack(fm.linflt(0xFF, 0xFF)) == bytes([0x90, 0x7F, 0xFF, 0, 0])  # 65535
    assert fm.pack(fm.float_byte(0)) == bytes(5)
    assert fm.to_float(fm.float_byte(0xF6)) == -10.0


def test_fin_stops_and_signs():
    assert fm.fin("1.5.5") == (fm.Fac(0x81, 0xC0000000), 3)
    assert fm.fin("1 2 3X")[1] == 5 and fm.to_float(fm.fin("1 2 3X")[0]) == 123.0
    assert fm.to_float(fm.fin("-2.5E\xa51")[0]) == -0.25
    assert fm.to_float(fm.fin("7E")[0]) == 7.0


def test_fout_layouts():
    for text, want in [("100", " 100"), ("-.5", "-.5"), ("123456789", " 123456789"),
                       ("1E10", " 1E+10"), (".001", " 1E-03"), ("1.5E-20", " 1.5E-20")]:
        assert fm.fout(fm.fin(text)[0]) == want, text
