"""What `aim65 thesis` tells a person: the reached pose against the commanded one, replies read
whole (?? and ?EXTRA IGNORED), the printed listing's notice and defects, --max-cycles from
power-up, output files checked before the run, Ctrl-C while the legs move."""
from __future__ import annotations

import io
import json

import numpy as np
import pytest

from peripherals import kinematics
from thesis.reached import reached_pose, tilted_form, tilted_matrix
from thesis.session import ThesisRun

FAST = 20_000.0            # turns per second: a move of the legs takes a few ms of emulated time


def thesis_cli(argv, capsys):
    """`aim65 thesis *argv` in this process -> (exit status, stdout, stderr)."""
    from cli.main import main
    code = main(["thesis", *argv])
    out, err = capsys.readouterr()
    return code, out, err


# -- the reached pose ----------------------------------------------------------------

def test_near_b0_the_reached_pose_keeps_the_commanded_a_and_names_the_tilt():
    # all six legs at 21.5 in: the pose the corrected listing reaches for 0,0,20,0,0,0
    commanded = (0.0, 0.0, 20.0, 0.0, 0.0, 0.0)
    fk = kinematics.forward_kinematics([21.5] * 6, start=commanded)
    assert round(fk[3], 2) == 90.0 and round(fk[5], 2) == -90.0      # the exact z-x-z triple
    r = reached_pose(commanded, fk)
    lines = r.lines()
    assert lines[0] == ("pose reached: X0=0.000 Y0=0.000 Z0=19.997 in, A=0.00 B=0.00 G=0.00 deg, "
                        "tilted 0.02 deg about y'")
    assert "A=90.00 B=0.02 G=-90.00" in lines[1]
    assert lines[2] == "pose error: 0.003 in and 0.02 deg from the commanded pose"
    # what is shown, with the tilt, is the reached orientation exactly
    _, _, _, a, b, g = r.shown
    exact = kinematics.euler_matrix(*np.radians(fk[3:]))
    assert np.allclose(tilted_matrix(a, b, g, r.tilt_deg), exact, atol=1e-12)


def test_away_from_b0_the_exact_triple_nearest_the_commanded_is_shown():
    commanded = (1.0, 0.0, 21.0, 5.0, 5.0, 0.0)
    lengths = [21.8125, 22.5625, 22.4375, 22.65625, 22.8125, 22.375]
    fk = kinematics.forward_kinematics(lengths, start=commanded)
    r = reached_pose(commanded, fk)
    assert not r.singular and r.tilt_deg == 0.0
    assert r.lines()[0] == "pose reached: X0=1.012 Y0=0.008 Z0=20.979 in, A=4.22 B=5.04 G=0.93 deg"
    distance, angle = kinematics.pose_difference(commanded, fk)
    assert (r.distance_in, r.angle_deg) == (distance, angle)


def test_tilted_form_is_the_z_x_z_triple_when_there_is_no_tilt():
    pose = (0, 0, 20, 30.0, 12.0, -40.0)
    beta, gamma, tilt = tilted_form(pose, 30.0)
    assert (round(beta, 9), round(gamma, 9), round(tilt, 9)) == (12.0, -40.0, 0.0)


# -- replies, as BASIC reads them ---------------------------------------------------------

@pytest.fixture(scope="module")
def corrected():
    run = ThesisRun("corrected", pps=FAST)
    run.start()
    yield run
    run.machine.close()


def test_a_reply_in_two_lines_gives_one_outcome_with_the_pose_the_program_read(corrected):
    assert corrected.reply("1,2") is None                       # BASIC asks ?? for the rest
    assert corrected.machine.transcript.endswith("\n?? ")
    outcome = corrected.reply("21,0,0,0")
    assert outcome.pose == (1.0, 2.0, 21.0, 0.0, 0.0, 0.0)
    assert outcome.message == "MOVEMENT COMPLETE"
    assert outcome.output.startswith("1,2\n?? 21,0,0,0\n")
    ref = [int(c) for c in kinematics.leg_counts(kinematics.leg_lengths(np.array(outcome.pose)))]
    assert outcome.report["counters"] == ref


def test_extra_values_are_ignored_and_the_move_is_reported(corrected):
    outcome = corrected.reply("0,0,20,0,0,0,7")
    assert "?EXTRA IGNORED" in outcome.output
    assert outcome.pose == (0.0, 0.0, 20.0, 0.0, 0.0, 0.0)
    assert outcome.report["counters"] == [192] * 6


