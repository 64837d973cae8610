"""Emulated 6502 cycles from RUN to the final E for the Rugg/Feldman benchmarks BM1-BM8.

Our BASIC against the genuine AIM 65 BASIC V1.1 (the counts measured on the
genuine ROM under py65 with the monitor's entry points trapped, given in the
project's developer guide). We measure the same way, with basic/trapharness.py:
the count starts when BASIC has read the RETURN that ends `RUN` and stops when
it hands the final `E` to the monitor's OUTPUT routine. A ratio at most 1.0
means our BASIC is no slower than the genuine one.

    python benchmarks/basic_cycles.py [--bench DIR]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from basic.build import basic_rom
from basic.size import measure as measure_rom
from basic.trapharness import WindowHarness

GENUINE = {1: 1_247_811, 2: 8_572_446, 3: 16_113_666, 4: 17_994_513, 5: 19_423_513,
           6: 29_035_189, 7: 45_553_189, 8: 106_372_248}


def measure(rom: bytes, program: str, max_cycles: int = 400_000_000) -> int | None:
    keys = "\n\n" + program.strip() + "\nRUN\n"
    h = WindowHarness(rom, keys)
    h.run(max_cycles)
    if h.start is None or h.end is None:
        return None
    return h.end - h.start


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", default=str(Path(__file__).resolve().parents[2] / "shared" / "bench"))
    args = ap.parse_args(argv)
    rom = basic_rom()
    used = measure_rom()[1]
    print(f"our BASIC ROM: {len(rom.image)} bytes, {used} of them code and data")
    print(f"{'bench':<6}{'ours':>14}{'genuine':>14}{'ratio':>8}")
    worst = 0.0
    for n in range(1, 9):
        path = Path(args.bench) / f"bm{n}.bas"
        if not path.exists():
            print(f"BM{n}: {path} is missing", file=sys.stderr)
            continue
        ours = measure(rom.image, path.read_text())
        if ours is None:
            print(f"BM{n:<4}{'did not finish':>14}{GENUINE[n]:>14,}")
            worst = float("inf")
            continue
        ratio = ours / GENUINE[n]
        worst = max(worst, ratio)
        print(f"BM{n:<4}{ours:>14,}{GENUINE[n]:>14,}{ratio:>8.3f}")
    print(f"worst ratio {worst:.3f} (target: at most 1.0)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
