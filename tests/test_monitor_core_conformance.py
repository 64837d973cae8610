"""Recorded transcripts of the genuine monitor that exercise only the core part of the new
monitor (../shared/conformance-monitor): all three sections must match byte for byte,
with the print head model reading the paper. And our BASIC on the new monitor.
"""
from __future__ import annotations

import pytest

from monitor_core_rig import CoreRig

CORE_CASES = ["prompt_unknown", "mem_display", "addr_digits", "addr_edit", "registers",
              "n_socket_empty", "reset_warm", "basic_cold_warm"]


@pytest.mark.parametrize("name", CORE_CASES)
def test_core_transcript(conformance_monitor, name):
    keys = (conformance_monitor / f"{name}.keys").read_text(encoding="latin-1")
    expected = (conformance_monitor / f"{name}.out").read_text(encoding="latin-1")
    rig = CoreRig(basic="basic" in name)
    rig.keys(keys)
    assert rig.transcript() == expected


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
