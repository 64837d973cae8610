"""Every transcript of the genuine AIM 65 BASIC (../shared/conformance) through our whole
machine, byte for byte: in this process (a fresh machine each) and, for a few, through
the real command line (`aim65 basic --keys FILE`)."""
import os
import subprocess
import sys

import pytest
from conftest import REPO, SHARED, shared_folder

from basic.session import run_case

FOLDER = SHARED / "conformance"
CASES = sorted(p.stem for p in FOLDER.glob("*.keys")) or ["(no cases: the folder is missing)"]
# a runaway must not hold up the suite
MAX_CYCLES = int(os.environ.get("AIM65_CONFORMANCE_CYCLES", "60000000"))
THROUGH_CLI = CASES[:3]


def files(name: str) -> tuple[str, str]:
    folder = shared_folder("conformance")
    return ((folder / f"{name}.keys").read_bytes().decode("latin-1"),
            (folder / f"{name}.out").read_bytes().decode("latin-1"))


@pytest.mark.parametrize("name", CASES)
def test_case(name):
    keys, expected = files(name)
    transcript, reason = run_case(keys, max_cycles=MAX_CYCLES)
    assert transcript == expected
    assert reason == "keywait"


@pytest.mark.parametrize("name", THROUGH_CLI)
def test_case_through_the_command_line(name):
    keys, expected = files(name)
    proc = subprocess.run([sys.executable, "-m", "cli", "basic", "--no-robot", "--max-cycles",
                           str(MAX_CYCLES), "--keys", "-"], input=keys.encode("latin-1"),
                          capture_output=True, timeout=300, cwd=REPO)
    assert proc.stdout.decode("latin-1") == expected
    assert proc.returncode == 0, proc.stderr.decode(errors="replace")
