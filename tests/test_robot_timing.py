"""Leg motion in emulated time: speeds, lazy catch-up, scheduled events, CLI options."""
import argparse
import types

import pytest
from rigs import ORB, RobotRig

from aim65.config import MachineConfig
from aim65.machine import Machine
from peripherals.leg import length_counts
from peripherals.board import ControllerBoard
from peripherals.robot import CLOCK_HZ, DEFAULT_PPS, RobotOptions


def first_complete_cycle(rig, step):
    """Poll PB4 the way the program's WAIT loop does; the cycle it is first seen high."""
    while not rig.movement_complete():
        rig.advance(step)
    return rig.now


@pytest.mark.parametrize("pps,pulses", [(DEFAULT_PPS, 37), (2.0, 11), (25.0, 300)])
def test_a_move_of_n_pulses_takes_n_over_pps_seconds(pps, pulses):
    rig = RobotRig(pps=pps)
    rig.load(2, pulses)
    start = rig.now
    turn = CLOCK_HZ / pps
    done = first_complete_cycle(rig, step=int(turn / 50))
    assert abs((done - start) - pulses * turn) <= turn
    assert rig.robot.report()["counters"][2] == pulses


def test_six_legs_move_at_once_and_the_slowest_decides():
    rig = RobotRig(lengths_in=[20.5] * 6)
    targets = [150, 170, 160, 100, 200, 161]
    for k, n in enumerate(targets):
        rig.load(k, n)
    rig.poke(ORB, 7)
    start = rig.now
    done = first_complete_cycle(rig, step=5000)
    assert abs(done - start - 60 * CLOCK_HZ / DEFAULT_PPS) <= CLOCK_HZ / DEFAULT_PPS
    report = rig.robot.report()
    assert report["counters"] == targets
    assert report["lengths_in"] == [15.5 + n / 32 for n in targets]


def test_pb4_read_catches_up_without_any_event_having_run():
    rig = RobotRig()
    rig.load(0, 8)
    rig.cpu.processorCycles += 7 * 250_000          # time passes, no event is run
    assert not rig.movement_complete()
    rig.cpu.processorCycles += 250_000
    assert rig.movement_complete()
    assert rig.robot.report()["counters"][0] == 8


def test_lengths_are_a_function_of_time_between_pulses():
    rig = RobotRig()
    rig.load(4, 32)                                  # one inch
    start = rig.now
    rig.cpu.processorCycles = start + 2_000_000      # 8 turns: a quarter inch
    assert rig.robot.report()["lengths_in"][4] == pytest.approx(15.75)
    rig.cpu.processorCycles = start + 2_125_000      # half a turn more
    assert rig.robot.report()["lengths_in"][4] == pytest.approx(15.75 + 0.5 / 32)
    assert rig.robot.report()["counters"][4] == 8


def test_one_pending_event_per_moving_leg_and_none_when_idle():
    rig = RobotRig(trace=True)
    starts = []
    for k in range(3):
        rig.load(k, 5 + k)
        starts.append(int(rig.trace.getvalue().splitlines()[-2].split()[0]))
        assert f"LEG {k} start" in rig.trace.getvalue().splitlines()[-2]
    pending = [entry for entry in rig.scheduler._heap if entry[1] not in rig.scheduler._cancelled]
    assert sorted(entry[0] for entry in pending) == [starts[k] + (5 + k) * 250_000 for k in range(3)]
    rig.advance(10 * 250_000)
    assert rig.scheduler.next_event() == float("inf")


def test_trace_logs_writes_loads_and_leg_start_stop_with_cycles():
    rig = RobotRig(trace=True)
    rig.load(1, 3)
    rig.advance(4 * 250_000)
    lines = rig.trace.getvalue().splitlines()
    assert any("VIA ORA <- 3" in line for line in lines)
    load = next(line for line in lines if "REG 1 <- 3" in line)
    start = next(line for line in lines if "LEG 1 start forward" in line)
    stop = next(line for line in lines if "LEG 1 stop" in line)
    assert int(stop.split()[0]) - int(start.split()[0]) == 3 * 250_000
    assert int(load.split()[0]) == int(start.split()[0])


def test_status_line_shows_each_leg():
    from aim65.frontend.views import status_line
    from cli.frontend import ROBOT_VIEW
    rig = RobotRig()
    rig.load(5, 2)
    line = status_line(ROBOT_VIEW, rig.robot.report(), 200)    # the front ends' status row
    assert line.startswith("PB4=0 ")
    assert "5:15.50+ 2/0" in line and "0:15.50= 0/0" in line


def test_polling_pb4_needs_no_catch_up_between_events(monkeypatch):
    rig = RobotRig()
    for k in range(6):
        rig.load(k, 300)
    calls = []
    original = ControllerBoard.catch_up
    monkeypatch.setattr(ControllerBoard, "catch_up", lambda self, cycle: (calls.append(cycle),
                                                                          original(self, cycle)))
    for _ in range(20_000):
        rig.cpu.processorCycles += 500
        assert rig.peek(ORB) & 0x10 == 0
    assert len(calls) <= 6                          # one catch-up of the six boards at most


