"""The whole machine under both engines: the same transcripts, cycle counts, registers,
memory and robot traces (the longer runs, BM4-BM8, are in benchmarks/engine_speed.py)."""
from pathlib import Path

import pytest
from rigs import assemble_monitor
from test_machine import HELD_IRQ, T1_IRQ

from aim65.config import MachineConfig
from aim65.frontend.scripted import boot, run_keys
from aim65.machine import Machine
from basic.session import machine_with_basic

SHARED = Path(__file__).resolve().parents[2] / "shared"
CONFORMANCE = sorted((SHARED / "conformance").glob("*.keys"))
ENGINES = ("step", "translate")


def end_state(m, reason):
    cpu = m.cpu
    return {"reason": reason, "transcript": m.transcript, "cycles": m.cycles,
            "registers": (cpu.pc, cpu.a, cpu.x, cpu.y, cpu.sp, cpu.p), "memory": m.bus.ram[:0x10000]}


def basic_run(keys, engine, max_cycles=400_000_000):
    m = machine_with_basic(MachineConfig(engine=engine))
    boot(m, enter_basic=True)
    return end_state(m, run_keys(m, keys, max_cycles=max_cycles))


def assert_same(states):
    step, translate = (states[e] for e in ENGINES)
    for key in step:
        assert step[key] == translate[key], key


@pytest.mark.parametrize("case", CONFORMANCE[::3], ids=lambda p: p.stem)
def test_basic_conformance_transcripts(case):
    keys = case.read_bytes().decode("latin-1")
    states = {e: basic_run(keys, e) for e in ENGINES}
    assert states["step"]["reason"] == "keywait"
    assert_same(states)


@pytest.mark.parametrize("n", [1, 2, 3])
def test_rugg_feldman_benchmarks(n):
    program = (SHARED / "bench" / f"bm{n}.bas").read_text().strip()
    states = {e: basic_run(f"\n\n{program}\nRUN\n", e) for e in ENGINES}
    assert states["step"]["transcript"].rstrip().endswith("E")
    assert_same(states)


@pytest.mark.parametrize("code", [T1_IRQ, HELD_IRQ], ids=["free-running-T1", "held-until-CLI"])
def test_timer_interrupts(code):
    image = assemble_monitor(code, irq=True)
    states = {}
    for engine in ENGINES:
        m = Machine(MachineConfig(engine=engine).with_rom("Z23+Z22", image))
        reason = m.run(200_000)
        states[engine] = end_state(m, reason)
        assert m.bus.ram[0x11] >= 1             # the handler ran
    assert_same(states)


def test_appendix_a_poses_and_the_robot_trace(tmp_path):
    """Appendix A, printed listing, on three poses (one unreachable): what it printed, the
    cycles, and the boards' log of register loads and leg starts/stops with their cycles."""
    from peripherals.robot import RobotOptions
    from thesis.session import ThesisRun

    poses = [(0, 0, 20, 0, 0, 0), (1, -1, 21, 5, 0, -5), (0, 0, 40, 0, 0, 0)]
    results = {}
    for engine in ENGINES:
        trace = tmp_path / f"{engine}.log"
        config = MachineConfig(engine=engine, peripherals=(RobotOptions(pps=400.0, trace_path=str(trace)),))
        run = ThesisRun("printed", machine=machine_with_basic(config))
        run.start()
        outcomes = [run.pose(p) for p in poses]
        run.machine.close()
        results[engine] = ([(o.output, o.message, o.cycles) for o in outcomes],
                           end_state(run.machine, None), trace.read_text())
    step, translate = results["step"], results["translate"]
    assert step[0] == translate[0]
    assert step[1] == translate[1]
    assert step[2] == translate[2] and "start" in step[2].lower()


def test_step_switch_and_hooks_fall_back_exactly():
    """The STEP switch on (an NMI after every instruction below $A000) and a hook added
    mid-run: both engines stop at the same place with the same cycles."""
    program = "10 FOR I=1 TO 20:A=A+I:NEXT\n20 PRINT A\n"
    states = {}
    for engine in ENGINES:
        m = machine_with_basic(MachineConfig(engine=engine))
        boot(m, enter_basic=True)
        run_keys(m, "\n\n" + program)
        seen = []
        m.add_fetch_hook(0x00BF, lambda pc: seen.append(m.cycles) and False)
        m.type("RUN\n")
        reason = m.run(100_000_000)
        m.step_switch = True                    # then the monitor's trace of BASIC below $A000
        m.type("RUN\n")
        after = m.run(300_000)
        states[engine] = (end_state(m, reason), seen, after, m.cycles, m.bus.ram[:0x10000])
    assert states["step"] == states["translate"] and len(states["step"][1]) > 100


# decimal ADC in the middle of a trace that followed a JSR: the engine steps that ADC with
# py65, at the PC the trace stopped at (the monitor's NOUT does this for every hex digit)
DECIMAL_MID_TRACE = """
    ldx #$ff
    txs
    ldy #$00
loop:
    lda #$27
    jsr digit
    sta $0200,y
    iny
    bne loop
hang:
    jmp hang
digit:
    and #$0f
    sed
    clc
    adc #$90
    adc #$40
    cld
    rts
"""


def test_a_decimal_add_after_a_followed_jsr_is_stepped_where_the_trace_stopped():
    states = {}
    for engine in ENGINES:
        m = Machine(MachineConfig(engine=engine).with_rom("Z23+Z22", assemble_monitor(DECIMAL_MID_TRACE)))
        states[engine] = end_state(m, m.run(40_000))
    assert_same(states)
    assert states["step"]["memory"][0x0200:0x0300] == [ord("7")] * 256


def test_a_monitor_transcript_under_both_engines():
    from aim65.frontend.scripted import monitor_sections, run_monitor_keys
    keys = (SHARED / "conformance-monitor" / "mnemonic_modes.keys").read_text(encoding="latin-1")
    states = {}
    for engine in ENGINES:
        m = machine_with_basic(MachineConfig(engine=engine))
        reason = run_monitor_keys(m, keys)
        states[engine] = {**end_state(m, reason), "sections": monitor_sections(m, reason)}
    assert_same(states)
