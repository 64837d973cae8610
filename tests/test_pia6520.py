"""The 6520 PIA model: DDR select, ports, control lines, flags, IRQA/IRQB."""
import pytest
from rigs import chip_rig

from aim65.devices.pia6520 import PIA6520

RA, CRA, RB, CRB = 0xAC00, 0xAC01, 0xAC02, 0xAC03


@pytest.fixture
def rig():
    return chip_rig(PIA6520)


def monitor_setup(pia):
    pia.write(CRA, 0)
    pia.write(CRB, 0)
    pia.write(RA, 0xFF)
    pia.write(RB, 0xFF)
    pia.write(CRA, 0x04)
    pia.write(CRB, 0x04)


def test_ddr_select_and_reset(rig):
    _, _, pia = rig
    assert pia.ddr_selected("A") and pia.ddr_selected("B")
    pia.write(RA, 0x0F)                              # DDRA
    assert pia.read(RA) == 0x0F
    pia.write(CRA, 0x04)
    assert not pia.ddr_selected("A")
    pia.write(RA, 0x05)                              # ORA
    assert pia.read(RA) == 0xF5
    pia.write(CRA, 0x00)
    assert pia.read(RA) == 0x0F
    pia.write(0xAC04 + 1, 0x04)                      # mirrored every 4 bytes
    assert pia.read(CRA) == 0x04
    pia.reset()
    assert pia.read(CRA) == 0 and pia.read(RA) == 0


def test_port_b_reads_latch_port_a_pins(rig):
    _, _, pia = rig
    monitor_setup(pia)
    pia.write(RA, 0xAA)
    pia.write(RB, 0x55)
    pia.set_input("A", 0xFF, 0x0F)
    pia.set_input("B", 0xFF, 0x00)
    assert pia.read(RA) == 0x0A
    assert pia.read(RB) == 0x55


def test_display_write_sequence_reaches_listeners(rig):
    """The monitor's write of character 'A' at position 5 (hardware section 5)."""
    sched, _, pia = rig
    seen = []
    pia.add_port_listener("A", lambda lv, dr, c: seen.append(("A", lv, c)))
    pia.add_port_listener("B", lambda lv, dr, c: seen.append(("B", lv, c)))
    monitor_setup(pia)
    seen.clear()
    x = 5
    select = ~((4 << (x // 4)) | (x % 4)) & 0x7F
    at_cycle = 100
    sched.cpu.processorCycles = at_cycle
    pia.write(RA, select | 0x80)
    pia.write(RB, 0x80 | ord("A"))
    pia.write(RA, select)                            # /W low
    pia.write(RA, 0x7F)                              # deselect
    pia.write(RA, 0xFF)                              # /W high
    assert seen[0] == ("A", select | 0x80, 100)
    assert seen[1] == ("B", 0xC1, 100)
    assert seen[2] == ("A", select, 100)
    assert [lv for _, lv, _ in seen[3:]] == [0x7F, 0xFF]
    writes = []
    pia.add_write_listener(lambda r, v, c: writes.append((r, v)))
    pia.write(RB, 0xC1)                              # unchanged level: write listener only
    assert writes == [(2, 0xC1)] and len(seen) == 5


def test_c1_flags_and_irq(rig):
    _, irq, pia = rig
    monitor_setup(pia)
    pia.write(CRA, 0x04 | 0x02)                      # CA1 rising, no IRQ
    pia.set_control("CA1", 0)
    assert pia.read(CRA) & 0x80 == 0
    pia.set_control("CA1", 1)
    assert pia.read(CRA) & 0x80
    assert not irq.asserted
    pia.write(CRA, 0x04 | 0x02 | 0x01)               # enabling raises IRQA; flag survives the write
    assert irq.asserted and irq.sources == {"PIA A"}
    pia.read(RA)                                     # data read clears the flags
    assert pia.read(CRA) & 0x80 == 0 and not irq.asserted
    pia.write(CRB, 0x04 | 0x01)                      # CB1 falling, IRQ on
    pia.set_control("CB1", 0)
    assert irq.sources == {"PIA B"}
    pia.write(CRB, 0x04)
    assert not irq.asserted


def test_c2_input_flag(rig):
    _, irq, pia = rig
    monitor_setup(pia)
    pia.write(CRB, 0x04 | 0x08 | 0x10)               # CB2 input, rising, IRQ on
    pia.set_control("CB2", 0)
    assert not irq.asserted
    pia.set_control("CB2", 1)
    assert pia.read(CRB) & 0x40 and irq.asserted
    pia.read(RB)
    assert not irq.asserted


def test_c2_outputs(rig):
    sched, _, pia = rig
    seen = []
    pia.add_control_listener(lambda line, lv, c: seen.append((line, lv, c)))
    monitor_setup(pia)
    pia.write(CRA, 0x04 | 0x30)                      # CA2 manual low
    assert pia.control_level("CA2") == 0 and seen == [("CA2", 0, 0)]
    pia.write(CRA, 0x04 | 0x38)                      # manual high
    assert pia.control_level("CA2") == 1
    pia.write(CRA, 0x04 | 0x20 | 0x02)               # handshake, CA1 rising
    sched.cpu.processorCycles = 50
    pia.write(RA, 0)                                 # writes do not strobe CA2
    assert pia.control_level("CA2") == 1
    pia.read(RA)
    assert seen[-1] == ("CA2", 0, 50)
    pia.set_control("CA1", 0)
    pia.set_control("CA1", 1)
    assert seen[-1] == ("CA2", 1, 50)
    pia.write(CRB, 0x04 | 0x28)                      # CB2 pulse on ORB write
    sched.cpu.processorCycles = 60
    pia.read(RB)
    assert pia.control_level("CB2") == 1
    pia.write(RB, 1)
    assert seen[-2:] == [("CB2", 0, 60), ("CB2", 1, 61)]
    assert pia.read(CRB) & 0x40 == 0                 # output modes never set the C2 flag


def test_cr_flag_bits_read_only(rig):
    _, _, pia = rig
    pia.write(CRA, 0xC4)
    assert pia.read(CRA) == 0x04
    assert pia.state()["CRA"] == 0x04


def test_peek_has_no_side_effects(rig):
    _, _, pia = rig
    monitor_setup(pia)
    pia.write(CRA, 0x04 | 0x02)
    pia.set_control("CA1", 0)
    pia.set_control("CA1", 1)
    assert pia.peek(RA) == 0x00
    assert pia.peek(CRA) & 0x80
    assert pia.read(CRA) & 0x80
