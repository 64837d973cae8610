"""Truth tables of the controller's TTL parts, motor channel, encoder and leg."""
import itertools

import pytest

from peripherals import ls138
from peripherals.andgate import and_all
from peripherals.encoder import Monostable74LS221, ShaftEncoder
from peripherals.inverter import invert
from peripherals.leg import Leg
from peripherals.ls191 import LS191, CounterChain
from peripherals.ls273 import LS273, RegisterPair
from peripherals.ls85 import compare4, compare16
from peripherals.motor import BACKWARD, FORWARD, STOP, motor_mode


# -- 74LS138 (Table IV-2) ---------------------------------------------------------------------------
@pytest.mark.parametrize("select", range(8))
def test_ls138_enabled_drives_only_the_selected_output_low(select):
    y = ls138.outputs(select)
    assert [(y >> n) & 1 for n in range(8)] == [0 if n == select else 1 for n in range(8)]


@pytest.mark.parametrize("g1,g2a,g2b", [(0, 0, 0), (1, 1, 0), (1, 0, 1), (0, 1, 1)])
def test_ls138_disabled_keeps_every_output_high(g1, g2a, g2b):
    for select in range(8):
        assert ls138.outputs(select, g1, g2a, g2b) == 0xFF


def test_ls138_selects_6_and_7_leave_y0_to_y5_high():
    for select in (6, 7):
        assert ls138.outputs(select) & 0x3F == 0x3F


def test_inverter_and_and_gate():
    assert (invert(0), invert(1)) == (1, 0)
    for levels in itertools.product((0, 1), repeat=6):
        assert and_all(levels) == (1 if all(levels) else 0)


# -- 74LS273 ---------------------------------------------------------------------------------------
def test_ls273_takes_data_only_on_the_rising_edge():
    ff = LS273()
    assert ff.clock(0, 0x5A) is False and ff.q == 0
    assert ff.clock(1, 0x5A) is True and ff.q == 0x5A
    assert ff.clock(1, 0x33) is False and ff.q == 0x5A       # held high: no new data
    assert ff.clock(0, 0x33) is False and ff.q == 0x5A       # falling edge: nothing
    assert ff.clock(1, 0x1FF) is True and ff.q == 0xFF       # eight bits only
    ff.clear()
    assert ff.q == 0


def test_register_pair_is_sixteen_bits_with_clear():
    reg = RegisterPair()
    reg.clock(1, 0x2C5)
    assert reg.value == 0x2C5
    reg.clock(0, 0xFFFF)
    reg.clock(1, 0xBEEF)
    assert reg.value == 0xBEEF
    reg.clear()
    assert reg.value == 0
    assert RegisterPair(321, clock=1).clock(1, 5) is False   # starts high: no edge


# -- 74LS85 ----------------------------------------------------------------------------------------
def test_ls85_four_bit_compare_with_equal_cascade():
    for a, b in itertools.product(range(16), repeat=2):
        assert compare4(a, b) == (int(a > b), int(a == b), int(a < b))


@pytest.mark.parametrize("cascade,expected", [
    ((1, 0, 0), (1, 0, 0)), ((0, 0, 1), (0, 0, 1)), ((0, 1, 0), (0, 1, 0)),
    ((1, 1, 1), (0, 1, 0)), ((1, 0, 1), (0, 0, 0)), ((0, 0, 0), (1, 0, 1)),
])
def test_ls85_cascade_inputs_decide_when_the_nibbles_are_equal(cascade, expected):
    assert compare4(7, 7, cascade) == expected
    assert compare4(8, 7, cascade) == (1, 0, 0)               # the nibble itself decides otherwise
    assert compare4(6, 7, cascade) == (0, 0, 1)


def test_ls85_chain_compares_sixteen_bits():
    values = [0, 1, 15, 16, 255, 256, 257, 320, 0x0F0F, 0xF000, 0xFFFF]
    for a, b in itertools.product(values, repeat=2):
        assert compare16(a, b) == (int(a > b), int(a == b), int(a < b))


