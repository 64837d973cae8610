"""The 6522 VIA model: registers, ports, timers, shift register, handshakes, IRQ line."""
import pytest
from rigs import at, chip_rig

from aim65.devices.via6522 import VIA6522

BASE = 0xA000


@pytest.fixture
def rig():
    return chip_rig(VIA6522, name="via")


# ---------------------------------------------------------------- ports


def test_reset_state_all_inputs_read_one(rig):
    _, _, via = rig
    assert via.read(BASE + 2) == 0 and via.read(BASE + 3) == 0
    assert via.read(BASE + 0) == 0xFF
    assert via.read(BASE + 1) == 0xFF
    assert via.read(BASE + 0xD) == 0
    assert via.read(BASE + 0xE) == 0x80
    assert via.output_levels("A") == (0xFF, 0)


def test_orb_reads_latch_on_outputs_pins_on_inputs(rig):
    _, _, via = rig
    via.write(BASE + 2, 0x0F)
    via.write(BASE + 0, 0x05)
    assert via.read(BASE) == 0xF5
    via.set_input("B", 0xFF, 0x00)          # outside pulls every pin low
    assert via.read(BASE) == 0x05           # outputs still read the latch
    via.release_input("B", 0xF0)
    assert via.read(BASE) == 0xF5
    via.set_input("B", 0x10, 0x00)
    via.set_input("B", 0x20, 0x00)                  # PB4 keeps its driver
    assert via.read(BASE) == 0xC5
    via.release_input("B", 0xFF)
    assert via.read(BASE) == 0xF5


def test_ora_reads_pin_levels_and_board_can_load_output(rig):
    _, _, via = rig
    via.write(BASE + 3, 0xFF)
    via.write(BASE + 1, 0xA5)
    assert via.read(BASE + 1) == 0xA5
    via.set_input("A", 0x01, 0x00)          # a board loads PA0 low
    assert via.read(BASE + 1) == 0xA4
    assert via.read(BASE + 0xF) == 0xA4


def test_ddr_write_changes_driven_bits_at_once_and_mirrors(rig):
    sched, _, via = rig
    seen = []
    via.add_port_listener("B", lambda lv, dr, c: seen.append((lv, dr, c)))
    via.write(BASE + 0x20, 0x00)            # mirror of ORB: latch 0, nothing driven
    assert seen == []
    at(sched, 100)
    via.write(BASE + 0x12, 0x07)            # mirror of DDRB
    assert seen == [(0xF8, 0x07, 100)]
    via.write(BASE + 0x00, 0x00)            # unchanged levels: no call
    assert len(seen) == 1
    via.write(BASE + 0x00, 0x05)
    assert seen[-1] == (0xFD, 0x07, 100)


def test_input_source_asked_at_each_read(rig):
    sched, _, via = rig
    calls = []

    def source(cycle):
        calls.append(cycle)
        return 0x10, 0x00

    via.set_input_source("B", source)
    at(sched, 42)
    assert via.read(BASE) == 0xEF
    at(sched, 50)
    via.read(BASE)
    assert calls == [42, 50]
    via.set_input_source("B", None)
    assert via.read(BASE) == 0xFF


def test_write_listener_sees_every_write(rig):
    sched, _, via = rig
    seen = []
    via.add_write_listener(lambda r, v, c: seen.append((r, v, c)))
    at(sched, 7)
    via.write(BASE + 0x31, 0x12)
    via.write(BASE + 0x31, 0x12)
    assert seen == [(1, 0x12, 7), (1, 0x12, 7)]


def test_input_latching_on_ca1_and_cb1(rig):
    _, _, via = rig
    via.write(BASE + 0xB, 0x03)             # latch PA and PB
    via.write(BASE + 0xC, 0x11)             # CA1, CB1 rising
    via.set_input("A", 0xFF, 0x3C)
    via.set_input("B", 0xFF, 0x81)
    via.set_control("CA1", 0)
    via.set_control("CA1", 1)
    via.set_control("CB1", 0)
    via.set_control("CB1", 1)
    via.set_input("A", 0xFF, 0x00)
    via.set_input("B", 0xFF, 0x00)
    assert via.read(BASE + 1) == 0x3C
    assert via.read(BASE + 0) == 0x81
    via.write(BASE + 0xB, 0x00)
    assert via.read(BASE + 1) == 0x00


