"""Every conformance transcript (recorded on the genuine machine) through our whole machine.

The cases run in this process, a fresh Machine each, and a few also through the
real command line (`python -m cli basic --keys FILE`), compared byte for byte.
The folder is ../shared/conformance beside the repository, or $AIM65_CONFORMANCE.
"""
import os
import subprocess
import sys
from pathlib import Path

import pytest

from aim65.frontend.scripted import run_case

REPO = Path(__file__).resolve().parents[1]
FOLDER = Path(os.environ.get("AIM65_CONFORMANCE") or REPO.parent / "shared" / "conformance")
CASES = sorted(p.stem for p in FOLDER.glob("*.keys")) if FOLDER.is_dir() else []
# a runaway in an unfinished interpreter must not hold up the suite
MAX_CYCLES = int(os.environ.get("AIM65_CONFORMANCE_CYCLES", "30000000"))
THROUGH_CLI = CASES[:3]


def expected(name: str) -> str:
    return (FOLDER / f"{name}.out").read_bytes().decode("latin-1")


def keys(name: str) -> str:
    return (FOLDER / f"{name}.keys").read_bytes().decode("latin-1")


def test_conformance_folder_is_there():
    if not FOLDER.is_dir():
        pytest.skip(f"no conformance transcripts at {FOLDER} (set AIM65_CONFORMANCE)")
    assert CASES, f"{FOLDER} has no *.keys files"


@pytest.mark.parametrize("name", CASES)
def test_case(name):
    transcript, reason = run_case(keys(name), max_cycles=MAX_CYCLES)
    assert transcript == expected(name)
    assert reason == "keywait"


@pytest.mark.parametrize("name", THROUGH_CLI)
def test_case_through_the_command_line(name):
    proc = subprocess.run([sys.executable, "-m", "cli", "basic", "--max-cycles",
                           str(MAX_CYCLES), "--keys", str(FOLDER / f"{name}.keys")],
                          capture_output=True, timeout=300, cwd=REPO)
    assert proc.stdout.decode("latin-1") == expected(name)
    assert proc.returncode == 0, proc.stderr.decode(errors="replace")
