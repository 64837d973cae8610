"""The controller boards driven through the user VIA's pins (Table IV-1, Figure 4-5)."""
from rigs import DDRA, DDRB, ORA, ORB, RobotRig

from peripherals.board import ControllerBoard
from peripherals.motor import BACKWARD, FORWARD, STOP

TURN = 250_000          # cycles per turn at the default 4 turns per second


def registers(rig):
    return rig.robot.report()["registers"]


def outputs_ready(rig, ora=0):
    rig.poke(DDRA, 255)
    rig.poke(ORA, ora)
    rig.poke(ORB, 7)
    rig.poke(DDRB, 239)


def test_power_up_state_is_parked_and_complete():
    rig = RobotRig()
    report = rig.robot.report()
    assert report == {"registers": [0] * 6, "counters": [0] * 6, "motors": [STOP] * 6,
                      "lengths_in": [15.5] * 6, "movement_complete": True}
    assert rig.movement_complete()


def test_register_loads_when_selected_not_when_deselected():
    rig = RobotRig()
    outputs_ready(rig, ora=123)
    assert registers(rig) == [0] * 6
    rig.poke(ORB, 2)                        # select 2: the clock rises
    assert registers(rig) == [0, 0, 123, 0, 0, 0]
    rig.poke(ORA, 77)                       # data change while selected: edge-triggered, no load
    assert registers(rig)[2] == 123
    rig.poke(ORB, 7)                        # deselect: the clock falls, no load
    assert registers(rig)[2] == 123
    rig.poke(ORB, 2)                        # a new select takes what is on the lines now
    assert registers(rig)[2] == 77


def test_selecting_6_or_7_loads_nothing():
    rig = RobotRig()
    outputs_ready(rig, ora=200)
    for select in (6, 7, 6, 7):
        rig.poke(ORB, select)
    rig.poke(ORA, 55)
    rig.poke(ORB, 6)
    assert registers(rig) == [0] * 6


def test_select_with_pb6_and_pb7_loads_bits_8_and_9():
    rig = RobotRig()
    outputs_ready(rig, ora=40)
    rig.poke(ORB, 64 + 4)                   # the program's K1 = 64 + K
    rig.poke(ORB, 7)
    rig.poke(ORB, 128 + 64 + 1)
    assert registers(rig) == [0, 40 + 768, 0, 0, 40 + 256, 0]


def test_final_poke_reselects_controller_0_with_the_last_low_byte():
    rig = RobotRig()
    rig.load(4, 296)                        # leg 5 of pose 0,0,22.6: PA = 40, PB6 = 1
    rig.poke(DDRB, 239)
    rig.poke(ORB, 0)                        # line 930
    assert registers(rig) == [40, 0, 0, 0, 296, 0]


def test_ddrb_write_with_orb_zero_selects_controller_0():
    # After reset ORB = 0, so making PB0-PB2 outputs selects controller 0 at once.
    rig = RobotRig(registers=[5] * 6, counters=[5] * 6, lengths_in=[15.5 + 5 / 32] * 6)
    rig.poke(DDRA, 255)                     # PA = ORA = 0
    rig.poke(DDRB, 239)
    assert registers(rig) == [0, 5, 5, 5, 5, 5]


def test_undriven_pins_float_high_and_select_nothing():
    rig = RobotRig()
    assert rig.robot.select == 7 and rig.robot.data == 0x3FF
    rig.poke(ORB, 0)                        # DDRB still 0: the pins stay high
    assert registers(rig) == [0] * 6


def test_pb4_follows_the_six_comparators():
    rig = RobotRig()
    rig.load(3, 2)
    assert not rig.movement_complete()
    assert rig.robot.report()["motors"][3] == FORWARD
    rig.load(5, 1)
    rig.advance(TURN + 10)
    assert rig.robot.report()["motors"][5] == STOP
    assert not rig.movement_complete()      # leg 3 still moving
    rig.advance(TURN)
    assert rig.movement_complete()
    assert rig.peek(ORB) == 16 + 5          # PB4 high, ORB latch on the output bits
    assert rig.robot.report()["counters"] == [0, 0, 0, 2, 0, 1]


def test_pb4_reads_low_while_pb4_is_an_output_bit_is_not_our_concern():
    # PB4 is an input only with DDRB bit 4 = 0: with DDRB = $FF the ORB latch is read.
    rig = RobotRig()
    rig.poke(DDRB, 0xFF)
    rig.poke(ORB, 0x07)
    assert rig.peek(ORB) == 0x07


