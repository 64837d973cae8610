"""The `aim65` command line: subcommands, options, exit statuses, the report, --load."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from basic import loader
from cli.main import main

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture
def empty_rom(tmp_path):
    """A BASIC image of zeros: these tests must not depend on our interpreter's progress."""
    path = tmp_path / "empty.rom"
    path.write_bytes(bytes(0x2000))
    return str(path)


@pytest.fixture
def keys(tmp_path):
    def make(text: str) -> str:
        path = tmp_path / "case.keys"
        path.write_bytes(text.encode("latin-1"))
        return str(path)
    return make


def run_main(capsysbinary, argv):
    status = main(argv)
    out, err = capsysbinary.readouterr()
    return status, out.decode("latin-1"), err.decode("latin-1")


def test_monitor_boots_and_exits_at_the_key_wait(capsysbinary, empty_rom, keys):
    status, out, err = run_main(capsysbinary, ["monitor", "--basic-rom", empty_rom, "--keys", keys("")])
    assert status == 0
    assert "ROCKWELL AIM 65" in out
    assert "\r" not in out


def test_report_has_the_machine_and_the_robot(capsysbinary, tmp_path, empty_rom, keys):
    report = tmp_path / "r.json"
    status, _, _ = run_main(capsysbinary, ["monitor", "--basic-rom", empty_rom, "--keys", keys(""),
                                           "--report", str(report)])
    assert status == 0
    data = json.loads(report.read_text())
    assert data["cycles"] > 0
    assert set(data["cpu"]) == {"pc", "a", "x", "y", "sp", "p"}
    assert data["via"]["name"] == "user VIA"
    robot_keys = set(data) - {"cycles", "cpu", "via", "stop_reason", "display", "printer"}
    assert robot_keys                                  # the robot's report, at top level

    status, _, _ = run_main(capsysbinary, ["monitor", "--basic-rom", empty_rom, "--keys", keys(""),
                                           "--no-robot", "--report", str(report)])
    assert set(json.loads(report.read_text())) == {"cycles", "cpu", "via", "stop_reason", "display",
                                                   "printer"}


def test_basic_starts_from_a_fresh_transcript(capsysbinary, empty_rom, keys):
    # with an empty ROM the cold start is a BRK: the monitor shows the registers
    status, out, _ = run_main(capsysbinary, ["basic", "--basic-rom", empty_rom, "--keys", keys("")])
    assert status == 0
    assert "ROCKWELL" not in out
    assert out


def test_cycle_limit_is_exit_1_with_a_message(capsysbinary, empty_rom, keys):
    status, _, err = run_main(capsysbinary, ["monitor", "--basic-rom", empty_rom, "--keys", keys(""),
                                             "--max-cycles", "1000"])
    assert status == 1
    assert "--max-cycles" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("argv", [
    ["basic", "--ram", "0"], ["basic", "--ram", "41"], ["basic", "--ram", "lots"],
    ["basic", "--frobnicate"], ["monitor", "--max-cycles", "-5"], ["nosuchcommand"], [],
])
def test_bad_options_are_one_line_and_exit_2(capsysbinary, argv):
    with pytest.raises(SystemExit) as exc:
        status = main(argv)
        raise SystemExit(status)
    assert exc.value.code == 2
    err = capsysbinary.readouterr().err.decode()
    assert len(err.strip().splitlines()) == 1


def test_bad_rom_files_are_one_line_and_exit_2(capsysbinary, tmp_path, keys):
    short = tmp_path / "short.rom"
    short.write_bytes(bytes(4096))
    for rom in (str(short), str(tmp_path / "missing.rom")):
        status, out, err = run_main(capsysbinary, ["basic", "--basic-rom", rom, "--keys", keys("")])
        assert status == 2
        assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_python_dash_m_and_stdin_keys(empty_rom):
    proc = subprocess.run([sys.executable, "-m", "cli", "monitor", "--no-robot", "--basic-rom", empty_rom,
                           "--keys", "-"], input=b"", capture_output=True, timeout=60, cwd=REPO)
    assert proc.returncode == 0, proc.stderr
    assert b"ROCKWELL AIM 65" in proc.stdout


def test_load_program_sets_the_genuine_pointers():
    from rigs import KEY_ECHO, assemble_monitor

    from aim65.config import MachineConfig
    from aim65.machine import Machine
    m = Machine(MachineConfig().with_rom('Z23+Z22', assemble_monitor(KEY_ECHO)))
    m.poke(0x73, 0x12)
    m.poke(0x74, 0x02)                                   # TXTTAB = $0212
    end = loader.load_program(m, "20 X=2\n10 PRINT X\n")
    # link, line number, crunched text, 00 per line, in line order; then a 00 00 link
    first = [0x1A, 0x02, 10, 0, 0x97, ord(" "), ord("X"), 0]
    second = [0x22, 0x02, 20, 0, ord("X"), 0xAC, ord("2"), 0]
    image = first + second + [0, 0]
    assert [m.peek(0x0212 + i) for i in range(len(image))] == image
    assert end == 0x0212 + len(image)
    for ptr in (0x75, 0x77, 0x79):
        assert m.peek(ptr) | m.peek(ptr + 1) << 8 == end


