"""`aim65 thesis` end to end: the printed program, typed poses, the leg table, the exact transcript."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

from peripherals.kinematics import PoseError, parse_pose
from thesis.session import collapse_repeats


def thesis(*args, input_text=None, timeout=600):
    return subprocess.run([sys.executable, "-m", "cli", "thesis", *args], capture_output=True, text=True,
                          input=input_text, timeout=timeout)


def test_parse_pose_and_collapse():
    assert parse_pose("0, 0,20 0 0 0") == (0, 0, 20, 0, 0, 0)
    with pytest.raises(PoseError):
        parse_pose("1,2,3")
    with pytest.raises(PoseError):
        parse_pose("1,2,3,4,5,x")
    assert collapse_repeats("A\nWAIT\nWAIT\nWAIT\nB") == "A\nWAIT   (x3)\nB"
    assert collapse_repeats("WAIT\nWAIT", {"WAIT": "why"}) == "WAIT   (x2: why)"


def test_printed_program_pose_table(tmp_path):
    report = tmp_path / "r.json"
    proc = thesis("--pose", "0,0,20,0,0,0", "--pps", "400", "--report", str(report))
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    assert "PLATFORM COORDINATE SYSTEM?? 0,0,20,0,0,0" in out
    assert "MOVEMENT COMPLETE" in out
    assert "WAIT   (x2: " in out                   # the polling loop, collapsed and explained
    table = [line.split() for line in out.splitlines() if line[:3] in (" 0 ", " 1 ", " 5 ")]
    assert table[0][2] == "221" and table[2][2] == "0"
    assert "pose reached" in out
    data = json.loads(report.read_text())
    assert data["registers"] == [221, 221, 195, 195, 221, 0]
    assert data["poses"][0]["message"] == "MOVEMENT COMPLETE"
    assert data["transcript"].count("WAIT") > 1     # the report keeps the exact transcript


def test_corrected_program_and_keys_transcript(tmp_path):
    keys = tmp_path / "k.txt"
    keys.write_text("0,0,20,0,0,0\n1,2\n3,4,5,6\nX,1,1,1,1,1\n")
    proc = thesis("--program", "corrected", "--keys", str(keys), "--pps", "400")
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    assert out.startswith("\nMEMORY SIZE? \nWIDTH? \n")
    assert "RUN\nPLATFORM COORDINATE SYSTEM?? 0,0,20,0,0,0\n" in out
    assert "\nWAIT\nWAIT\n" in out and "MOVEMENT COMPLETE" in out
    assert "?? 3,4,5,6" in out                      # too few values: BASIC asks again
    assert "?REDO FROM START" in out                # not a number


def test_bad_pose_is_one_line():
    proc = thesis("--pose", "1,2,3")
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "six numbers" in lines[0]
