"""`aim65 debug --commands FILE`: scripts of debugger commands, run in this process."""
from __future__ import annotations

from pathlib import Path

from cli.main import main
from thesis.listing_model import run_listing

REPO = Path(__file__).resolve().parents[1]
APPENDIX_A = REPO / "thesis" / "programs" / "appendix_a.bas"


def debug(tmp_path, capsys, commands: str, *options) -> tuple[int, list[str], str]:
    script = tmp_path / "commands.txt"
    script.write_text(commands)
    code = main(["debug", "--commands", str(script), *options])
    out, err = capsys.readouterr()
    return code, out.splitlines(), err


def test_type_backslash_n_in_a_commands_file_types_return(tmp_path, capsys):
    program = tmp_path / "p.bas"
    program.write_text("10 PRINT 6*7\n")
    code, lines, err = debug(tmp_path, capsys, "type RUN\\n\ncontinue\n", "--basic", "--load", str(program),
                             "--no-robot")
    assert (code, err) == (0, "")
    assert lines[1:] == ["(aim65) type RUN\\n", "typed 4 keys", "(aim65) continue", "| RUN", "|  42 ",
                         lines[-1]]
    assert lines[-1].startswith("[keywait] PC=$EC43 ")


def test_a_script_echoes_each_command_and_skips_comments(tmp_path, capsys):
    code, lines, err = debug(tmp_path, capsys, "# set A\nregisters A=41\n\nprint A == +65\n", "--no-robot")
    assert lines[1:] == ["(aim65) registers A=41", f"PC={lines[2][3:7]} A=41 X=00 Y=00 SP=FF P=34 ..-B.I..",
                         "(aim65) print A == +65", "$01 (1)"]


def test_bad_commands_in_a_script_give_one_line_each_and_the_script_goes_on(tmp_path, capsys):
    code, lines, err = debug(tmp_path, capsys, "until\nstep -1\nbreak\n", "--no-robot")
    assert code == 0 and "Traceback" not in err
    assert lines[1:] == ["(aim65) until",
                         "error: until needs an address: until ADDR (e.g. until E97A or until OUTPUT)",
                         "(aim65) step -1", "error: step must be 1 or more, not -1",
                         "(aim65) break", "no breakpoints, watches or catches"]


def test_a_missing_commands_file_is_one_line_and_status_2(tmp_path, capsys):
    code = main(["debug", "--commands", str(tmp_path / "nope.txt")])
    out, err = capsys.readouterr()
    assert code == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_appendix_a_bline_robot_events_and_legs(tmp_path, capsys):
    program = tmp_path / "a.bas"
    program.write_text(APPENDIX_A.read_text())
    counts = run_listing((0, 0, 20, 0, 0, 0), "printed").counts
    commands = ("bline 520 if K==1\n"
                "type RUN\\n0,0,20,0,0,0\\n\n"
                "continue\n"
                "print N(K)\n"
                "delete 1\n"
                "catch load if leg==1\n"
                "continue\n"
                "legs\n"
                "quit\n"
                "print A\n")
    code, lines, err = debug(tmp_path, capsys, commands, "--basic", "--load", str(program), "--pps", "500")
    assert (code, err) == (0, "")
    assert lines[lines.index("(aim65) print N(K)") + 1] == f"${counts[1] - 496:02X} ({counts[1] - 496})"
    event = [line for line in lines if line.startswith("[event]")]
    assert len(event) == 1 and f"#2 robot load leg=1 value={counts[1] - 496} at cycle " in event[0]
    legs = lines[lines.index("(aim65) legs") + 2:lines.index("(aim65) legs") + 8]
    assert [int(row.split()[1]) for row in legs][:2] == [counts[0] - 496, counts[1] - 496]
    assert lines[-1] == "(aim65) quit"                 # nothing runs after quit
