"""Accuracy of our AIM 65 BASIC's transcendental functions against exact math.

The functions are evaluated with the bit-exact model basic/floatmodel_funcs.py
(tests/test_float_functions.py checks it against the 6502 code), on arguments
that are exact stored BASIC numbers, and each result is taken as a variable
would hold it (packed, i.e. rounded). It is compared with Python's math module
on the same exact argument.

    python benchmarks/float_accuracy.py [--n N] [--seed S]

Prints, per function and argument range, the maximum and RMS relative error,
also in units of 2^-32 (one unit in the last place of the 32-bit mantissa is
2^-32..2^-31 relative), and the worst argument.
"""
from __future__ import annotations

import argparse
import math
import random

from basic import floatmodel as fm
from basic import floatmodel_funcs as ff

ULP = 2.0 ** -32


def exact(x: float) -> fm.Fac:
    """x as a stored BASIC number (Round, X = 0)."""
    return ff.store(fm.from_float(x))


def log_uniform(rng: random.Random, lo: float, hi: float) -> float:
    return math.exp(rng.uniform(math.log(lo), math.log(hi)))


# name, model(x) or model(x, y), exact function, argument generator, relative-error floor
CASES = [
    ("LOG", "x in [1e-3, 1e6]", ff.log, math.log, lambda r: (log_uniform(r, 1e-3, 1e6),), 0.0),
    ("LOG", "x in [0.5, 2]", ff.log, math.log, lambda r: (r.uniform(0.5, 2.0),), 0.0),
    ("EXP", "x in [-87, 87]", ff.exp, math.exp, lambda r: (r.uniform(-87.0, 87.0),), 0.0),
    ("EXP", "x in [-1, 1]", ff.exp, math.exp, lambda r: (r.uniform(-1.0, 1.0),), 0.0),
    ("SQR", "x in [1e-6, 1e9]", ff.sqr, math.sqrt, lambda r: (log_uniform(r, 1e-6, 1e9),), 0.0),
    ("SIN", "x in [-pi/2, pi/2]", ff.sin, math.sin, lambda r: (r.uniform(-1.5707, 1.5707),), 1e-3),
    ("SIN", "x in [1e-8, 1e-2], log-uniform", ff.sin, math.sin, lambda r: (log_uniform(r, 1e-8, 1e-2),), 0.0),
    ("SIN", "x in -[1e-8, 1e-2], log-unif.", ff.sin, math.sin, lambda r: (-log_uniform(r, 1e-8, 1e-2),), 0.0),
    ("SIN", "x in [-100, 100]", ff.sin, math.sin, lambda r: (r.uniform(-100.0, 100.0),), 1e-3),
    ("COS", "x in [-pi, pi]", ff.cos, math.cos, lambda r: (r.uniform(-3.1415, 3.1415),), 1e-3),
    ("TAN", "x in [-1.5, 1.5]", ff.tan, math.tan, lambda r: (r.uniform(-1.5, 1.5),), 1e-3),
    ("^", "x in [0.1, 10], y in [-5, 5]", ff.fpwrt, math.pow,
     lambda r: (r.uniform(0.1, 10.0), r.uniform(-5.0, 5.0)), 0.0),
    ("^", "x in [1, 10], y integer 1..9", ff.fpwrt, math.pow,
     lambda r: (float(r.randint(1, 10)), float(r.randint(1, 9))), 0.0),
]


def measure(model, ref, gen, floor: float, n: int, rng: random.Random):
    """(max rel, rms rel, worst args, max abs, count) over n arguments."""
    worst, worst_args, sq, count, max_abs = 0.0, None, 0.0, 0, 0.0
    for _ in range(n):
        args = [exact(a) for a in gen(rng)]
        xs = [fm.to_float(a) for a in args]
        want = ref(*xs)
        try:
            got = fm.to_float(ff.store(model(*args)))
        except (fm.FloatOverflow, fm.IllegalQuantity, fm.DivisionByZero):
            continue
        err = abs(got - want)
        max_abs = max(max_abs, err)
        if abs(want) < floor or want == 0:
            continue
        rel = err / abs(want)
        sq += rel * rel
        count += 1
        if rel > worst:
            worst, worst_args = rel, xs
    rms = math.sqrt(sq / count) if count else 0.0
    return worst, rms, worst_args, max_abs, count


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=2000, help="arguments per case")
    ap.add_argument("--seed", type=int, default=1981)
    opts = ap.parse_args(argv)
    print(f"{'function':8} {'arguments':30} {'max rel':>10} {'(2^-32)':>8} {'rms rel':>10} "
          f"{'(2^-32)':>8} {'max abs':>10}  worst argument")
    for name, what, model, ref, gen, floor in CASES:
        rng = random.Random(opts.seed)
        worst, rms, args, max_abs, count = measure(model, ref, gen, floor, opts.n, rng)
        where = ", ".join(f"{a:.10g}" for a in args) if args else "-"
        print(f"{name:8} {what:30} {worst:10.3e} {worst / ULP:8.1f} {rms:10.3e} {rms / ULP:8.1f} "
              f"{max_abs:10.3e}  {where}")
    print("(relative errors of SIN, COS and TAN leave out results below 1e-3 in magnitude;"
          " max abs covers all)")


if __name__ == "__main__":
    main()
