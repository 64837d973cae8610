"""The debugger's run control and checkpoints on small programs in RAM.

The machine has no monitor (nothing depends on a ROM): each test pokes its
program at $0300, sets PC and SP, and checks PC, SP and the cycles after the
command against the 6502's cycle counts. Each program is listed in a comment.
"""
from __future__ import annotations

import pytest

from aim65.config import MachineConfig
from basic.debugview import BasicView
from aim65.debugger import Debugger
from aim65.machine import Machine

ORIGIN = 0x0300

# 0300 A9 41     LDA #$41        2
# 0302 20 10 03  JSR $0310       6
# 0305 EA        NOP             2
# 0306 4C 06 03  JMP $0306       3
# 0310 E8        INX             2
# 0311 20 20 03  JSR $0320       6
# 0314 C8        INY             2
# 0315 60        RTS             6
# 0320 48        PHA             3
# 0321 68        PLA             4
# 0322 60        RTS             6
CALLS = {0x0300: [0xA9, 0x41, 0x20, 0x10, 0x03, 0xEA, 0x4C, 0x06, 0x03],
         0x0310: [0xE8, 0x20, 0x20, 0x03, 0xC8, 0x60],
         0x0320: [0x48, 0x68, 0x60]}

# 0300 A2 00     LDX #0          2
# 0302 E8        INX             2
# 0303 4C 02 03  JMP $0302       3
COUNTER = {0x0300: [0xA2, 0x00, 0xE8, 0x4C, 0x02, 0x03]}

# 0300 A9 07     LDA #7          2
# 0302 8D 00 04  STA $0400       4
# 0305 AD 00 04  LDA $0400       4
# 0308 8D 10 A0  STA $A010       4   (a mirror of the user VIA's ORB)
# 030B 85 80     STA $80         3
# 030D 4C 0D 03  JMP $030D       3
STORES = {0x0300: [0xA9, 0x07, 0x8D, 0x00, 0x04, 0xAD, 0x00, 0x04, 0x8D, 0x10, 0xA0, 0x85, 0x80,
                   0x4C, 0x0D, 0x03]}

# the thesis's register load (lines 500-530) of 100 into leg 2, then a loop
# 0300 A9 FF     LDA #$FF
# 0302 8D 03 A0  STA DDRA
# 0305 A9 EF     LDA #$EF
# 0307 8D 02 A0  STA DDRB
# 030A A9 07     LDA #7
# 030C 8D 00 A0  STA ORB         select 7: no board
# 030F A9 64     LDA #100
# 0311 8D 01 A0  STA ORA         the data
# 0314 A9 02     LDA #2
# 0316 8D 00 A0  STA ORB         select board 2: its register latches
# 0319 4C 19 03  JMP $0319
LOAD_LEG_2 = {0x0300: [0xA9, 0xFF, 0x8D, 0x03, 0xA0, 0xA9, 0xEF, 0x8D, 0x02, 0xA0, 0xA9, 0x07, 0x8D, 0x00,
                       0xA0, 0xA9, 0x64, 0x8D, 0x01, 0xA0, 0xA9, 0x02, 0x8D, 0x00, 0xA0, 0x4C, 0x19, 0x03]}


def program(code: dict, robot: bool = False, sp: int = 0xFD):
    """(machine, debugger, cycles at the start) with code in RAM, PC at $0300."""
    peripherals = ()
    if robot:
        from peripherals.robot import RobotOptions
        peripherals = (RobotOptions(pps=2000.0),)
    m = Machine(MachineConfig(monitor="none", peripherals=peripherals))
    for addr, data in code.items():
        for i, b in enumerate(data):
            m.poke(addr + i, b)
    m.cpu.pc, m.cpu.sp = ORIGIN, sp
    return m, Debugger(m, basic=BasicView(m.peek)), m.cycles


def state(m, c0):
    return m.cpu.pc, m.cpu.sp, m.cycles - c0


# -- step, next, finish, until -------------------------------------------------------

def test_step_executes_one_instruction():
    m, dbg, c0 = program(CALLS)
    stop = dbg.step()
    assert stop.reason == "step"
    assert state(m, c0) == (0x0302, 0xFD, 2)


def test_step_n_executes_n_instructions():
    m, dbg, c0 = program(CALLS)
    dbg.step(3)                                   # LDA, JSR, INX
    assert state(m, c0) == (0x0311, 0xFB, 10)


def test_step_refuses_a_count_below_one():
    m, dbg, c0 = program(CALLS)
    with pytest.raises(ValueError, match="step counts 1 or more instructions, not -1"):
        dbg.step(-1)
    assert state(m, c0) == (0x0300, 0xFD, 0)


