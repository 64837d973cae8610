"""`aim65 sweep`: Appendix A over many poses, against the listing model and the reference IK.

Expected values come from `thesis.listing_model` (what each listing commands,
the robot at power-up before every pose) and `peripherals.kinematics` (the
reference IK), never from an earlier run of the sweep.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from cli.main import main
from peripherals import kinematics
from thesis import listing_model
from thesis.fidelity import vertical_pose_for
from thesis.sweep import COLUMNS, OUTCOMES, SweepSession, SweepSettings, run_batch, typed
from thesis.sweep_figure import figure_size_px
from thesis.sweep_table import read_rows

REPO = Path(__file__).resolve().parents[1]
# Depend on the run, not on the pose: left out when two runs of one pose are compared.
RUN_COLUMNS = {"seconds", "cpu_seconds", "cycles", "restarted", "waits", "pps", "max_cycles", "printer"}


def expected(listing: str, pose) -> dict:
    """What the listing commands from power-up, and how the run must end."""
    model = listing_model.run_listing(tuple(pose), listing, [0] * 6)
    ref = kinematics.leg_lengths(np.asarray(pose, float))
    feasible = bool(kinematics.feasible_lengths(ref))
    counts = kinematics.leg_counts(ref)
    if model.message == listing_model.MESSAGE_DONE:
        # after the move every counter equals its register (all legs reach 0..320)
        close = feasible and all(abs(r - c) <= 1 for r, c in zip(model.registers, counts))
        outcome = "reached" if close else "wrong_lengths"
    elif model.message == listing_model.MESSAGE_INFEASIBLE:
        outcome = "infeasible" if feasible else "unreachable"
    else:
        outcome = "fc_error"
    return {"registers": model.registers, "message": model.message, "outcome": outcome,
            "loads": " ".join(f"{k}:{v}" for k, v in model.loads), "feasible": feasible}


def registers(row) -> list:
    return [row[f"register{k}"] for k in range(6)]


def check_row(row, listing: str, pose) -> None:
    want = expected(listing, pose)
    assert row["program"] == listing
    assert registers(row) == want["registers"], (pose, listing)
    assert row["message"] == want["message"]
    assert row["outcome"] == want["outcome"]
    assert row["reference_feasible"] == want["feasible"]
    ref = kinematics.leg_lengths(np.asarray(pose, float))
    for k in range(6):
        assert row[f"reference{k}"] == pytest.approx(ref[k], abs=1e-12)
        assert row[f"diff{k}"] == pytest.approx(row[f"length{k}"] - ref[k], abs=1e-12)
    if want["message"] == listing_model.MESSAGE_DONE:
        assert [row[f"counter{k}"] for k in range(6)] == want["registers"]
        # the printed program's last POKE 40960,0 re-loads register 0 from PA: one more load
    assert row["loads"] == want["loads"]


def comparable(row) -> dict:
    return {k: v for k, v in row.items() if k not in RUN_COLUMNS}


# -- the X=0 grid through the command ----------------------------------------------------------------

@pytest.fixture(scope="module")
def x0_grid(tmp_path_factory):
    folder = tmp_path_factory.mktemp("x0")
    out = folder / "x0.csv"
    argv = ["sweep", "--plane", "x=0", "--step", "4", "--h=-4:4", "--v", "16:24", "--jobs", "2",
            "--out", str(out), "--no-progress"]
    status = main(argv)
    return status, out


def test_x0_grid_table(x0_grid):
    status, out = x0_grid
    assert status == 0
    rows = read_rows(out)
    assert list(rows[0]) == list(COLUMNS)
    grid = [(0.0, y, z, 0.0, 0.0, 0.0) for z in (16.0, 20.0, 24.0) for y in (-4.0, 0.0, 4.0)]
    keys = sorted((r["program"], r["typed"]) for r in rows)
    assert keys == sorted((listing, typed(p)) for listing in ("printed", "corrected") for p in grid)
    by_key = {(r["program"], r["typed"]): r for r in rows}
    for listing in ("printed", "corrected"):
        for pose in grid:
            row = by_key[listing, typed(pose)]
            assert (row["x0"], row["y0"], row["z0"]) == pose[:3]
            check_row(row, listing, pose)
    # the notes' observation on the genuine machine: printed listing at 0,0,20,0,0,0
    centre = by_key["printed", "0,0,20,0,0,0"]
    assert registers(centre) == [221, 221, 195, 195, 221, 0]
    assert centre["loads"] == "0:190 1:221 2:195 3:195 4:221 0:221"
    assert centre["outcome"] == "wrong_lengths"          # leg 6 (K = 5) never loaded, leg 1 re-loaded
    assert by_key["corrected", "0,0,20,0,0,0"]["outcome"] == "reached"
    outcomes = {r["outcome"] for r in rows}
    assert outcomes <= set(OUTCOMES) and {"reached", "wrong_lengths"} <= outcomes


def test_x0_grid_figure_and_parquet(x0_grid):
    from PIL import Image
    import pyarrow.parquet as pq

    status, out = x0_grid
    png = out.with_suffix(".png")
    with Image.open(png) as image:
        assert image.format == "PNG"
        assert image.size == figure_size_px(3, "z") == (1500, 440)
    table = pq.read_table(out.with_suffix(".parquet"))
    assert table.column_names == list(COLUMNS)
    assert table.num_rows == 18
    csv_rows = read_rows(out)
    assert table.column("register0").to_pylist() == [r["register0"] for r in csv_rows]
    assert table.column("length3").to_pylist() == [r["length3"] for r in csv_rows]


# -- batches, speed, failures --------------------------------------------------------------------

def test_rows_do_not_depend_on_the_batch_the_motor_speed_or_the_printer():
    """A pose after others, alone on a fresh machine, with slow motors and the printer on: the same row."""
    fc_pose = vertical_pose_for("printed", 0, 256)
    poses = [(0, 2, 23, 0, 0, 0), fc_pose, (1, -0.5, 21, 5, -4, 3), (0, 0, 22.6, 0, 0, 0)]
    batch = run_batch("printed", poses)
    assert [r["outcome"] for r in batch] == ["infeasible", "fc_error", "wrong_lengths", "wrong_lengths"]
    for row, pose in zip(batch, poses):
        check_row(row, "printed", pose)
    assert batch[2]["restarted"] is True                  # RUN typed again after the ?FC
    alone = run_batch("printed", poses[2:3])[0]
    assert comparable(alone) == comparable(batch[2])
    slow = run_batch("printed", [poses[0], poses[3]], SweepSettings(pps=400.0, printer=True))
    for fast_row, slow_row in zip((batch[0], batch[3]), slow):
        assert comparable(slow_row) == comparable(fast_row)
        assert (slow_row["pps"], slow_row["printer"], fast_row["printer"]) == (400.0, True, False)
    assert slow[1]["waits"] > 0 == batch[3]["waits"]       # only the WAIT lines change with speed
    assert slow[1]["cycles"] > batch[3]["cycles"] + 500_000


def test_corrected_listing_at_two_speeds():
    poses = [(0, 2, 23, 0, 0, 0), (1, -0.5, 21, 5, -4, 3)]
    fast = run_batch("corrected", poses)
    slow = run_batch("corrected", poses, SweepSettings(pps=400.0))
    for f, s, pose in zip(fast, slow, poses):
        check_row(f, "corrected", pose)
        assert f["outcome"] == "reached"
        assert [f[f"counter{k}"] for k in range(6)] == [f[f"reference_count{k}"] for k in range(6)]
        assert comparable(s) == comparable(f)


class CrashingSession(SweepSession):
    """A machine whose emulation fails at one pose (as a bug in a device model would)."""

    def sweep_pose(self, pose):
        if tuple(pose)[:3] == (0.0, 0.0, 21.0):
            raise ZeroDivisionError("a fault inside the emulator")
        return super().sweep_pose(pose)


def test_a_crash_and_a_cycle_limit_are_recorded_and_the_sweep_goes_on():
    poses = [(0.0, 0.0, 21.0, 0.0, 0.0, 0.0), (0.0, 0.0, 16.0, 0.0, 0.0, 0.0),
             (0.0, 0.0, 23.5, 0.0, 0.0, 0.0), (0.0, 0.0, 30.0, 0.0, 0.0, 0.0)]
    # 10 turns/s: the legs' 75 turns to Z0 = 16 take 7.5 M cycles, their 297 turns to Z0 = 23.5 take
    # 29.7 M: past the limit
    settings = SweepSettings(pps=10.0, max_cycles=20_000_000)
    rows = run_batch("corrected", poses, settings, session_factory=CrashingSession)
    assert [r["outcome"] for r in rows] == ["crashed", "reached", "cycle_limit", "unreachable"]
    assert rows[0]["error"].startswith("ZeroDivisionError: a fault inside the emulator at test_sweep.py:")
    assert rows[0]["register0"] == "" and rows[0]["message"] == ""
    assert rows[0]["reference0"] == kinematics.leg_lengths(np.array(poses[0]))[0]
    check_row(rows[1], "corrected", poses[1])
    limit = rows[2]
    assert limit["message"].startswith("(still running after")
    assert limit["cycles"] >= 20_000_000 and limit["waits"] > 10
    assert registers(limit) == expected("corrected", poses[2])["registers"]     # loaded, still moving
    assert rows[3]["message"] == listing_model.MESSAGE_INFEASIBLE
    # the pose after the cycle limit ran on a new machine: the same as alone
    assert comparable(rows[3]) == comparable(run_batch("corrected", poses[3:], settings)[0])


# -- Dask ---------------------------------------------------------------------------------------------

def test_dask_local_cluster_of_two_workers(tmp_path):
    poses = [(0, 0, 20, 0, 0, 0), (0, 2, 23, 0, 0, 0), (0, 0, 30, 0, 0, 0), (2, 1, 19, 10, 5, -5)]
    pose_file = tmp_path / "poses.txt"
    pose_file.write_text("".join(",".join(str(v) for v in p) + "\n" for p in poses))
    out = tmp_path / "dask.csv"
    status = main(["sweep", "--poses", str(pose_file), "--program", "printed", "--workers", "2",
                   "--batch", "2", "--out", str(out), "--no-progress", "--no-figure", "--no-parquet"])
    assert status == 0
    rows = {r["typed"]: r for r in read_rows(out)}
    assert sorted(rows) == sorted(typed(p) for p in poses)
    for pose in poses:
        check_row(rows[typed(pose)], "printed", pose)


# -- resume ---------------------------------------------------------------------------------------------

def test_an_interrupted_sweep_resumes_where_it_stopped(tmp_path):
    poses = [(0, 0, 17 + i, 0, 0, 0) for i in range(8)]
    pose_file = tmp_path / "poses.txt"
    pose_file.write_text("".join(",".join(str(v) for v in p) + "\n" for p in poses))
    out = tmp_path / "resume.csv"
    argv = [sys.executable, "-m", "cli", "sweep", "--poses", str(pose_file), "--program", "corrected",
            "--jobs", "1", "--batch", "1", "--out", str(out), "--no-progress", "--no-figure"]
    env = dict(os.environ, PYTHONPATH=str(REPO))
    proc = subprocess.Popen(argv, cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)
    deadline = time.time() + 120
    while time.time() < deadline and (not out.exists() or len(read_rows(out)) < 2):
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGINT)                     # Ctrl-C reaches the pool's processes too
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert b"run the same command to resume" in err
    before = read_rows(out)
    assert 2 <= len(before) < len(poses)
    # a torn last line (a write cut short) is dropped on resume
    with open(out, "a", encoding="utf-8") as f:
        f.write("corrected,0,0,99")
    done = subprocess.run(argv, cwd=tmp_path, env=env, capture_output=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert f"{len(before)} already in".encode() in done.stderr
    after = read_rows(out)
    assert after[:len(before)] == before                   # the rows already there were not run again
    assert sorted(r["typed"] for r in after) == sorted(typed(p) for p in poses)
    for row in after:
        check_row(row, "corrected", tuple(row[c] for c in ("x0", "y0", "z0", "alpha", "beta", "gamma")))
    again = subprocess.run(argv, cwd=tmp_path, env=env, capture_output=True, timeout=120)
    assert again.returncode == 0 and read_rows(out) == after
    assert f"{len(poses)} runs, {len(poses)} already in".encode() in again.stderr


def test_resuming_with_other_settings_is_refused(tmp_path, capsys):
    out = tmp_path / "t.csv"
    assert main(["sweep", "--poses", str(_pose_file(tmp_path)), "--program", "corrected", "--jobs", "1",
                 "--out", str(out), "--no-progress", "--no-figure", "--no-parquet"]) == 0
    capsys.readouterr()
    content = out.read_text()
    assert main(["sweep", "--poses", str(_pose_file(tmp_path)), "--program", "corrected", "--pps", "50",
                 "--out", str(out), "--no-progress", "--no-figure"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "was made with --pps 100000" in err[0]
    assert out.read_text() == content


def _pose_file(folder: Path) -> Path:
    path = folder / "one.txt"
    path.write_text("0,0,30,0,0,0\n")
    return path


# -- bad input ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("argv,message", [
    (["--plane", "w=3"], "bad plane 'w=3'"),
    (["--plane", "x=abc"], "is not a number"),
    (["--step", "0"], "bad step 0"),
    (["--step", "-1"], "bad step -1"),
    (["--step", "0.0001"], "at most 3 decimals"),
    (["--step", "0.01"], "more than 1,000,000"),
    (["--box=1:0,0:1,15:16"], "X wants finite MIN <= MAX"),
    (["--box", "1:2"], "bad box"),
    (["--plane", "x=0", "--random", "5"], "choose one of --plane, --random, --poses"),
    (["--random", "5", "--h=-1:1"], "--h and --v shape a plane grid only"),
    (["--seed", "3"], "--seed goes with --random"),
    (["--orientation", "1,2"], "bad orientation"),
    (["--poses", "MISSING/poses.txt"], "cannot read the pose file"),
    (["--poses", "BAD"], "BAD:2: Y0: not a number"),
    (["--poses", "EMPTY"], "no poses in the file"),
    (["--out", "MISSING/t.csv"], "no folder"),
    (["--out", "NOT_A_TABLE"], "is not a sweep table"),
    (["--out", "."], "is a folder"),
    (["--png", "MISSING/f.png"], "no folder"),
    (["--pps", "0"], "--pps must be positive"),
    (["--scheduler", "localhost:8786"], "wants an address like tcp://HOST:PORT"),
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "not with --workers"),
])
def test_bad_input_is_one_line_and_exit_2_before_anything_runs(tmp_path, capsys, monkeypatch, argv, message):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "BAD").write_text("0,0,20,0,0,0\n1,x,2,3,4,5\n")
    (tmp_path / "EMPTY").write_text("# nothing\n\n")
    (tmp_path / "NOT_A_TABLE").write_text("a,b,c\n1,2,3\n")
    before = sorted(p.name for p in tmp_path.iterdir())
    status = main(["sweep", *argv, "--no-progress"] if "--out" in argv else
                  ["sweep", *argv, "--out", "t.csv", "--no-progress"])
    err = capsys.readouterr().err
    assert status == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], err
    assert sorted(p.name for p in tmp_path.iterdir()) == before          # no table, no figure


def test_bad_option_values_from_argparse_are_one_line(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["sweep", "--random", "0"])
    assert stop.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "must be positive" in err[0]