def test_reset_clears_registers_keeps_timer_latches(rig):
    _, _, via = rig
    for reg, value in ((2, 0xFF), (3, 0xFF), (0, 0x12), (1, 0x34), (0xB, 0xC0), (0xC, 0xEE),
                       (6, 0x34), (7, 0x12), (0xA, 0x5A), (0xE, 0xFF)):
        via.write(BASE + reg, value)
    via.reset()
    for reg in (0, 1):
        assert via.read(BASE + reg) == 0xFF
    for reg in (2, 3, 0xB, 0xC, 0xD):
        assert via.read(BASE + reg) == 0
    assert via.read(BASE + 0xE) == 0x80
    assert via.read(BASE + 6) == 0x34 and via.read(BASE + 7) == 0x12
    assert via.read(BASE + 0xA) == 0x5A


# ---------------------------------------------------------------- T1


def load_t1(via, n):
    via.write(BASE + 4, n & 0xFF)
    via.write(BASE + 5, n >> 8)


def t1(via):
    lo = via.read(BASE + 6 - 2 + 0)   # T1C-L (clears IFR6)
    hi = via.read(BASE + 5)
    return hi << 8 | lo


def test_t1_one_shot_counts_and_flags_once(rig):
    sched, _, via = rig
    at(sched, 1000)
    load_t1(via, 100)
    assert via.timer_value(1, 1001) == 100
    assert via.timer_value(1, 1101) == 0
    at(sched, 1101)
    assert via.read(BASE + 0xD) & 0x40 == 0          # not yet
    at(sched, 1102)                                  # N+1.5 after the write
    assert via.read(BASE + 0xD) == 0x40
    assert via.read(BASE + 5) == 0xFF                # counter passed through $FFFF
    assert via.timer_value(1) == 0xFFFF
    at(sched, 1110)
    assert via.timer_value(1) == 0xFFF7
    via.read(BASE + 4)                               # T1C-L read clears IFR6
    assert via.read(BASE + 0xD) == 0
    at(sched, 1102 + 0x10000 + 5)                    # wraps again: no second flag
    assert via.read(BASE + 0xD) == 0


def test_t1_latch_registers_and_t1lh_clears_flag(rig):
    sched, _, via = rig
    load_t1(via, 10)
    at(sched, 50)
    assert via.read(BASE + 0xD) & 0x40
    via.write(BASE + 6, 0x78)
    via.write(BASE + 7, 0x56)
    assert via.read(BASE + 0xD) & 0x40 == 0
    assert (via.read(BASE + 7), via.read(BASE + 6)) == (0x56, 0x78)
    assert via.read(BASE + 5) != 0x56                # no transfer to the counter


def test_t1_reload_restarts_and_clears(rig):
    sched, _, via = rig
    load_t1(via, 50)
    at(sched, 30)
    load_t1(via, 50)                                 # restart before time-out
    at(sched, 53)
    assert via.read(BASE + 0xD) == 0
    at(sched, 82)
    assert via.read(BASE + 0xD) == 0x40


def test_t1_free_run_period_and_latch_change(rig):
    sched, _, via = rig
    via.write(BASE + 0xB, 0x40)
    load_t1(via, 10)                                 # write at 0: time-outs at 12, 24, 36...
    at(sched, 12)
    assert via.timer_value(1) == 0xFFFF
    assert via.timer_value(1, 13) == 10
    at(sched, 23)
    assert via.read(BASE + 4) == 0                   # reads 0 and clears the flag
    assert via.read(BASE + 0xD) == 0
    at(sched, 24)
    assert via.read(BASE + 0xD) == 0x40
    assert via.timer_value(1, 25) == 10
    via.write(BASE + 6, 20)                          # new latch: the next period only
    via.write(BASE + 7, 0)
    at(sched, 36)
    assert via.read(BASE + 4) == 0xFF
    assert via.timer_value(1, 37) == 20
    at(sched, 58)                                    # 36 + 22
    assert via.read(BASE + 0xD) == 0x40
    at(sched, 58 + 22 * 1000 + 3)                    # long jump: lazy catch-up
    assert via.timer_value(1) == 20 - 2


def test_t1_irq_line_is_level_and_scheduled(rig):
    sched, irq, via = rig
    via.write(BASE + 0xE, 0xC0)                      # enable T1
    assert via.read(BASE + 0xE) == 0xC0
    load_t1(via, 100)
    assert sched.next_event() == 102
    at(sched, 101)
    assert not irq.asserted
    at(sched, 105)                                   # event ran without any read
    assert irq.asserted and irq.sources == {"via"}
    assert via.read(BASE + 0xD) == 0xC0
    at(sched, 500)
    assert irq.asserted                              # level: stays until cleared
    via.write(BASE + 0xD, 0x40)
    assert not irq.asserted
    via.write(BASE + 0xD, 0x7F)                      # writing 1s to clear flags: harmless
    # disable with bit 7 = 0
    via.write(BASE + 0xE, 0x40)
    assert via.read(BASE + 0xE) == 0x80


