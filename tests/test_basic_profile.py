"""basic/profile.py: the per-routine cycles of a short program add up to the measured window."""
from __future__ import annotations

import importlib.util
from pathlib import Path

from basic import profile
from basic.build import basic_rom

_spec = importlib.util.spec_from_file_location(
    "basic_cycles", Path(__file__).resolve().parents[1] / "benchmarks" / "basic_cycles.py")
_bc = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_bc)

PROGRAM = '10 PRINT "S"\n20 FOR K=1 TO 20\n30 A=K*2+1\n40 NEXT K\n50 PRINT "E"\n'


def test_totals_add_up_to_the_measured_cycles():
    p = profile.profile(PROGRAM)
    assert p.total == _bc.measure(basic_rom().image, PROGRAM)
    assert sum(r.cycles for r in p.routines) == p.total
    assert sum(p.by_file.values()) == p.total
    names = {r.name: r for r in p.routines}
    assert names["FMULTT"].cycles > 0 and names["NEWSTT"].entries >= 40
    assert names["CHRGET"].calls > 0
    hottest = sorted(p.routines, key=lambda r: r.cycles, reverse=True)
    top10 = profile.report(p, top=10)
    assert hottest[0].name in top10 and hottest[9].name in top10
    assert "FMULTT" in profile.report(p, top=len(p.routines))