def test_next_runs_a_subroutine_and_its_calls_to_the_return():
    m, dbg, c0 = program(CALLS)
    dbg.step()
    stop = dbg.next()                             # JSR 6, INX 2, JSR 6, PHA 3, PLA 4, RTS 6, INY 2, RTS 6
    assert stop.reason == "next"
    assert state(m, c0) == (0x0305, 0xFD, 2 + 35)
    assert (m.cpu.x, m.cpu.y) == (1, 1)


def test_next_on_an_instruction_that_is_not_a_jsr_steps_once():
    m, dbg, c0 = program(CALLS)
    assert dbg.next().reason == "next"
    assert state(m, c0) == (0x0302, 0xFD, 2)


def test_next_stops_at_a_breakpoint_inside_the_subroutine():
    m, dbg, c0 = program(CALLS)
    dbg.step()
    dbg.break_at(0x0320)
    assert dbg.next().reason == "break"
    assert state(m, c0) == (0x0320, 0xF9, 2 + 14)


def test_finish_returns_from_the_subroutine_it_is_in():
    m, dbg, c0 = program(CALLS)
    dbg.step(2)                                   # into $0310
    assert state(m, c0) == (0x0310, 0xFB, 8)
    stop = dbg.finish()                           # INX 2, JSR 6, PHA 3, PLA 4, RTS 6, INY 2, RTS 6
    assert stop.reason == "finish"
    assert state(m, c0) == (0x0305, 0xFD, 8 + 29)


def test_finish_after_a_push_waits_for_the_rts_not_the_pla():
    m, dbg, c0 = program(CALLS)
    dbg.until(0x0321)                             # inside $0320, after PHA
    assert state(m, c0) == (0x0321, 0xF8, 2 + 6 + 2 + 6 + 3)
    dbg.finish()                                  # PLA 4, RTS 6
    assert state(m, c0) == (0x0314, 0xFB, 19 + 10)


def test_finish_with_an_empty_stack_is_refused():
    m, dbg, c0 = program(CALLS, sp=0xFF)
    with pytest.raises(ValueError, match=r"the stack is empty \(SP=\$FF\)"):
        dbg.finish()


def test_until_runs_to_an_address():
    m, dbg, c0 = program(CALLS)
    stop = dbg.until(0x0314)                      # LDA 2, JSR 6, INX 2, JSR 6, PHA 3, PLA 4, RTS 6
    assert stop.reason == "until"
    assert state(m, c0) == (0x0314, 0xFB, 29)


def test_until_the_current_address_runs_to_its_next_visit():
    m, dbg, c0 = program(CALLS)
    dbg.until(0x0306)
    start = m.cycles
    dbg.until(0x0306)                             # once round the JMP loop
    assert (m.cpu.pc, m.cycles - start) == (0x0306, 3)


def test_continue_stops_at_the_cycle_limit():
    m, dbg, c0 = program(COUNTER)
    stop = dbg.cont(100)
    assert stop.reason == "limit" and stop.detail == "100 cycles"
    assert 100 <= m.cycles - c0 < 103


# -- breakpoints ----------------------------------------------------------------------

def test_breakpoint_stops_before_the_instruction():
    m, dbg, c0 = program(CALLS)
    bp = dbg.break_at(0x0310)
    stop = dbg.cont(1000)
    assert (stop.reason, stop.detail) == ("break", "#1 break $0310  hits=1")
    assert state(m, c0) == (0x0310, 0xFB, 8)
    assert m.cpu.x == 0 and bp.hits == 1          # INX not yet executed


def test_continue_from_a_breakpoint_leaves_it():
    m, dbg, c0 = program(COUNTER)
    dbg.break_at(0x0303)
    dbg.cont(1000)
    dbg.cont(1000)
    assert m.cpu.x == 2 and m.cycles - c0 == 5 * 2 - 1


def test_condition_numbers_are_hex():
    m, dbg, c0 = program(COUNTER)
    dbg.break_at(0x0303, "X==10")
    dbg.cont(1000)
    assert m.cpu.x == 0x10 and m.cycles - c0 == 5 * 16 - 1


def test_condition_plus_number_is_decimal():
    m, dbg, c0 = program(COUNTER)
    dbg.break_at(0x0303, "X==+10")
    dbg.cont(1000)
    assert m.cpu.x == 10 and m.cycles - c0 == 5 * 10 - 1


def test_count_stops_from_the_nth_hit_on():
    m, dbg, c0 = program(COUNTER)
    bp = dbg.break_at(0x0303, count=3)
    dbg.cont(1000)
    assert m.cpu.x == 3 and bp.hits == 3
    dbg.cont(1000)
    assert m.cpu.x == 4 and bp.hits == 4