# -- 74LS191 (Table IV-3) --------------------------------------------------------------------------
def test_ls191_counts_up_and_down_with_max_min():
    c = LS191(14)
    assert c.max_min(down=0) == 0
    c.count(down=0)
    assert c.q == 15 and c.max_min(down=0) == 1
    c.count(down=0)
    assert c.q == 0 and c.max_min(down=1) == 1
    c.count(down=1)
    assert c.q == 15


def test_counter_chain_counts_on_rising_edges_only_when_enabled():
    chain = CounterChain(0x00FE)
    assert chain.clock(1, down=0) is True and chain.value == 0x00FF
    assert chain.clock(1, down=0) is False and chain.value == 0x00FF      # still high
    chain.pulse(down=0)
    assert chain.value == 0x0100                                           # carry into stage 2
    chain.pulse(down=0, enable_n=1)
    assert chain.value == 0x0100                                           # /CTEN high inhibits
    chain.pulse(down=1)
    assert chain.value == 0x00FF                                           # borrow
    chain.load(0)
    chain.pulse(down=1)
    assert chain.value == 0xFFFF                                           # sixteen bits wrap


def test_counter_chain_matches_binary_counting_over_a_long_run():
    chain = CounterChain(0x0FF0)
    for n in range(1, 600):
        chain.pulse(down=0)
        assert chain.value == 0x0FF0 + n
    for n in range(1, 600):
        chain.pulse(down=1)
        assert chain.value == 0x0FF0 + 599 - n


# -- motor channel (Table IV-4) --------------------------------------------------------------------
def test_motor_table():
    assert motor_mode(1, 0, 0) == FORWARD
    assert motor_mode(0, 1, 0) == STOP
    assert motor_mode(0, 0, 1) == BACKWARD
    for combo in [(0, 0, 0), (1, 1, 0), (1, 0, 1), (0, 1, 1), (1, 1, 1)]:
        assert motor_mode(*combo) == STOP


def test_comparator_drives_motor_towards_the_register():
    for register, counter in itertools.product([0, 5, 300], repeat=2):
        mode = motor_mode(*compare16(register, counter))
        assert mode == (FORWARD if register > counter else BACKWARD if register < counter else STOP)


# -- encoder + 74LS221 -----------------------------------------------------------------------------
def test_encoder_gives_one_pulse_per_turn_in_either_direction():
    enc = ShaftEncoder(units_per_turn=10_000)
    assert enc.next_pulse(0, +1) == 10_000
    assert enc.next_pulse(30_000, -1) == 20_000          # resting on a hole: a whole turn back
    assert enc.next_pulse(25_000, -1) == 20_000
    assert enc.next_pulse(25_000, +1) == 30_000
    assert enc.pulses_between(0, 100_000) == 10
    assert enc.pulses_between(100_000, 0) == 10
    assert enc.pulses_between(15_000, 35_000) == 2
    assert enc.pulses_between(35_000, 15_000) == 2


def test_monostable_is_not_retriggerable_and_encoder_flags_unrealistic_speeds():
    one_shot = Monostable74LS221(width=100)
    assert one_shot.shape([0, 50, 150, 260]) == [(0, 100), (150, 250), (260, 360)]
    assert not ShaftEncoder(units_per_turn=500, monostable_width=1000).realistic
    assert ShaftEncoder(units_per_turn=250_000).realistic


# -- leg -------------------------------------------------------------------------------------------
def test_leg_geometry():
    leg = Leg(20.5, units_per_turn=1000)
    assert leg.turns == 160 and leg.length_in == 20.5
    assert leg.stop_position(+1) == 320_000 and leg.stop_position(-1) == 0
    assert Leg(15.5, 1000).at_stop(-1) and Leg(25.5, 1000).at_stop(+1)
    with pytest.raises(ValueError):
        Leg(25.6, 1000)
