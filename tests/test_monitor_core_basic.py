"""Our BASIC on the new monitor: GET, the F1 break key, the warm start after ESC."""
from __future__ import annotations

import pytest

from monitor_core_rig import CoreRig



@pytest.fixture
def basic():
    rig = CoreRig(basic=True)
    assert rig.warm_boot() == "keywait"
    rig.keys("5\n\n\n")
    rig.clear_stream()
    return rig


def test_basic_get_reads_a_key_without_waiting(basic):
    basic.keys('10 GET A$\n20 IF A$="" GOTO 10\n30 PRINT "GOT ";A$\nRUN\n{POLL 6}Q')
    assert basic.stream.endswith("RUN\nGOT Q\n\n")


def test_basic_break_key_is_f1(basic):
    basic.keys("10 A=A+1:GOTO 10\nRUN\n{POLL 3}{F1}PRINT A\n")
    assert basic.stream.endswith("RUN\n\n BREAK IN  10\nPRINT A\n 1 \n\n")


def test_basic_warm_start_after_esc_keeps_the_program(basic):
    basic.keys("10 PRINT 6*7\n{ESC}6LIST\n")
    assert basic.stream.endswith("10 PRINT 6*7\n \n<6>\nLIST\n\n 10 PRINT 6*7\n")