def test_ignore_passes_the_next_hits():
    m, dbg, c0 = program(COUNTER)
    bp = dbg.break_at(0x0303)
    dbg.cont(1000)
    dbg.set_ignore(bp.id, 2)
    dbg.cont(1000)
    assert m.cpu.x == 4 and bp.hits == 4 and bp.ignore == 0


def test_hits_count_only_when_the_condition_holds():
    m, dbg, c0 = program(COUNTER)
    bp = dbg.break_at(0x0303, "X & 1 == 0", count=2)       # (X & 1) == 0: even X
    dbg.cont(1000)
    assert m.cpu.x == 4 and bp.hits == 2


def test_disabled_breakpoint_does_not_stop():
    m, dbg, c0 = program(COUNTER)
    bp = dbg.break_at(0x0303)
    dbg.enable(bp.id, False)
    assert dbg.cont(200).reason == "limit" and bp.hits == 0


def test_deleted_breakpoint_removes_its_fetch_hook():
    m, dbg, c0 = program(COUNTER)
    bp = dbg.break_at(0x0303)
    dbg.delete(bp.id)
    assert dbg.cont(200).reason == "limit"
    assert m.bus.fetchers[0x03] is None           # the page runs on the fast path again


def test_breakpoint_range_stops_anywhere_in_it():
    m, dbg, c0 = program(CALLS)
    dbg.break_at(0x0320, end=0x0322)
    dbg.cont(1000)
    assert m.cpu.pc == 0x0320
    dbg.cont(1000)
    assert m.cpu.pc == 0x0321


def test_a_condition_that_fails_to_evaluate_stops_with_the_reason():
    m, dbg, c0 = program(COUNTER)
    dbg.break_at(0x0303, "1/(5-X) > 9")
    stop = dbg.cont(1000)
    assert (stop.reason, stop.detail) == ("error", "the condition of #1: division by zero")
    assert m.cpu.x == 5


def test_breakpoint_on_a_label_uses_the_documented_address():
    m, dbg, c0 = program(COUNTER)
    assert dbg.labels["OUTPUT"] == 0xE97A and dbg.labels["START"] == 0xE182
    assert dbg.break_at(dbg.labels["START"]).describe() == "#1 break $E182 (START)  hits=0"


# -- watches -------------------------------------------------------------------------

def test_watch_store_stops_after_the_write():
    m, dbg, c0 = program(STORES)
    stop = dbg.watch(0x0400)
    stop = dbg.cont(1000)
    assert (stop.reason, stop.detail) == ("watch", "#1 store $0400 = $07 by $0302")
    assert state(m, c0) == (0x0305, 0xFD, 6)


def test_watch_load_stops_after_the_read():
    m, dbg, c0 = program(STORES)
    dbg.watch(0x0400, access="r")
    stop = dbg.cont(1000)
    assert stop.detail == "#1 load $0400 = $07 by $0305"
    assert state(m, c0) == (0x0308, 0xFD, 10)


def test_watch_on_zero_page():
    m, dbg, c0 = program(STORES)
    dbg.watch(0x0080)
    stop = dbg.cont(1000)
    assert stop.detail == "#1 store $0080 = $07 by $030B"
    assert state(m, c0) == (0x030D, 0xFD, 17)


def test_watch_with_a_condition():
    m, dbg, c0 = program(STORES)
    dbg.watch(0x0400, 0x04FF, "rw", "A==8")
    assert dbg.cont(200).reason == "limit"


def test_watch_on_a_via_register_sees_its_mirrors():
    m, dbg, c0 = program(STORES)
    w = dbg.watch_register("via", "ORB")
    assert w.describe() == "#1 watch store user_via ORB ($A000)  hits=0"
    stop = dbg.cont(1000)
    assert stop.detail == "#1 store $A010 = $07 by $0308"
    assert m.cpu.pc == 0x030B and m.user_via.orb == 7


def test_watch_register_names_with_or_without_the_dash():
    m, dbg, c0 = program(STORES)
    assert dbg.watch_register("via", "t1cl").describe() == "#1 watch store user_via T1C-L ($A004)  hits=0"
    assert dbg.watch_register("sysvia", "PCR", "rw").describe() == \
        "#2 watch load/store system_via PCR ($A80C)  hits=0"
    with pytest.raises(ValueError, match="unknown VIA register 'XYZ'"):
        dbg.watch_register("via", "XYZ")


def test_deleting_the_last_watch_restores_the_bus_page():
    m, dbg, c0 = program(STORES)
    before = (m.bus.readers[4], m.bus.writers[4])
    w = dbg.watch(0x0400, access="rw")
    assert m.bus.writers[4] is not before[1]
    dbg.delete(w.id)
    assert (m.bus.readers[4], m.bus.writers[4]) == before