def test_t1_disable_enable_drops_and_raises_line(rig):
    sched, irq, via = rig
    load_t1(via, 5)
    at(sched, 10)
    assert not irq.asserted
    via.write(BASE + 0xE, 0xC0)
    assert irq.asserted
    via.write(BASE + 0xE, 0x40)
    assert not irq.asserted
    assert via.read(BASE + 0xD) == 0x40              # the flag itself stays


def test_t1_free_run_irq_refires_after_clear(rig):
    sched, irq, via = rig
    via.write(BASE + 0xB, 0x40)
    via.write(BASE + 0xE, 0xC0)
    load_t1(via, 98)                                 # period 100, time-outs at 100, 200...
    at(sched, 100)
    assert irq.asserted
    at(sched, 150)
    via.read(BASE + 4)
    assert not irq.asserted
    assert sched.next_event() == 200
    at(sched, 203)
    assert irq.asserted


def test_t1_pb7_one_shot_pulse(rig):
    sched, _, via = rig
    seen = []
    via.add_port_listener("B", lambda lv, dr, c: seen.append((lv >> 7, dr >> 7, c)))
    via.write(BASE + 0xB, 0x80)
    assert seen == [(1, 1, 0)]                       # PB7 becomes an output, high
    at(sched, 10)
    load_t1(via, 20)
    assert seen[-1] == (0, 1, 10)
    at(sched, 40)                                    # event at 32 ran
    assert seen[-1] == (1, 1, 32)
    assert via.read(BASE) & 0x80
    at(sched, 40 + 0x10000)
    assert len(seen) == 3                            # no second pulse


def test_t1_pb7_square_wave(rig):
    sched, _, via = rig
    seen = []
    via.add_port_listener("B", lambda lv, dr, c: seen.append((lv >> 7, c)))
    via.write(BASE + 0xB, 0xC0)
    load_t1(via, 8)                                  # period 10, first edge at 10
    for cycle in range(0, 60, 3):
        at(sched, cycle)
    assert seen[1:] == [(0, 0), (1, 10), (0, 20), (1, 30), (0, 40), (1, 50)]


def test_t1_pb7_lazy_without_listener(rig):
    sched, _, via = rig
    via.write(BASE + 0xB, 0xC0)
    load_t1(via, 8)
    assert sched.next_event() == float("inf")        # nothing to schedule
    at(sched, 35)                                    # time-outs at 10, 20, 30: PB7 = 1
    assert via.read(BASE) & 0x80
    at(sched, 45)
    assert via.read(BASE) & 0x80 == 0


# ---------------------------------------------------------------- T2


def test_t2_one_shot(rig):
    sched, irq, via = rig
    at(sched, 5)
    via.write(BASE + 8, 0x10)
    via.write(BASE + 9, 0x00)                        # N = 16, write at 5
    assert via.timer_value(2, 6) == 16
    at(sched, 22)
    assert via.read(BASE + 0xD) == 0
    at(sched, 23)
    assert via.read(BASE + 0xD) == 0x20
    assert via.read(BASE + 9) == 0xFF
    assert via.read(BASE + 8) == 0xFF                # T2C-L read clears IFR5
    assert via.read(BASE + 0xD) == 0
    at(sched, 23 + 0x20000)
    assert via.read(BASE + 0xD) == 0                 # one-shot


def test_t2_polled_debounce_like_the_monitor(rig):
    sched, _, via = rig
    via.write(BASE + 8, 5000 & 0xFF)
    via.write(BASE + 9, 5000 >> 8)
    cycle, polls = 0, 0
    while not via.read(BASE + 0xD) & 0x20:
        cycle += 7
        polls += 1
        at(sched, cycle)
    assert 5002 <= cycle < 5009


def test_t2_interrupt_scheduled(rig):
    sched, irq, via = rig
    via.write(BASE + 0xE, 0xA0)
    via.write(BASE + 8, 50)
    via.write(BASE + 9, 0)
    at(sched, 60)
    assert irq.asserted
    via.read(BASE + 8)
    assert not irq.asserted