def test_a_reply_basic_throws_away_gives_no_outcome(corrected):
    assert corrected.reply("1,2") is None
    assert corrected.reply("X") is None                         # ?REDO FROM START: INPUT again
    assert corrected.running and corrected.machine.transcript.endswith("SYSTEM?? ")
    assert corrected.reply("0,0,21,0,0,0").pose == (0.0, 0.0, 21.0, 0.0, 0.0, 0.0)


def test_interactive_partial_reply_and_extra_values_show_the_same_table(monkeypatch):
    """The person's loop: `1,2` then `20,0,0,0` at ??, then a pose with a seventh value."""
    from cli import thesis as cli_thesis
    typed = iter(["1,2", "20,0,0,0", "0,0,20,0,0,0,0"])
    prompts = []

    def person(prompt=""):
        prompts.append(prompt)
        try:
            return next(typed)
        except StopIteration:
            raise EOFError from None
    monkeypatch.setattr("builtins.input", person)
    run = ThesisRun("corrected", pps=FAST)
    out = io.StringIO()
    first = run.start()
    status = cli_thesis._interactive(None, run, first, "", [], 0, out)
    run.machine.close()
    text = out.getvalue()
    assert status == 0
    assert prompts == ["PLATFORM COORDINATE SYSTEM?? ", "?? ", "PLATFORM COORDINATE SYSTEM?? ",
                       "PLATFORM COORDINATE SYSTEM?? "]
    assert text.count(" K leg  register  counter") == 2           # one table per reply read whole
    assert text.count("WAIT") <= 4 and "?EXTRA IGNORED" in text
    first_table = text.split(" K leg")[1]
    ref = kinematics.leg_counts(kinematics.leg_lengths(np.array([1, 2, 20, 0, 0, 0.0])))
    assert f" 0 Fc  {ref[0]:>8}  {ref[0]:>7}" in first_table     # the pose 1,2,20,0,0,0, in two lines


def test_interrupt_while_the_legs_move_shows_where_they_are(monkeypatch):
    from cli import thesis as cli_thesis
    typed = iter(["0,0,22,0,0,0"])
    monkeypatch.setattr("builtins.input", lambda prompt="": next(typed))
    calls = []

    def live(machine, robot, out):          # the person presses Ctrl-C while the legs move
        calls.append(machine.cycles)
        if any(m != "stop" for m in robot.report()["motors"]):
            raise KeyboardInterrupt
    monkeypatch.setattr(cli_thesis, "_live", live)
    run = ThesisRun("corrected", pps=4.0)
    out = io.StringIO()
    outcomes = []
    status = cli_thesis._interactive(None, run, run.start(), "", outcomes, 0, out)
    run.machine.close()
    assert status == 130
    text = out.getvalue()
    assert "(interrupted)" in text and " K leg  register" in text
    (outcome,) = outcomes
    assert outcome.stopped == "interrupted" and outcome.pose == (0.0, 0.0, 22.0, 0.0, 0.0, 0.0)
    assert "legs moving" not in text and any(m != "stop" for m in outcome.report["motors"])


# -- the command ------------------------------------------------------------------------

def test_printed_listing_says_what_it_is_explains_wait_and_why_no_pose(capsys, tmp_path):
    report = tmp_path / "r.json"
    code, out, err = thesis_cli(["--pose", "0,0,20,0,0,0", "--pps", "400", "--report", str(report)], capsys)
    assert code == 0, err
    lines = out.splitlines()
    assert lines[0].startswith("note: this is Appendix A as printed, with its known defects")
    assert "thesis/programs/appendix_a.md" in lines[0] and "--program corrected" in lines[1]
    assert "WAIT   (x2: lines 940-960 print WAIT while they poll PB4 for movement complete)" in lines
    assert ("pose reached: none (no pose has these lengths: legs 0 (Fc) and 5 (Ad) differ by 6.906 in, "
            "more than their joints allow)") in lines
    why = out.split("why (listing as printed): ", 1)[1].splitlines()
    assert why[0] == "Ad (leg 5) never loaded: line 910 stops at K = 4 (defect 3)"
    assert why[1].strip() == "Fc (leg 0) reloaded with 221 (meant 190) by line 930's POKE 40960,0 (defect 5)"
    data = json.loads(report.read_text())
    assert data["poses"][0]["reached"] is None and len(data["poses"][0]["why_not_reached"]) == 3


