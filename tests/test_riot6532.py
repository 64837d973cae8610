"""The 6532 RIOT model: RAM, ports, interval timer, PA7 edge detect, IRQ line."""
import pytest
from rigs import at, chip_rig

from aim65.devices.riot6532 import RIOT6532


@pytest.fixture
def rig():
    return chip_rig(RIOT6532)


def test_ports_ddr_and_reads(rig):
    _, _, riot = rig
    assert riot.read(0xA480) == 0xFF and riot.read(0xA482) == 0xFF
    riot.write(0xA481, 0xFF)
    riot.write(0xA480, 0x7F)
    assert riot.read(0xA481) == 0xFF and riot.read(0xA480) == 0x7F
    riot.write(0xA483, 0x0F)
    riot.write(0xA482, 0x05)
    riot.set_input("B", 0xFF, 0x00)
    assert riot.read(0xA482) == 0x05                 # outputs read the latch, inputs the pins
    riot.set_input("A", 0x01, 0x00)
    assert riot.read(0xA480) == 0x7E                 # port A reads pins
    riot.reset()
    assert riot.read(0xA481) == 0 and riot.read(0xA483) == 0


def test_keyboard_style_source_sees_every_drb_read(rig):
    """A key at (PA7, PB7) pulls PB7 low while PA7 is driven low (F1, the break key)."""
    sched, _, riot = rig
    calls = []

    def rows(cycle):
        calls.append(cycle)
        levels, driven = riot.output_levels("A")
        pressed = not (levels & 0x80) and driven & 0x80
        return (0x80, 0x00) if pressed else (0, 0)

    riot.set_input_source("B", rows)
    riot.write(0xA481, 0xFF)
    riot.write(0xA480, 0xFF)
    at(sched, 10)
    assert riot.read(0xA482) == 0xFF
    riot.write(0xA480, 0x7F)
    at(sched, 20)
    assert riot.read(0xA482) == 0x7F
    riot.read(0xA482)
    assert calls == [10, 20, 20]
    riot.read(0xA480)                                # DRA reads do not ask the B source
    assert len(calls) == 3


def test_port_listener(rig):
    sched, _, riot = rig
    seen = []
    riot.add_port_listener("A", lambda lv, dr, c: seen.append((lv, dr, c)))
    at(sched, 3)
    riot.write(0xA481, 0xFF)
    riot.write(0xA480, 0x00)
    riot.write(0xA480, 0xFF)
    assert seen == [(0x00, 0xFF, 3), (0xFF, 0xFF, 3)]


@pytest.mark.parametrize("offset,divider", [(0x14, 1), (0x15, 8), (0x16, 64), (0x17, 1024)])
def test_timer_dividers(rig, offset, divider):
    sched, irq, riot = rig
    riot.write(0xA480 + offset, 10)                  # write at 0: reads 10 from cycle 1
    assert riot.timer_value(1) == 10
    assert riot.timer_value(1 + divider) == 9
    assert riot.timer_value(1 + 10 * divider) == 0
    at(sched, 1 + 10 * divider)
    assert riot.read(0xA485) & 0x80 == 0
    at(sched, 2 + 10 * divider)
    assert riot.read(0xA485) == 0x80
    assert riot.read(0xA485) == 0x80                 # flag read does not clear the timer flag
    at(sched, 2 + 10 * divider + 5)
    assert riot.read(0xA484) == 0xFA                 # 1 per cycle after time-out; clears flag
    assert riot.read(0xA485) == 0
    assert not irq.asserted


def test_timer_irq_scheduled_and_cleared(rig):
    sched, irq, riot = rig
    riot.write(0xA49F, 2)                            # /1024 with IRQ enabled
    assert sched.next_event() == 1 + 2 * 1024 + 1
    at(sched, 2049)
    assert not irq.asserted
    at(sched, 2052)
    assert irq.asserted and irq.sources == {"RIOT"}
    riot.read(0xA48C)                                # timer read with A3=1: clears flag, keeps enable
    assert not irq.asserted
    riot.write(0xA49C, 0)                            # /1, IRQ on
    at(sched, 2060)
    assert irq.asserted
    riot.read(0xA485)
    assert irq.asserted                              # flag read leaves the timer flag
    riot.write(0xA494, 100)                          # restart with IRQ disabled
    assert not irq.asserted
    at(sched, 3000)
    assert not irq.asserted and riot.read(0xA485) == 0x80


def test_pa7_edge_detect(rig):
    _, irq, riot = rig
    riot.write(0xA484, 0)                            # falling edge, no IRQ
    riot.set_input("A", 0x80, 0x00)
    assert riot.read(0xA485) == 0x40
    assert riot.read(0xA485) == 0                    # read clears it
    riot.set_input("A", 0x80, 0x80)                  # rising: not active
    assert riot.read(0xA485) == 0
    riot.write(0xA487, 0)                            # rising edge, IRQ enabled
    riot.set_input("A", 0x80, 0x00)
    assert not irq.asserted
    riot.set_input("A", 0x80, 0x80)
    assert irq.asserted
    riot.read(0xA485)
    assert not irq.asserted


def test_state(rig):
    _, _, riot = rig
    riot.write(0xA481, 0xFF)
    state = riot.state()
    assert state["DDRA"] == 0xFF and state["PA"] == 0x00 and state["IRQ"] is False


def test_peek_has_no_side_effects(rig):
    sched, _, riot = rig
    calls = []
    riot.set_input_source("B", lambda c: calls.append(c) or (0, 0))
    riot.write(0xA494, 1)
    at(sched, 10)
    riot.write(0xA484, 0)
    riot.set_input("A", 0x80, 0)
    assert riot.peek(0xA485) == 0xC0 and riot.peek(0xA485) == 0xC0
    assert riot.peek(0xA484) == riot.timer_value()
    assert riot.peek(0xA482) == 0xFF and calls == []
    assert riot.read(0xA485) == 0xC0


def test_pa7_edge_from_own_output(rig):
    _, _, riot = rig
    riot.write(0xA484, 0)                            # falling edges
    riot.write(0xA481, 0xFF)                         # PA7 now driven low by DRA = 0
    assert riot.read(0xA485) == 0x40
    riot.write(0xA480, 0x80)
    assert riot.read(0xA485) == 0
    riot.write(0xA480, 0x7F)                         # the break-key strobe
    assert riot.read(0xA485) == 0x40