# -- peripherals' events ----------------------------------------------------------------

def test_catch_load_sees_board_0_latch_when_ddrb_makes_the_select_lines_0():
    m, dbg, c0 = program(LOAD_LEG_2, robot=True)
    dbg.catch("load")
    stop = dbg.cont(1000)
    assert stop.detail == f"#1 robot load leg=0 value=0 at cycle {c0 + 8}"
    assert m.cpu.pc == 0x030A


def test_catch_load_stops_after_the_register_latches():
    m, dbg, c0 = program(LOAD_LEG_2, robot=True)
    dbg.catch("load", "leg==2")
    stop = dbg.cont(1000)
    assert stop.reason == "event"
    # the latching STA starts 26 cycles in (the CPU counts an instruction's cycles after it)
    assert stop.detail == f"#1 robot load leg=2 value=100 at cycle {c0 + 26}"
    assert m.cpu.pc == 0x0319 and m.peripherals["robot"].report()["registers"][2] == 100


def test_catch_load_with_a_condition_on_the_leg():
    m, dbg, c0 = program(LOAD_LEG_2, robot=True)
    dbg.catch("load", "leg==3")
    assert dbg.cont(1000).reason == "limit"


def test_catch_pb4_sees_the_movement_start_and_end():
    m, dbg, c0 = program(LOAD_LEG_2, robot=True)
    dbg.catch("pb4")
    stop = dbg.cont(1000)
    assert stop.detail == f"#1 robot pb4 level=0 at cycle {c0 + 26}"
    stop = dbg.cont(10_000_000)
    assert stop.reason == "event" and stop.detail.startswith("#1 robot pb4 level=1 at cycle ")
    assert m.peripherals["robot"].report()["counters"][2] == 100


def test_catch_without_a_peripheral_is_refused():
    m, dbg, c0 = program(LOAD_LEG_2)
    with pytest.raises(ValueError, match="no peripheral reports events"):
        dbg.catch("load")


# -- the debugger does not change what the program does ------------------------------------

def test_stepping_and_stopping_reach_the_state_of_a_plain_run():
    plain, _, _ = program(LOAD_LEG_2, robot=True)
    plain.run(300_000)
    watched, dbg, c0 = program(LOAD_LEG_2, robot=True)
    dbg.break_at(0x0316)
    dbg.watch_register("via", "ORA", "rw")
    dbg.catch("pb4")
    while True:
        stop = dbg.cont(300_000 - (watched.cycles - c0))
        if stop.reason == "limit":
            break
        dbg.step(2)
    assert watched.cycles == plain.cycles
    assert (watched.cpu.pc, watched.cpu.a, watched.cpu.sp) == (plain.cpu.pc, plain.cpu.a, plain.cpu.sp)
    assert watched.peripherals["robot"].report() == plain.peripherals["robot"].report()


def test_history_records_the_stepped_instructions():
    m, dbg, c0 = program(CALLS)
    dbg.step(2)
    assert dbg.history_lines() == [f"{c0:>12} 0300 A=00 X=00 Y=00 SP=FD P=34  LDA #$41",
                                   f"{c0 + 2:>12} 0302 A=41 X=00 Y=00 SP=FD P=34  JSR $0310"]


def test_trace_writes_every_instruction(tmp_path):
    m, dbg, c0 = program(CALLS)
    dbg.trace_to(str(tmp_path / "t.txt"))
    dbg.until(0x0305)
    dbg.trace_to(None)
    lines = (tmp_path / "t.txt").read_text().splitlines()
    assert len(lines) == 9 and lines[-1].endswith("RTS") and " 0315 " in lines[-1]


# -- documented entry points on a ROM without our labels -----------------------------------

ENTRY_ROM = """
    ldx #$ff
    txs
loop:
    lda #$41
    jsr OUTPUT_AT
    jmp loop
.advance $E97A
OUTPUT_AT:
    inx
    rts
"""


def test_break_on_a_documented_entry_point_fires_on_any_rom():
    from rigs import rom_config
    m = Machine(rom_config(ENTRY_ROM))
    dbg = Debugger(m, basic=BasicView(m.peek))
    bp = dbg.break_at(dbg.labels["OUTPUT"])
    stop = dbg.cont(1000)
    assert (stop.reason, stop.detail) == ("break", "#1 break $E97A (OUTPUT)  hits=1")
    assert (m.cpu.a, m.cpu.sp) == (0x41, 0xFD)
    dbg.cont(1000)
    assert bp.hits == 2 and m.cpu.x == 0x00       # X went $FF -> $00 once INX ran