def test_t2_pulse_counting_on_pb6(rig):
    _, irq, via = rig
    via.write(BASE + 0xB, 0x20)
    via.write(BASE + 0xE, 0xA0)
    via.write(BASE + 8, 3)
    via.write(BASE + 9, 0)
    for i in range(2):
        via.set_input("B", 0x40, 0x00)
        via.set_input("B", 0x40, 0x40)
    assert via.read(BASE + 8) == 1 and not irq.asserted
    via.set_input("B", 0x40, 0x00)
    assert irq.asserted and via.read(BASE + 0xD) == 0xA0
    via.write(BASE + 0xD, 0x20)
    via.set_input("B", 0x40, 0x40)
    via.set_input("B", 0x40, 0x00)                   # through $FFFF: no second flag
    assert via.read(BASE + 9) == 0xFF and via.read(BASE + 0xD) == 0
    via.set_input("B", 0x40, 0x40)                   # rising edges do not count
    assert via.read(BASE + 8) == 0xFF


# ---------------------------------------------------------------- SR


def test_sr_mode_0_is_a_plain_register(rig):
    _, _, via = rig
    via.write(BASE + 0xA, 0x3C)
    assert via.read(BASE + 0xA) == 0x3C
    assert via.read(BASE + 0xD) == 0


def test_sr_shift_under_phi2_and_t2(rig):
    sched, _, via = rig
    via.write(BASE + 0xB, 0x18)                      # 110: out under phi2
    via.write(BASE + 0xA, 0x81)
    at(sched, 15)
    assert via.read(BASE + 0xD) == 0
    at(sched, 16)
    assert via.read(BASE + 0xD) == 0x04
    assert via.read(BASE + 0xA) == 0x81              # rotated back; read clears IFR2
    assert via.read(BASE + 0xD) == 0
    via.write(BASE + 8, 3)
    via.write(BASE + 0xB, 0x04)                      # 001: in under T2, CB2 low
    via.set_control("CB2", 0)
    at(sched, 100)
    via.write(BASE + 0xA, 0xFF)
    at(sched, 100 + 8 * 2 * 5)
    assert via.read(BASE + 0xD) & 0x04
    assert via.read(BASE + 0xA) == 0x00


def test_sr_external_clock_and_irq(rig):
    _, irq, via = rig
    via.write(BASE + 0xB, 0x0C)                      # 011: in under CB1
    via.write(BASE + 0xE, 0x84)
    via.write(BASE + 0xA, 0)
    bits = [1, 0, 1, 1, 0, 0, 1, 0]
    for b in bits:
        via.set_control("CB2", b)
        via.set_control("CB1", 0)
        via.set_control("CB1", 1)
    assert irq.asserted
    assert via.read(BASE + 0xA) == 0b10110010
    assert not irq.asserted


# ---------------------------------------------------------------- control lines


def test_ca1_cb1_edges_and_flag_clearing(rig):
    _, irq, via = rig
    via.write(BASE + 0xC, 0x01)                      # CA1 rising, CB1 falling
    via.set_control("CA1", 0)
    assert via.read(BASE + 0xD) == 0
    via.set_control("CA1", 1)
    assert via.read(BASE + 0xD) == 0x02
    via.set_control("CB1", 0)
    assert via.read(BASE + 0xD) == 0x12
    via.write(BASE + 0xE, 0x92)
    assert irq.asserted
    via.read(BASE + 0xF)                             # no-handshake ORA: no clearing
    assert via.read(BASE + 0xD) == 0x92
    via.read(BASE + 1)
    assert via.read(BASE + 0xD) == 0x90
    via.write(BASE + 0, 0)
    assert via.read(BASE + 0xD) == 0 and not irq.asserted


def test_ca2_cb2_input_modes_and_independent(rig):
    _, _, via = rig
    via.write(BASE + 0xC, 0x04 | 0x20)               # CA2 rising (010), CB2 independent falling (001)
    via.set_control("CA2", 0)
    via.set_control("CA2", 1)
    via.set_control("CB2", 0)
    assert via.read(BASE + 0xD) == 0x09
    via.read(BASE + 1)                               # clears CA2 (not independent)
    via.read(BASE + 0)                               # does not clear CB2
    assert via.read(BASE + 0xD) == 0x08
    via.write(BASE + 0xD, 0x08)
    assert via.read(BASE + 0xD) == 0
    via.write(BASE + 0xC, 0x02)                      # CA2 independent falling
    via.set_control("CA2", 0)
    via.write(BASE + 1, 0)
    assert via.read(BASE + 0xD) == 0x01