def test_corrected_listing_has_no_notice_and_reports_the_error(capsys):
    code, out, _ = thesis_cli(["--program", "corrected", "--pose", "0,0,20,0,0,0", "--pps", str(FAST)],
                              capsys)
    assert code == 0
    assert not out.startswith("note:") and "why" not in out
    assert "pose error: 0.003 in and 0.02 deg from the commanded pose" in out
    assert "A=0.00 B=0.00 G=0.00 deg, tilted 0.02 deg about y'" in out


def test_max_cycles_during_the_boot_is_a_notice_not_a_table(capsys):
    code, out, err = thesis_cli(["--pose", "0,0,20,0,0,0", "--max-cycles", "1000000"], capsys)
    assert code == 1
    assert "register" not in out
    assert err.startswith("aim65: stopped by --max-cycles 1000000 (cycles from power-up) before the program "
                          "reached its first prompt")


def test_max_cycles_counts_from_power_up_and_stops_the_move(capsys, tmp_path):
    report = tmp_path / "r.json"
    # booting and RUN take about 3 M cycles; the legs then need 6 s (4 turns/s) for this pose
    code, out, err = thesis_cli(["--program", "corrected", "--pose", "0,0,20,0,0,0",
                                 "--max-cycles", "5000000", "--report", str(report)], capsys)
    assert code == 1
    assert "(cycles from power-up) while the program handled the pose 0,0,20,0,0,0" in err
    assert " K leg" not in out and "PLATFORM COORDINATE SYSTEM?? 0,0,20,0,0,0" in out
    data = json.loads(report.read_text())
    assert 5_000_000 <= data["cycles"] < 5_000_008          # the instruction under way ends
    assert data["poses"][0]["stopped"] == "max-cycles"


def test_max_cycles_in_keys_mode_counts_from_power_up(capsys, tmp_path):
    keys = tmp_path / "k.txt"
    keys.write_text("0,0,20,0,0,0\n")
    code, out, err = thesis_cli(["--keys", str(keys), "--max-cycles", "5000000"], capsys)
    assert code == 1 and "stopped by --max-cycles 5000000 (cycles from power-up)" in err
    assert "PLATFORM COORDINATE SYSTEM?? 0,0,20,0,0,0" in out


@pytest.mark.parametrize("option", ["--png", "--report", "--trace-io", "--animate", "--printer",
                                    "--printer-png"])
def test_an_output_file_that_cannot_be_written_stops_before_the_run(option, capsys, tmp_path):
    path = tmp_path / "missing" / ("out.gif" if option == "--animate" else "out")
    code, out, err = thesis_cli(["--pose", "0,0,20,0,0,0", option, str(path)], capsys)
    assert code == 2 and out == ""
    assert err == f"aim65: error: {option} {path}: the folder missing does not exist\n"


def test_an_animation_is_a_gif_or_an_mp4(capsys, tmp_path, monkeypatch):
    code, out, err = thesis_cli(["--pose", "0,0,20,0,0,0", "--animate", str(tmp_path / "a.avi")], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1 and ".gif" in err
    monkeypatch.setitem(__import__("sys").modules, "imageio", None)     # imageio not installed
    code, out, err = thesis_cli(["--pose", "0,0,20,0,0,0", "--animate", str(tmp_path / "a.mp4")], capsys)
    assert code == 2 and out == "" and "pip install 'aim65-robot[video]'" in err


def test_basic_and_monitor_check_the_tape_picture_path_first(capsys, tmp_path):
    from cli.main import main
    for command in ("basic", "monitor"):
        path = tmp_path / "nowhere" / "tape.png"
        assert main([command, "--keys", "/dev/null", "--printer-png", str(path)]) == 2
        out, err = capsys.readouterr()
        assert out == "" and err == f"aim65: error: --printer-png {path}: the folder nowhere does not exist\n"


def test_pictures_need_poses_not_a_keys_file(capsys, tmp_path):
    keys = tmp_path / "k.txt"
    keys.write_text("0,0,20,0,0,0\n")
    code, out, err = thesis_cli(["--keys", str(keys), "--png", str(tmp_path / "p.png")], capsys)
    assert code == 2 and out == "" and "not a --keys file" in err and err.count("\n") == 1


def test_workspace_checks_its_picture_path_first(capsys, tmp_path):
    from cli.main import main
    path = tmp_path / "missing" / "x0.png"
    assert main(["workspace", "--plane", "x=0", "--png", str(path)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err == f"aim65 workspace: --png {path}: the folder missing does not exist\n"
