"""The debugger's expression language: numbers, names, operators, errors, and how print shows values."""
from __future__ import annotations

import pytest

from aim65.debugger.expressions import (Context, Expression, ExpressionError, format_value, parse_count,
                                        parse_value)


class Cpu:
    a, x, y, sp, pc, p = 0x41, 3, 0, 0xFD, 0xE97A, 0x83      # P: N, Z and C set


class View:
    """A stand-in BASIC view: K = 3, N(3) = 195, C = 2, A = 7, N$ = "Y"."""

    def lookup(self, name, subscripts=None):
        if subscripts is not None:
            return {("N", (3,)): 195.0}.get((name, tuple(subscripts)), 0)
        return {"K": 3.0, "C": 2.0, "A": 7.0, "N$": "Y", "T9": 0.5}.get(name, "" if name.endswith("$") else 0)


MEMORY = {0x81: 0x0A, 0x82: 0x02}
LABELS = {"OUTPUT": 0xE97A, "START": 0xE182}


def ev(text, basic=True, fields=None):
    ctx = Context(Cpu(), lambda a: MEMORY.get(a, 0), 1234, View() if basic else None, fields or {})
    return Expression(text, LABELS).evaluate(ctx)


# -- numbers -----------------------------------------------------------------------------

def test_bare_numbers_are_hex():
    assert ev("41") == 0x41 and ev("E97A") == 0xE97A and ev("0FF") == 0xFF


def test_dollar_and_0x_are_hex():
    assert ev("$41") == ev("0x41") == 0x41


def test_plus_number_is_decimal():
    assert ev("+65") == 65 and ev("A == +65") == 1


def test_a_plus_between_values_adds_hex():
    assert ev("A+10") == 0x51 and ev("A + +10") == 0x4B


def test_number_with_a_point_is_decimal():
    assert ev("10.") == 10 and ev("2.5") == 2.5


def test_percent_is_binary():
    assert ev("%1000001") == 0x41


# -- names ---------------------------------------------------------------------------------

def test_registers():
    assert [ev(r) for r in ("A", "X", "Y", "SP", "PC", "P", "CYCLES")] == \
        [0x41, 3, 0, 0xFD, 0xE97A, 0x83, 1234]


def test_s_is_a_basic_variable_not_the_stack_pointer():
    assert ev("S") == 0 and ev("K") == 3.0


def test_register_names_in_any_case():
    assert ev("a == 41 && pc == e97a") == 1


def test_flags():
    assert [ev(f"P.{f}") for f in "NVBDIZC"] == [1, 0, 0, 0, 0, 1, 1]


def test_memory_byte_and_word():
    assert ev("[81]") == 0x0A and ev("w[81]") == 0x020A and ev("[$80+1]") == 0x0A


def test_labels():
    assert ev("OUTPUT") == 0xE97A and ev("START+3") == 0xE185


def test_basic_variables_and_array_elements():
    assert ev("K == 3") == 1 and ev("N(K)") == 195.0 and ev('N$ == "Y"') == 1


def test_a_name_that_is_hex_is_a_number_and_at_makes_it_a_variable():
    e = Expression("C == 2", LABELS)
    assert e.hex_words == ["C"]
    assert ev("C") == 0x0C and ev("@C") == 2.0 and ev("@A") == 7.0


def test_event_fields_come_before_basic_variables():
    assert ev("leg == 2 && value > +99", fields={"leg": 2, "value": 100}) == 1


def test_a_basic_name_without_basic_is_an_error():
    with pytest.raises(ExpressionError, match="K is not a register, label or hex number"):
        ev("K", basic=False)


# -- operators ---------------------------------------------------------------------------------

def test_comparisons_give_one_or_zero():
    assert [ev(t) for t in ("1<2", "2<=2", "3>4", "4>=4", "5==5", "5!=5")] == [1, 1, 0, 1, 1, 0]


def test_basic_style_equals_and_not_equal():
    assert ev("A = 41") == 1 and ev("A <> 41") == 0


def test_logic_words_and_symbols():
    assert ev("A==41 && X==3") == ev("A==41 and X==3") == 1
    assert ev("!(A==41) || X==4") == ev("not A==41 or X==4") == 0


def test_comparisons_bind_looser_than_bit_operators():
    assert ev("X & 1 == 1") == 1


def test_arithmetic_and_bits():
    texts = ("7*3", "7/2", "-7/2", "7-9", "F0|0F", "FF^0F", "C0&A0", "1<<4", "80>>3", "~0")
    assert [ev(t) for t in texts] == \
        [0x15, 3, -3, -2, 0xFF, 0xF0, 0x80, 0x10, 0x10, 0xFFFF]


def test_basic_reals_divide_as_reals():
    assert ev("T9/2") == 0.25


def test_division_by_zero_is_an_error():
    with pytest.raises(ExpressionError, match="division by zero"):
        ev("1/(X-3)")


def test_syntax_errors_say_what_was_expected():
    with pytest.raises(ExpressionError, match=r"a value expected, found the end in 'A =='"):
        Expression("A ==")
    with pytest.raises(ExpressionError, match=r"'\]' expected, found the end in '\[81'"):
        Expression("[81")
    with pytest.raises(ExpressionError, match=r"cannot read '#1' in 'A==#1'"):
        Expression("A==#1")


def test_python_code_is_not_an_expression():
    with pytest.raises(ExpressionError):
        Expression("__import__('os')")


# -- arguments and print ------------------------------------------------------------------------

def test_parse_value_is_hex_and_refuses_fractions():
    ctx = Context(Cpu(), lambda a: 0)
    assert parse_value("0300", ctx) == 0x300 and parse_value("OUTPUT+2", ctx, LABELS) == 0xE97C
    with pytest.raises(ExpressionError, match="is 2.5, not a whole number"):
        parse_value("2.5", ctx)


def test_parse_count_is_decimal():
    assert parse_count("10") == 10 and parse_count("$10") == 16 and parse_count("0x10") == 16


def test_parse_count_refuses_negatives_and_words():
    with pytest.raises(ExpressionError, match="step must be 1 or more, not -1"):
        parse_count("-1", "step")
    with pytest.raises(ExpressionError, match="the count must be a decimal number, not 'ten'"):
        parse_count("ten")


def test_format_value():
    assert [format_value(v) for v in (0x41, 600, 0x12345, -2, 195.0, 7.5, "HI")] == \
        ["$41 (65)", "$0258 (600)", "$12345 (74565)", "-2", "$C3 (195)", "7.5", '"HI"']