def test_ca2_handshake_and_pulse_outputs(rig):
    sched, _, via = rig
    seen = []
    via.add_control_listener(lambda line, lv, c: seen.append((line, lv, c)))
    via.write(BASE + 0xC, 0x08 | 0x01)               # CA2 handshake, CA1 rising
    at(sched, 10)
    via.read(BASE + 1)
    assert seen == [("CA2", 0, 10)] and via.control_level("CA2") == 0
    via.set_control("CA1", 0)
    assert via.control_level("CA2") == 0
    at(sched, 20)
    via.set_control("CA1", 1)
    assert seen[-1] == ("CA2", 1, 20)
    via.write(BASE + 0xC, 0x0A)                      # pulse
    at(sched, 30)
    via.write(BASE + 1, 0)
    assert seen[-2:] == [("CA2", 0, 30), ("CA2", 1, 31)]
    via.read(BASE + 0xF)                             # no handshake on ORA-NH
    assert len(seen) == 4


def test_cb2_handshake_pulse_and_manual(rig):
    sched, _, via = rig
    seen = []
    via.add_control_listener(lambda line, lv, c: seen.append((line, lv, c)))
    via.write(BASE + 0xC, 0xC0)                      # CB2 low (printer motor on)
    assert seen == [("CB2", 0, 0)]
    via.write(BASE + 0xC, 0xE0)
    assert seen[-1] == ("CB2", 1, 0) and via.control_level("CB2") == 1
    via.write(BASE + 0xC, 0x80)                      # handshake
    via.read(BASE + 0)                               # reads do not start it
    assert via.control_level("CB2") == 1
    at(sched, 5)
    via.write(BASE + 0, 1)
    assert seen[-1] == ("CB2", 0, 5)
    via.set_control("CB1", 0)                        # CB1 falling is the active edge (PCR4=0)
    assert seen[-1] == ("CB2", 1, 5)
    via.write(BASE + 0xC, 0xA0)                      # pulse
    at(sched, 9)
    via.write(BASE + 0, 2)
    assert seen[-2:] == [("CB2", 0, 9), ("CB2", 1, 10)]
    via.write(BASE + 0xC, 0x0C)                      # CA2 manual low
    assert via.control_level("CA2") == 0


def test_system_via_reset_table_and_state(rig):
    _, _, via = rig
    table = [0x34, 0x00, 0x37, 0xFF, 0x25, 0xFF, 0x25, 0xFF, 0xFF, 0xFF, 0x00, 0x00, 0xE1, 0xFF, 0x7F]
    for off in range(14, -1, -1):
        via.write(BASE + 0x800 + off, table[off])
    assert via.read(BASE + 0x800) & 0x48 == 0x48      # PB3 and PB6 read 1
    state = via.state()
    assert state["PCR"] == 0xE1 and state["DDRB"] == 0x37 and state["IER"] == 0x80
    assert state["T1_latch"] == 0xFF25 and state["IFR"] == 0
    assert set(state) >= {"ORA", "ORB", "T1", "T2", "SR", "ACR", "PA", "PB", "IRQ"}


def test_peek_has_no_side_effects(rig):
    sched, _, via = rig
    calls = []
    via.set_input_source("A", lambda c: calls.append(c) or (0, 0))
    load_t1(via, 5)
    at(sched, 20)
    via.write(BASE + 0xC, 0x01)
    via.set_control("CA1", 0)
    via.set_control("CA1", 1)
    assert via.peek(BASE + 0xD) == 0x42
    assert via.peek(BASE + 4) == via.timer_value(1) & 0xFF
    assert via.peek(BASE + 1) == 0xFF
    assert via.peek(BASE + 0xD) == 0x42 and calls == []
    assert via.peek(BASE + 0xE) == 0x80


# ---------------------------------------------------------------- on the whole machine

IRQ_TEST = [
    0x78,                          # 0300 SEI
    0xA9, 0x40, 0x8D, 0x00, 0xA4,  # LDA #<handler  STA IRQV4
    0xA9, 0x03, 0x8D, 0x01, 0xA4,  # LDA #>handler  STA IRQV4+1
    0xA9, 0x40, 0x8D, 0x0B, 0xA0,  # ACR: T1 free-run
    0xA9, 0xC0, 0x8D, 0x0E, 0xA0,  # IER: T1 on
    0xA9, 0xE6, 0x8D, 0x04, 0xA0,  # T1 latch low  (998 = $03E6: period 1000)
    0xA9, 0x03, 0x8D, 0x05, 0xA0,  # T1C-H: start
    0x58,                          # CLI
    0x4C, 0x20, 0x03,              # 0320 JMP 0320
]
IRQ_HANDLER = [
    0x48,                          # 0340 PHA
    0xAD, 0x04, 0xA0,              # LDA T1C-L (clears IFR6, drops the line)
    0xEE, 0x80, 0x03,              # INC 0380
    0xD0, 0x03,                    # BNE +3
    0xEE, 0x81, 0x03,              # INC 0381
    0x68, 0x40,                    # PLA  RTI
]