# $0200: DDRA = $FF, DDRB = $EF, ORB = 7, ORA = 20, ORB = 3 (load leg 3), ORB = 7,
# then LDA $A000 / AND #$10 / BEQ back until PB4 is high, STA $0300, JMP to itself.
POLL_PROGRAM = [0xA9, 0xFF, 0x8D, 0x03, 0xA0, 0xA9, 0xEF, 0x8D, 0x02, 0xA0,
                0xA9, 0x07, 0x8D, 0x00, 0xA0, 0xA9, 20, 0x8D, 0x01, 0xA0,
                0xA9, 0x03, 0x8D, 0x00, 0xA0, 0xA9, 0x07, 0x8D, 0x00, 0xA0,
                0xAD, 0x00, 0xA0, 0x29, 0x10, 0xF0, 0xF9, 0x8D, 0x00, 0x03, 0x4C, 0x28, 0x02]


def test_on_the_machine_a_6502_poll_loop_sees_pb4_rise_on_time():
    blank = bytes([0xEA]) * 8192                    # no firmware needed for this program
    machine = Machine(MachineConfig(peripherals=(RobotOptions(pps=40.0),)).with_rom("Z23+Z22", blank))
    robot = machine.peripherals["robot"]
    for i, byte in enumerate(POLL_PROGRAM):
        machine.poke(0x200 + i, byte)
    machine.jump(0x200)
    start = machine.cycles
    machine.run(400_000)                            # 20 pulses at 40 per second = 500 000 cycles
    assert machine.peek(0x300) == 0 and not robot.report()["movement_complete"]
    machine.run(120_000)
    assert machine.peek(0x300) == 0x10              # the STA ran: PB4 seen high
    report = robot.report()
    assert report["counters"][3] == 20 and report["motors"][3] == "stop"
    assert machine.cycles - start >= 500_000


def test_command_line_options_build_the_robot_of_the_config():
    from cli.options import add_robot_arguments
    parser = argparse.ArgumentParser()
    add_robot_arguments(parser)
    args = parser.parse_args([])
    assert args.pps == DEFAULT_PPS and args.legs_init == [15.5] * 6
    args = parser.parse_args(["--pps", "8", "--legs-init", "20.5",
                              "--registers-init", "150,160,160,160,160,160"])
    rig = RobotRig()
    options = RobotOptions(pps=args.pps, lengths_in=tuple(args.legs_init),
                           registers=tuple(args.registers_init))
    made = options(types.SimpleNamespace(user_via=rig.via, scheduler=rig.scheduler))
    assert made.report()["motors"][0] == "backward"
    assert made.boards[0].next_event_cycle() == 10 * 125_000
    assert parser.parse_args(["--pps", "2000"]).pps == 2000.0           # fast runs for tests
    posed = parser.parse_args(["--legs-init", "pose=0,0,20,0,0,0"]).legs_init
    assert posed == pytest.approx([21.50397, 21.50367, 21.50210, 21.50210, 21.50367, 21.50397], abs=1e-5)
    assert length_counts(20.51) == 160 == length_counts(15.5 + 160 / 32)
    assert parser.parse_args(["--pps", "100000"]).pps == 100_000.0       # fast-forward
    for bad in (["--pps", "0"], ["--pps", "2000000"], ["--legs-init", "30"], ["--legs-init", "1,2"],
                ["--legs-init", "pose=0,0,40,0,0,0"], ["--legs-init", "pose=1,2"],
                ["--counters-init", "x"]):
        with pytest.raises(SystemExit):
            parser.parse_args(bad)


def test_basic_program_loads_a_leg_and_waits_for_movement_complete():
    """End to end: BASIC's POKEs -> VIA -> demultiplexer -> register; PB4 -> PEEK."""
    from basic.session import boot_basic, machine_with_basic

    machine = machine_with_basic(peripherals=(RobotOptions(pps=10.0),))     # 5 pulses: half a second
    robot = machine.peripherals["robot"]
    boot_basic(machine)
    machine.type("10 POKE 40963,255:POKE 40962,239:POKE 40960,7\n"
                          "15 POKE 40961,5:POKE 40960,2:POKE 40960,7:W=0\n"
                          "20 IF PEEK(40960)=23 THEN 40\n"
                          "30 W=W+1:GOTO 20\n"
                          '40 PRINT "DONE";W\nRUN\n')
    assert machine.run(30_000_000) == "keywait"
    done = machine.transcript.rsplit("DONE", 1)[1].split()
    assert int(done[0]) > 10                        # it did wait, polling PB4 with PEEK
    report = robot.report()
    assert report["registers"] == [0, 0, 5, 0, 0, 0] and report["counters"][2] == 5
    assert report["movement_complete"] and report["lengths_in"][2] == 15.5 + 5 / 32
