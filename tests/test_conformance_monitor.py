"""Every transcript of the genuine AIM 65 monitor (../shared/conformance-monitor) through our
whole machine and our monitor, all three sections byte for byte: the display stream, the
printed paper (read back from the print head's dots), the display at every key event."""
import subprocess
import sys

import pytest
from conftest import REPO, SHARED, shared_folder

from aim65.frontend.scripted import monitor_sections, run_monitor_keys
from basic.session import machine_with_basic

FOLDER = SHARED / "conformance-monitor"
CASES = sorted(p.stem for p in FOLDER.glob("*.keys")) or ["(no cases: the folder is missing)"]


def files(name: str) -> tuple[str, str]:
    folder = shared_folder("conformance-monitor")
    return ((folder / f"{name}.keys").read_bytes().decode("latin-1"),
            (folder / f"{name}.out").read_bytes().decode("latin-1"))


@pytest.mark.parametrize("name", CASES)
def test_case(name):
    keys, expected = files(name)
    machine = machine_with_basic()
    reason = run_monitor_keys(machine, keys)
    assert monitor_sections(machine, reason) == expected


def test_a_case_through_the_command_line():
    keys, expected = files("registers")
    proc = subprocess.run([sys.executable, "-m", "cli", "monitor", "--no-robot", "--keys", "-"],
                          input=keys.encode("latin-1"), capture_output=True, timeout=300, cwd=REPO)
    assert proc.stdout.decode("latin-1") == expected
    assert proc.returncode == 0, proc.stderr.decode(errors="replace")
