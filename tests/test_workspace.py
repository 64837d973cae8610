"""Range-of-motion sections against section 6-2's statements and a plain loop."""
import json

import numpy as np
import pytest
from rigs import run_subcommand

from thesis import workspace as ws


@pytest.fixture(scope="module")
def thesis_sections():
    return {plane: ws.section(plane) for plane in ws.THESIS_PLANES}


def count(section):
    return int(section.feasible.sum())


def test_default_grids():
    s = ws.section("x=0", h=(-16, 16, 2), v=(11, 28, 0.5))
    assert (s.h_axis, s.v_axis) == ("y", "z")
    assert ws.grid_axis(*ws.HORIZONTAL).tolist() == [-16 + 0.25 * i for i in range(129)]
    assert ws.grid_axis(*ws.VERTICAL_Z)[[0, -1]].tolist() == [11, 28]


def test_x0_is_symmetric_about_the_vertical_axis(thesis_sections):
    s = thesis_sections["x=0"]
    assert count(s) > 0
    assert np.array_equal(s.feasible, s.feasible[:, ::-1])


def test_x5_is_smaller_than_x0_with_the_same_symmetry(thesis_sections):
    x0, x5 = thesis_sections["x=0"], thesis_sections["x=5"]
    assert 0 < count(x5) < count(x0)
    assert np.array_equal(x5.feasible, x5.feasible[:, ::-1])


def top_row(section):
    return max(i for i, row in enumerate(section.feasible) if row.any())


def test_umbrella_shape_narrow_top_wide_below(thesis_sections):
    for plane in ("x=0", "x=5", "y=0", "y=5"):
        s = thesis_sections[plane]
        widths = s.feasible.sum(axis=1)
        top = top_row(s)
        widest = int(np.argmax(widths))
        assert widest < top and widths[top] < widths[widest] / 4


@pytest.mark.parametrize("plane,below", [("y=0", 15.0), ("y=5", 14.0)])
def test_x_z_sections_are_not_symmetric_low_down(thesis_sections, plane, below):
    s = thesis_sections[plane]
    low_rows = s.v < below
    assert not np.array_equal(s.feasible[low_rows], s.feasible[low_rows][:, ::-1])


@pytest.mark.parametrize("plane", ["z=16", "z=13.5"])
def test_x_y_sections_are_symmetric_about_the_x_axis(thesis_sections, plane):
    s = thesis_sections[plane]
    assert count(s) > 0
    assert np.array_equal(s.feasible, s.feasible[::-1, :])


def test_z13_5_centre_feasible_inside_a_large_infeasible_area(thesis_sections):
    s = thesis_sections["z=13.5"]
    hh, vv = np.meshgrid(s.h, s.v)
    centre = (hh == 0) & (vv == 0)
    assert s.feasible[centre].all()
    ring = (np.hypot(hh, vv) > 0.5) & (np.hypot(hh, vv) < 5)
    assert not s.feasible[ring].any()
    # z=16 is filled in the same place
    assert thesis_sections["z=16"].feasible[ring].all()


@pytest.mark.parametrize("plane", ["x=0", "y=5", "z=13.5"])
def test_vectorised_equals_the_plain_loop_on_a_coarse_grid(plane):
    h = (-15, 15, 2.5)
    v = (11, 27, 2) if not plane.startswith("z") else (-15, 15, 2.5)
    s = ws.section(plane, h, v)
    axis, value = ws.parse_plane(plane)
    for i, vertical in enumerate(s.v):
        for j, horizontal in enumerate(s.h):
            point = {axis: value, s.h_axis: horizontal, s.v_axis: vertical}
            assert s.feasible[i, j] == ws.feasible_reference(point["x"], point["y"], point["z"])


def test_angle_set_and_leg_limit_options_change_the_region():
    h, v = (-16, 16, 1), (11, 28, 1)
    full = ws.section("y=0", h, v)
    level = ws.section("y=0", h, v, angles_deg=(0,))
    wider = ws.section("y=0", h, v, low=14.5, high=26.5)
    assert count(level) < count(full) and not (level.feasible & ~full.feasible).any()
    assert count(wider) > count(full) and not (full.feasible & ~wider.feasible).any()


def test_parse_errors():
    for bad in ("w=1", "x", "x=abc", "z=inf"):
        with pytest.raises(ValueError):
            ws.parse_plane(bad)
    for bad in ("1:2", "2:1:1", "0:1:0", "a:b:c"):
        with pytest.raises(ValueError):
            ws.parse_range(bad)


def run_command(argv, capsys):
    return run_subcommand("workspace", argv, capsys)


def test_command_text_json_and_errors(capsys):
    code, out, _ = run_command(["--plane", "z=13.5", "--h=-4:4:1", "--v=-4:4:1"], capsys)
    lines = out.splitlines()
    assert code == 0 and lines[0].startswith("Z=13.5") and len(lines) == 1 + 9 + 2     # title, rows, ruler
    assert lines[-1].split() == ["-4", "0", "4", "X"]
    assert lines[5] == "   0.00 |    +"                     # only the centre, in the middle row
    code, out, _ = run_command(["--plane", "x=0", "--h=-16:16:4", "--json"], capsys)
    data = json.loads(out)
    assert code == 0 and data["h"] == [-16 + 4 * i for i in range(9)] and len(data["v"]) == 35
    assert len(data["feasible"]) == 35 and len(data["feasible"][0]) == 9
    code, out, _ = run_command(["--all", "--json", "--h=-16:16:8", "--v=12:24:6"], capsys)
    assert [d["plane"] for d in json.loads(out)] == ["X=0", "X=5", "Y=0", "Y=5", "Z=16", "Z=13.5"]
    for argv in (["--plane", "x"], ["--h", "3:1:1"], ["--angles", "a"], ["--min-length", "30"]):
        code, out, err = run_command(argv, capsys)
        assert code == 2 and out == "" and len(err.strip().splitlines()) == 1


def test_command_png(tmp_path, capsys):
    path = tmp_path / "sections.png"
    code, _, _ = run_command(["--all", "--h=-16:16:2", "--v=11:28:2", "--png", str(path)], capsys)
    assert code == 0 and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_command_png_without_matplotlib_says_how_to_install(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(__import__("sys").modules, "matplotlib", None)     # import fails
    code, out, err = run_command(["--png", str(tmp_path / "x.png")], capsys)
    assert code == 2 and "pip install matplotlib" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x.png").exists()
