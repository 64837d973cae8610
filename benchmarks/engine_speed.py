"""The translating engine against stepping, and against a bare py65 MPU.

    python benchmarks/engine_speed.py [--bench DIR] [--skip-all-bm] [--skip-pose]

1. BM7 (Rugg/Feldman) on our BASIC image, each side in a fresh process whose
   whole CPU time is measured (start-up, imports, boot and BASIC's cold start
   included), side by side in this one run:
   - bare py65: py65's own MPU stepping on a plain list, BASIC at $B000 and a
     few 6502 stubs at the monitor's entry points BASIC calls (output into a
     buffer, keys from a buffer), no Python in the loop but `step()`;
   - our whole machine (our monitor, the display, the chips; the printer switched
     off, so that both sides run BASIC and not the print head's timing) with
     --engine step and with --engine translate (its disk cache warm, as after
     any first run; the cold figure is printed too).
   Both sides answer MEMORY SIZE? with 4096 (a plain list has no end of RAM to find).
2. BM1-BM8 and one Appendix A pose on the whole machine in this process, both
   engines: CPU seconds, the gain, and a check that cycles and transcripts agree.
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
DEFAULT_BENCH = ROOT.parent / "shared" / "bench"
DIALOGUE = "4096\n\n"

OUT_BUF, KEY_BUF = 0x2000, 0x3000
# the monitor entry points BASIC calls, as 6502 stubs that keep the flags (PHP/PLP)
STUBS = {
    0xE97A: [0x08, 0x8D, OUT_BUF & 0xFF, OUT_BUF >> 8, 0xEE, 0x7C, 0xE9, 0xD0, 0x03, 0xEE, 0x7D, 0xE9,
             0x28, 0x60],                                   # OUTPUT: STA buffer, pointer += 1
    0xE9BC: [0x4C, 0x7A, 0xE9],                             # OUTALL: JMP OUTPUT
    0xEA24: [0x08, 0x48, 0xA9, 0x0D, 0x20, 0x7A, 0xE9, 0x68, 0x28, 0x60],   # CRCK: a CR
    0xE7DC: [0x08, 0x48, 0xA9, 0x08, 0x20, 0x7A, 0xE9, 0x68, 0x28, 0x60],   # PSLS: a backspace
    0xFE83: [0x08, 0xAD, KEY_BUF & 0xFF, KEY_BUF >> 8, 0xEE, 0x85, 0xFE, 0xD0, 0x03, 0xEE, 0x86, 0xFE,
             0x28, 0x60],                                   # CUREAD: LDA keys, pointer += 1
    0xE993: [0x4C, 0x83, 0xFE],                             # INALL: JMP CUREAD
    0xECEF: [0x08, 0xA0, 0x00, 0x28, 0x60],                 # ROONEK: Y = 0 (no key)
    0xEC43: [0x08, 0xA9, 0x00, 0x28, 0x60],                 # GETKY: A = 0
    0xEC40: [0x60], 0xE848: [0x60], 0xE871: [0x60], 0xE50A: [0x60], 0xE520: [0x60],
}


def program_keys(bench: Path, n: int) -> str:
    return DIALOGUE + (bench / f"bm{n}.bas").read_text().strip() + "\nRUN\n"


# -- the sides, each run in a child process -----------------------------------------

def side_bare(keys: str) -> dict:
    from py65.devices.mpu6502 import MPU

    from basic.build import basic_rom
    memory = [0] * 0x10000
    memory[0xB000:0xD000] = list(basic_rom().image)
    for addr, code in STUBS.items():
        memory[addr:addr + len(code)] = code
    data = keys.replace("\n", "\r").encode("latin-1")
    memory[KEY_BUF:KEY_BUF + len(data)] = list(data)
    memory[0xA411], memory[0xA412], memory[0xA413] = 0x80, 0x0D, 0x0D      # PRIFLG, INFLG, OUTFLG
    memory[0xA482] = 0xFF                                                  # no key down: no break
    cpu = MPU(memory=memory, pc=0xB000)
    cpu.sp = 0xFF
    step = cpu.step
    while cpu.processorCycles < 2_000_000_000:
        for _ in range(1000):
            step()
        out_end = memory[0xE97C] | memory[0xE97D] << 8
        text = bytes(b & 0x7F for b in memory[OUT_BUF:out_end]).decode("latin-1")
        run_at = text.rfind("RUN\r")
        if run_at >= 0 and "E\r" in text[run_at + 4:]:
            break
    return {"cycles": cpu.processorCycles, "tail": text.replace("\r", "\n").replace("\0", "")[-20:]}


def side_machine(keys: str, engine: str) -> dict:
    from aim65.config import MachineConfig
    from aim65.frontend.scripted import boot, run_keys
    from basic.session import machine_with_basic
    m = machine_with_basic(MachineConfig(engine=engine, printer=False))
    boot(m, enter_basic=True)
    reason = run_keys(m, keys, max_cycles=2_000_000_000)
    return {"cycles": m.cycles, "tail": m.transcript[-20:], "reason": reason}


def child(side: str, keys: str, env=None) -> dict:
    """Run one side in a fresh process; its CPU time (user + system, start-up included)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.run([sys.executable, __file__, "--side", side], input=keys, capture_output=True,
                          text=True, env=env, check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    result = json.loads(proc.stdout)
    result["cpu"] = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return result


# -- in-process comparisons -----------------------------------------------------------

def timed_basic(keys: str, engine: str):
    from aim65.config import MachineConfig
    from aim65.frontend.scripted import boot, run_keys
    from basic.session import machine_with_basic
    start = time.process_time()
    m = machine_with_basic(MachineConfig(engine=engine, printer=False))
    boot(m, enter_basic=True)
    run_keys(m, keys, max_cycles=2_000_000_000)
    return time.process_time() - start, (m.cycles, m.transcript, m.bus.ram[:0x10000])


def timed_pose(engine: str, pps: float):
    from aim65.config import MachineConfig
    from basic.session import machine_with_basic
    from peripherals.robot import RobotOptions
    from thesis.session import ThesisRun
    start = time.process_time()
    config = MachineConfig(engine=engine, printer=False, peripherals=(RobotOptions(pps=pps),))
    run = ThesisRun("printed", machine=machine_with_basic(config))
    run.start()
    outcome = run.pose((1, -1, 21, 5, 0, -5))
    return time.process_time() - start, (outcome.output, outcome.cycles, run.machine.cycles)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", default=str(DEFAULT_BENCH))
    ap.add_argument("--side", help=argparse.SUPPRESS)
    ap.add_argument("--skip-all-bm", action="store_true", help="only BM7 against bare py65")
    ap.add_argument("--skip-pose", action="store_true")
    args = ap.parse_args(argv)
    if args.side:
        keys = sys.stdin.read()
        result = side_bare(keys) if args.side == "bare" else side_machine(keys, args.side)
        print(json.dumps(result))
        return 0

    bench = Path(args.bench)
    keys = program_keys(bench, 7)
    from aim65.core.engine import cache_file_for
    from aim65.machine import Machine  # noqa: F401  (the ROMs are assembled before timing)
    from basic.build import basic_rom
    basic_rom()
    cold_env = dict(os.environ, AIM65_CACHE=str(Path(os.environ.get("TMPDIR", "/tmp")) /
                                                f"aim65-cold-{os.getpid()}"))
    print("BM7 on our BASIC image, CPU time of a fresh process each (start-up included):")
    cold = child("translate", keys, cold_env)            # also fills a private cache: the cold figure
    sides = {side: child(side, keys) for side in ("bare", "step", "translate")}
    sides["translate"] = child("translate", keys)        # warm disk cache
    bare = sides["bare"]["cpu"]
    for name, r in [("bare py65 MPU", sides["bare"]), ("machine, --engine step", sides["step"]),
                    ("machine, --engine translate", sides["translate"]),
                    ("  (translate, empty disk cache)", cold)]:
        rate = r["cycles"] / r["cpu"] / 1e6
        print(f"  {name:<32}{r['cpu']:7.2f} s  {r['cycles']:>11,} cycles  {rate:6.2f} M cycles/s  "
              f"x{bare / r['cpu']:5.2f} of bare py65 (time)")
    print(f"  translate / step: x{sides['step']['cpu'] / sides['translate']['cpu']:.2f}; "
          f"output tails {[sides[s]['tail'][-6:] for s in sides]}")
    del cache_file_for

    if not args.skip_all_bm:
        print("BM1-BM8 on the whole machine (this process, boot included), both engines:")
        for n in range(1, 9):
            path = bench / f"bm{n}.bas"
            if not path.exists():
                continue
            t_step, s_step = timed_basic(program_keys(bench, n), "step")
            t_tr, s_tr = timed_basic(program_keys(bench, n), "translate")
            same = "identical" if s_step == s_tr else "DIFFERENT"
            print(f"  BM{n}: {s_step[0]:>12,} cycles  step {t_step:6.2f} s  translate {t_tr:6.2f} s  "
                  f"x{t_step / t_tr:5.2f}  ({same})")
    if not args.skip_pose:
        print("Appendix A, one pose (1,-1,21,5,0,-5), printed listing, boot and RUN included:")
        for pps in (400.0, 4.0):
            t_step, s_step = timed_pose("step", pps)
            t_tr, s_tr = timed_pose("translate", pps)
            same = "identical" if s_step == s_tr else "DIFFERENT"
            print(f"  {pps:g} turns/s: {s_step[2]:>12,} cycles  step {t_step:6.2f} s  "
                  f"translate {t_tr:6.2f} s  x{t_step / t_tr:5.2f}  ({same})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
