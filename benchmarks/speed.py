"""Emulation speed: the whole machine running BASIC, against a bare py65 MPU.

    python benchmarks/speed.py [--basic-rom FILE] [--repeat N] [--engine step|translate|both]

The machine workload boots the AIM, answers BASIC's cold start dialogue, types
a FOR loop program and RUN, and times the run until BASIC waits for a key again
(emulated cycles per wall second). The reference is py65's own MPU on a plain
list running a CPU-bound 6502 loop (loads, adds, stores, branches), in the same
process, alternating with the machine runs; the best of each is kept, and the
time is this process's CPU time, so that a busy host hurts both alike.
Targets: ratio >= 0.8 and > 4 M cycles/s.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from py65.devices.mpu6502 import MPU  # noqa: E402

from aim65.config import MachineConfig  # noqa: E402
from aim65.machine import Machine  # noqa: E402
from basic.build import with_our_basic  # noqa: E402
from basic.session import boot_basic  # noqa: E402

PROGRAM = ("10 FOR I=1 TO 1500\n"
           "20 A=A+I*2:B=A/3\n"
           "30 NEXT\n"
           "40 PRINT A\n")
DIALOGUE = "\n\n"

# a CPU-bound loop at $0400: sums a page into zero page, copies it, forever
CPU_LOOP = bytes([
    0xA2, 0x00,             # LDX #0
    0xA0, 0x00,             # LDY #0
    0x18,                   # CLC
    0xB9, 0x00, 0x02,       # LDA $0200,Y
    0x65, 0x10,             # ADC $10
    0x85, 0x10,             # STA $10
    0x99, 0x00, 0x03,       # STA $0300,Y
    0xC8,                   # INY
    0xD0, 0xF4,             # BNE -12
    0xE8,                   # INX
    0xD0, 0xF1,             # BNE -15
    0x4C, 0x00, 0x04,       # JMP $0400
])


def bare_py65(cycles: int) -> float:
    """Cycles per second of py65's MPU stepping the CPU loop on a plain list."""
    memory = [0] * 0x10000
    memory[0x0400:0x0400 + len(CPU_LOOP)] = CPU_LOOP
    cpu = MPU(memory=memory, pc=0x0400)
    start = time.process_time()
    while cpu.processorCycles < cycles:
        cpu.step()
    return cpu.processorCycles / (time.process_time() - start)


def make_machine(basic_rom=None, engine="translate") -> Machine:
    config = MachineConfig(engine=engine, printer=False)
    if basic_rom is None:
        return Machine(with_our_basic(config))
    return Machine(config.with_rom("Z26+Z25", basic_rom))


def machine_basic(basic_rom=None, engine="translate") -> tuple[float, int, str]:
    """(cycles per second, cycles, transcript) of the BASIC workload on the whole machine
    (the printer switched off: the workload is BASIC, not the print head's timing)."""
    m = make_machine(basic_rom, engine)
    boot_basic(m)
    m.type(PROGRAM)
    m.run(50_000_000)
    m.type("RUN\n")
    begin = m.cycles
    start = time.process_time()
    reason = m.run(2_000_000_000)
    elapsed = time.process_time() - start
    if reason != "keywait":
        raise SystemExit(f"the BASIC workload stopped with {reason!r} at PC=${m.cpu.pc:04X}")
    return (m.cycles - begin) / elapsed, m.cycles - begin, m.transcript


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--basic-rom", help="a genuine 8 KiB BASIC image instead of ours")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--engine", choices=("step", "translate", "both"), default="both")
    args = parser.parse_args(argv)
    basic = Path(args.basic_rom).read_bytes() if args.basic_rom else None
    engines = ("step", "translate") if args.engine == "both" else (args.engine,)

    best = dict.fromkeys(engines, 0.0)
    best_bare = 0.0
    cycles, transcript = 0, ""
    for _ in range(args.repeat):
        for engine in engines:
            speed, cycles, transcript = machine_basic(basic, engine)
            best[engine] = max(best[engine], speed)
        best_bare = max(best_bare, bare_py65(min(cycles, 5_000_000)))
    last = transcript.rstrip("\n").splitlines()[-3:]
    print(f"BASIC workload: {cycles} emulated cycles per run; output tail {last}")
    print(f"bare py65     : {best_bare / 1e6:6.2f} M cycles/s (plain list, CPU-bound loop)")
    for engine in engines:
        print(f"machine, {engine:9s}: {best[engine] / 1e6:6.2f} M cycles/s, "
              f"ratio {best[engine] / best_bare:5.2f} to bare py65")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
