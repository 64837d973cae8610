"""Shared fixtures: machines with our ROMs, the conformance folders, a chip rig, the robot."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED = Path(os.environ.get("AIM65_SHARED") or REPO.parent / "shared")


def shared_folder(name: str) -> Path:
    """A folder of ../shared; missing it is a failure under CI, a skip elsewhere."""
    folder = SHARED / name
    if not folder.is_dir():
        message = f"the shared material {folder} is missing (set AIM65_SHARED)"
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)
    return folder


@pytest.fixture
def conformance() -> Path:
    return shared_folder("conformance")


@pytest.fixture
def conformance_monitor() -> Path:
    return shared_folder("conformance-monitor")


@pytest.fixture
def machine():
    """A fresh AIM-65 with our monitor and our BASIC, 4 KiB of RAM, nothing on the user VIA."""
    from basic.session import machine_with_basic
    m = machine_with_basic()
    yield m
    m.close()


@pytest.fixture
def basic_machine():
    """Our machine booted into BASIC with the default answers, waiting at its prompt."""
    from basic.session import boot_basic, machine_with_basic
    m = machine_with_basic()
    boot_basic(m)
    yield m
    m.close()


@pytest.fixture
def robot_rig():
    from rigs import RobotRig
    return RobotRig


@pytest.fixture
def monitor():
    """Our machine warm-started to the monitor's prompt `<` with the printer off (PRIFLG 0),
    the display stream emptied (tests/monitor_core_rig.py)."""
    from monitor_core_rig import CoreRig
    rig = CoreRig()
    assert rig.warm_boot() == "keywait"
    rig.clear_stream()
    yield rig
    rig.m.close()