def test_load_rejects_what_basic_would(capsysbinary, tmp_path, empty_rom, keys):
    with pytest.raises(loader.LoadError):
        loader.check_program("70000 PRINT\n")
    prog = tmp_path / "bad.bas"
    prog.write_text("PRINT 1\n")
    status, _, err = run_main(capsysbinary, ["basic", "--basic-rom", empty_rom, "--keys", keys(""),
                                             "--load", str(prog)])
    assert status == 2 and len(err.strip().splitlines()) == 1


class PtySession:
    """aim65 run interactively on a pseudo-terminal."""

    def __init__(self, argv):
        import os
        import pty
        self.os = os
        self.pid, self.fd = pty.fork()
        if self.pid == 0:                               # the child: the interactive aim65
            os.chdir(REPO)
            os.execv(sys.executable, [sys.executable, "-m", "cli", *argv])
        self.out = b""

    def read_until(self, marker, timeout=60.0):
        """Wait for marker in the output, the terminal's escape sequences (the status row) left out."""
        import select
        import time

        from pty_rig import ANSI
        end = time.time() + timeout
        while marker not in ANSI.sub(b"", self.out) and time.time() < end:
            if select.select([self.fd], [], [], 0.05)[0]:
                try:
                    self.out += self.os.read(self.fd, 4096)
                except OSError:
                    break
        return marker in ANSI.sub(b"", self.out)

    def send(self, data: bytes):
        self.os.write(self.fd, data)

    def finish(self) -> int:
        """Ctrl-C, then the exit status."""
        self.send(b"\x03")
        self.read_until(b"never", timeout=3.0)
        _, status = self.os.waitpid(self.pid, 0)
        self.os.close(self.fd)
        return self.os.waitstatus_to_exitcode(status)


def test_interactive_monitor_on_a_pty(empty_rom):
    session = PtySession(["monitor", "--basic-rom", empty_rom])
    try:
        assert session.read_until(b"ROCKWELL AIM 65")
        assert session.read_until(b"<")
        session.send(b"m")                               # lowercase typed as a capital
        assert session.read_until(b"M")
    finally:
        status = session.finish()
    assert status == 0                                   # Ctrl-C: a clean exit


def test_interactive_break_key_stops_a_running_program():
    session = PtySession(["basic", "--no-robot"])
    try:
        assert session.read_until(b"MEMORY SIZE?")
        session.send(b"\r")
        assert session.read_until(b"WIDTH?")
        session.send(b"\r")
        assert session.read_until(b"V1.1")
        session.send(b"10 GOTO 10\rRUN\r")
        assert session.read_until(b"RUN\r\n")
        session.send(b"[")                               # F1, pressed at once
        assert session.read_until(b"BREAK IN  10")
    finally:
        status = session.finish()
    assert status == 0


def test_load_then_list_and_run_with_our_basic(capsysbinary, tmp_path, keys):
    prog = tmp_path / "squares.bas"
    prog.write_text("10 FOR I=1 TO 3\n20 PRINT I*I;\n30 NEXT\n")
    status, out, err = run_main(capsysbinary, ["basic", "--no-robot", "--load", str(prog),
                                               "--keys", keys("\n\nLIST\nRUN\n")])
    assert status == 0, err
    assert "LIST\n\n 10 FOR I=1 TO 3\n 20 PRINT I*I;\n 30 NEXT\nRUN\n 1  4  9 \n" in out


def test_report_after_basic_pokes_the_user_via(capsysbinary, tmp_path, keys):
    report = tmp_path / "r.json"
    status, out, err = run_main(capsysbinary, ["basic", "--keys", keys("\n\nPOKE 40963,255:POKE 40961,85\n"),
                                               "--report", str(report)])
    assert status == 0, err
    data = json.loads(report.read_text())
    assert data["via"]["DDRA"] == 255 and data["via"]["ORA"] == 85
    assert data["stop_reason"] == "keywait"


def test_interactive_load_after_the_dialogue(tmp_path):
    prog = tmp_path / "hello.bas"
    prog.write_text('10 PRINT "HELLO"\n')
    session = PtySession(["basic", "--no-robot", "--load", str(prog)])
    try:
        assert session.read_until(b"MEMORY SIZE?")
        session.send(b"\r")
        assert session.read_until(b"WIDTH?")
        session.send(b"\r")
        assert session.read_until(b"program loaded")
        session.send(b"RUN\r")
        assert session.read_until(b"HELLO\r\n"), session.out.decode("latin-1")[-800:]
    finally:
        status = session.finish()
    assert status == 0