def test_leg_driven_beyond_its_stop_stalls_and_pb4_never_rises():
    rig = RobotRig(trace=True)
    rig.load(1, 400)                        # 400 counts = 28 in: past the 25.5 in stop
    rig.poke(ORB, 7)
    rig.advance(400 * TURN)
    report = rig.robot.report()
    assert report["counters"][1] == 320
    assert report["lengths_in"][1] == 25.5
    assert report["motors"][1] == FORWARD   # still driven, stalled
    assert not rig.movement_complete()
    assert "LEG 1 stalled" in rig.trace.getvalue()
    assert rig.scheduler.next_event() == float("inf")      # nothing left to schedule
    rig.advance(100 * TURN)
    assert rig.robot.report()["counters"][1] == 320 and not rig.movement_complete()
    rig.load(1, 300)                        # a reachable target frees it
    rig.advance(21 * TURN)
    assert rig.movement_complete() and rig.robot.report()["lengths_in"][1] == 15.5 + 300 / 32


def test_leg_runs_backward_to_a_smaller_register():
    rig = RobotRig(lengths_in=[20.5] * 6)
    assert rig.robot.report()["counters"] == [160] * 6
    rig.load(0, 150)
    assert rig.robot.report()["motors"][0] == BACKWARD
    rig.advance(10 * TURN + 5)
    report = rig.robot.report()
    assert report["counters"][0] == 150 and report["lengths_in"][0] == 15.5 + 150 / 32
    assert report["movement_complete"]


def test_power_up_mismatch_moves_the_legs_at_once():
    rig = RobotRig(registers=[3, 0, 0, 0, 0, 0])
    assert rig.robot.report()["motors"][0] == FORWARD
    rig.advance(3 * TURN)
    assert rig.movement_complete()


def test_board_register_reloaded_mid_turn_then_reversed():
    board = ControllerBoard(0, 15.5, counter=0, register=0, units_per_turn=10_000)
    board.clock_register(0, 5, 0)
    board.clock_register(1, 5, 0)          # rising edge at cycle 0: target 5
    assert board.next_event_cycle() == 50_000
    board.clock_register(0, 2, 25_000)       # clock falls: nothing
    board.clock_register(1, 2, 25_000)       # new target 2, counter already 2
    assert board.counter.value == 2 and board.motor == STOP
    assert board.leg.position == 25_000      # stopped half a turn past the hole
    board.clock_register(0, 0, 30_000)
    board.clock_register(1, 0, 30_000)       # back to 0
    assert board.motor == BACKWARD
    board.catch_up(100_000)
    # The first pulse comes at the hole half a turn back (position 20 000), so the
    # counter reaches 0 one turn before the retracted stop: a single-hole encoder
    # with no direction sense keeps the half-turn difference.
    assert board.counter.value == 0 and board.motor == STOP and board.leg.position == 10_000


def program_pokes(rig, counts):
    """Lines 380-930 of Appendix A as printed, for the given N(K) of legs K = 0..4."""
    for k, n in enumerate(counts):
        rig.poke(DDRA, 255)                                  # 380
        if 0 < n < 255:
            rig.poke(DDRB, 239)                              # 500
            rig.poke(ORB, 7)                                 # 510
            rig.poke(ORA, n)                                 # 520
            rig.poke(ORB, k)                                 # 530
        elif 256 < n < 320:
            rig.poke(DDRB, 239)                              # 600
            rig.poke(ORB, 7)                                 # 610
            rig.poke(ORA, n - 256)                           # 630
            rig.poke(ORB, 64 + k)                            # 650
        else:
            raise AssertionError("the program's ?FC cases are not exercised here")
    rig.poke(DDRB, 239)                                      # 920
    rig.poke(ORB, 0)                                         # 930


def test_printed_program_pose_0_0_20_loads_the_observed_registers():
    # N(K) of the as-printed program for pose 0,0,20 (swapped joints, O(K) = Y3 - Z2).
    rig = RobotRig()
    program_pokes(rig, [190, 221, 195, 195, 221])
    assert registers(rig) == [221, 221, 195, 195, 221, 0]
    while rig.peek(ORB) != 16:                               # 940-960
        rig.advance(20_000)
    assert rig.robot.report()["counters"] == [221, 221, 195, 195, 221, 0]


def test_printed_program_pose_0_0_22_6_loads_the_observed_registers():
    rig = RobotRig()
    program_pokes(rig, [268, 296, 273, 273, 296])
    assert registers(rig) == [40, 296, 273, 273, 296, 0]