def test_free_run_interrupts_through_the_monitor_vector():
    from aim65.frontend import scripted
    from aim65.machine import Machine

    m = Machine()
    scripted.boot(m, enter_basic=False)
    for base, code in ((0x0300, IRQ_TEST), (0x0340, IRQ_HANDLER)):
        for i, b in enumerate(code):
            m.poke(base + i, b)
    m.poke(0x0380, 0)
    m.poke(0x0381, 0)
    m.jump(0x0300)
    assert m.run(200_000) == "limit"
    count = m.peek(0x0380) | m.peek(0x0381) << 8
    assert 198 <= count <= 200                  # one interrupt per 1000 cycles
    assert not m.irq.asserted or m.user_via.peek(0xA00D) & 0x40


# ---------------------------------------------------------------- mode switches and reset


def test_t2_mode_switch_keeps_the_count(rig):
    sched, _, via = rig
    via.write(BASE + 8, 100)
    via.write(BASE + 9, 0)                           # timed, write at 0
    at(sched, 41)
    via.write(BASE + 0xB, 0x20)                      # pulse counting from 60
    at(sched, 500)
    assert via.timer_value(2) == 60                  # frozen without PB6 edges
    via.set_input("B", 0x40, 0x00)
    assert via.timer_value(2) == 59
    via.write(BASE + 0xB, 0x00)                      # timed again: counts on from 59
    at(sched, 509)
    assert via.timer_value(2) == 50
    at(sched, 560)
    assert via.read(BASE + 0xD) == 0x20              # the one-shot was still pending


def test_fired_one_shot_switched_to_free_run_times_out_at_next_ffff(rig):
    sched, _, via = rig
    load_t1(via, 10)                                 # time-out at 12
    at(sched, 20)
    via.read(BASE + 4)                               # clear
    assert via.timer_value(1) == 0xFFF7
    via.write(BASE + 0xB, 0x40)
    at(sched, 20 + 0xFFF7)
    assert via.read(BASE + 0xD) == 0
    at(sched, 20 + 0xFFF8)
    assert via.read(BASE + 0xD) == 0x40
    assert via.timer_value(1, 20 + 0xFFF9) == 10     # reloaded from the latch


def test_reset_during_free_run_keeps_counting_but_stops_pb7_and_irq(rig):
    sched, irq, via = rig
    via.write(BASE + 0xB, 0xC0)
    via.write(BASE + 0xE, 0xC0)
    load_t1(via, 98)
    at(sched, 101)
    assert irq.asserted
    via.reset()
    assert not irq.asserted
    assert via.output_levels("B") == (0xFF, 0)
    assert via.read(BASE + 0xB) == 0
    at(sched, 300)
    assert via.read(BASE + 0xD) & 0x40               # the one-shot now fires once more


def test_ifr_bit7_only_for_enabled_flags(rig):
    _, irq, via = rig
    via.write(BASE + 0xC, 0x01)
    via.set_control("CA1", 0)
    via.set_control("CA1", 1)
    assert via.read(BASE + 0xD) == 0x02
    via.write(BASE + 0xE, 0x81)                      # enable CA2 only
    assert via.read(BASE + 0xD) == 0x02 and not irq.asserted
    via.write(BASE + 0xE, 0x82)
    assert via.read(BASE + 0xD) == 0x82 and irq.asserted
    via.write(BASE + 0xD, 0x80)                      # bit 7 alone clears nothing
    assert irq.asserted


def test_pb_latching_keeps_outputs_live(rig):
    _, _, via = rig
    via.write(BASE + 2, 0x0F)
    via.write(BASE + 0, 0x0A)
    via.write(BASE + 0xB, 0x02)
    via.set_input("B", 0xF0, 0x50)
    via.set_control("CB1", 0)                        # falling = active (PCR4 = 0)
    via.set_input("B", 0xF0, 0x00)
    via.write(BASE + 0, 0x05)
    assert via.read(BASE) == 0x55                    # latched inputs, current outputs
