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


def basic_command(name: str, *options: str) -> None:
    """`aim65 basic --keys -` with the case's keys on stdin prints its transcript, status 0."""
    keys, expected = files(name)
    proc = subprocess.run([sys.executable, "-m", "cli", "basic", "--no-robot", *options, "--max-cycles",
                           str(MAX_CYCLES), "--keys", "-"], input=keys.encode("latin-1"),
                          capture_output=True, timeout=300, cwd=REPO)
    assert proc.stdout.decode("latin-1") == expected
    assert proc.returncode == 0, proc.stderr.decode(errors="replace")


@pytest.mark.parametrize("name", THROUGH_CLI)
def test_case_through_the_command_line(name):
    basic_command(name)


# The genuine-image path: our BASIC's bytes in Z26+Z25 as a user's image file comes in,
# with no labels, so nothing (the typist, the stream) can lean on knowing our ROM's routines.
FUZZ = [name for name in CASES if name.startswith("fuzz_")] or CASES[:1]


@pytest.fixture(scope="module")
def image_file(tmp_path_factory):
    from basic.build import basic_rom
    path = tmp_path_factory.mktemp("rom") / "basic.bin"
    path.write_bytes(basic_rom().image)
    return path


@pytest.mark.parametrize("name", FUZZ)
def test_case_as_a_users_image(name, image_file):
    from aim65.config import MachineConfig
    keys, expected = files(name)
    config = MachineConfig().with_rom("Z26+Z25", image_file.read_bytes(), str(image_file))
    transcript, reason = run_case(keys, config=config, max_cycles=MAX_CYCLES)
    assert transcript == expected
    assert reason == "keywait"


def test_a_case_through_basic_rom_on_the_command_line(image_file):
    basic_command(FUZZ[0], "--basic-rom", str(image_file))
