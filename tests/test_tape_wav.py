"""WAV files on the cassette decks with our monitor and BASIC: memory -> D -> WAV -> L -> memory,
BASIC SAVE -> WAV -> LOAD -> LIST, a distorted recording made by `aim65 tape make` loading with
L, a KIM-1 file, a damaged block reported; and the tape tool and the --tape options on the
command line. Each emulated tape run takes some seconds: the cases are few."""
import subprocess
import sys

import numpy as np
import pytest
from conftest import REPO
from tape_channel import recording, wav_file

from aim65.config import MachineConfig, TapeFile
from aim65.devices import tape_audio, tape_format as tf
from aim65.frontend.scripted import boot, monitor_sections, run_keys, run_monitor_keys
from basic.session import machine_with_basic
from cli.main import main

DATA = [(i * 7 + 3) & 0xFF for i in range(100)]
TSPEED = 0xA408


def machine(*tapes, **options):
    # py65 stepped: these runs do not depend on the translating engine (the same machine, checked
    # by tests/test_engine_equivalence.py)
    options.setdefault("engine", "step")
    return machine_with_basic(MachineConfig(tapes=tuple(tapes), **options))


def display_stream(m, reason):
    return monitor_sections(m, reason).split("\n=== printer ===")[0]


def dump_to_wav(path, name="AB", unit=1):
    m = machine(TapeFile(unit, str(path), "record"))
    for i, b in enumerate(DATA):
        m.poke(0x0300 + i, b)
    reason = run_monitor_keys(m, f"D0300 {0x0300 + len(DATA) - 1:04X}\nT{name}\n{unit} N")
    assert reason == "keywait"
    m.close()
    return m


def load_from_wav(path, keys="LTAB\n1 ", **options):
    m = machine(TapeFile(1, str(path), "play"), **options)
    reason = run_monitor_keys(m, keys)
    return m, reason


@pytest.fixture(scope="module")
def dumped(tmp_path_factory):
    path = tmp_path_factory.mktemp("tape") / "dump.wav"
    dump_to_wav(path)
    return path


def test_dump_records_a_wav_that_loads_back(dumped):
    rate, samples = tape_audio.read_wav(dumped)
    assert (rate, samples.shape[1]) == (44_100, 1)
    m, reason = load_from_wav(dumped)
    assert reason == "keywait"
    assert [m.peek(0x0300 + i) for i in range(len(DATA))] == DATA
    assert display_stream(m, reason).endswith("<L>IN=T F=AB T=1\n00 SRCH F=AB    BLK= 00 LOAD01\n\n<")


def test_the_tool_reads_what_the_firmware_wrote(dumped, capsys):
    assert main(["tape", "list", str(dumped)]) == 0
    out = capsys.readouterr().out
    assert 'T file "AB   "  2 blocks (aim tones)  object: 5 records, 0300-0363  ok' in out
    assert main(["tape", "extract", str(dumped), "AB"]) == 0
    records = capsys.readouterr().out
    assert records.splitlines()[0] == ";180300" + bytes(DATA[:24]).hex().upper() + \
        f"{(24 + 3 + sum(DATA[:24])) & 0xFFFF:04X}"
    assert tf.parse_records_text(records) == [(0x0300 + k, bytes(DATA[k:k + 24])) for k in range(0, 100, 24)]


def test_a_distorted_recording_made_by_the_tool_loads(tmp_path):
    obj = tmp_path / "prog.obj"
    obj.write_text(tf.records_text([tf.Record(0x0300 + k, bytes(DATA[k:k + 24]), True)
                                    for k in range(0, 100, 24)]))
    made = tmp_path / "made.wav"
    assert main(["tape", "make", str(made), "--name", "AB", "--object", str(obj), "--gap", "0.5"]) == 0
    edges = tape_audio.wav_transitions(made)
    # 4 % fast, noise, a DC offset, inverted, 8 bits, stereo with the channels inverted, 22.05 kHz
    samples = recording(edges, rate=22_050, speed=1.04, noise=0.05, offset=0.3, invert=True, seed=5)
    played = tmp_path / "played.wav"
    wav_file(played, samples, 22_050, bits=8, channels=2, other_channel="inverted")
    m, reason = load_from_wav(played)
    assert reason == "keywait"
    assert [m.peek(0x0300 + i) for i in range(len(DATA))] == DATA


def test_a_damaged_block_is_an_error_not_a_silent_load(tmp_path):
    image = tmp_path / "mem.bin"
    image.write_bytes(bytes(DATA * 2))
    made = tmp_path / "made.wav"
    assert main(["tape", "make", str(made), "--name", "AB", "--memory", str(image), "--at", "0300",
                 "--gap", "0.5"]) == 0
    rate, samples = tape_audio.read_wav(made)
    x = samples[:, 0].copy()
    (item,) = tf.decode(tape_audio.samples_to_transitions(x, rate))
    assert [b.number for b in item.blocks] == [0, 1, 2, 3]
    start = int((item.blocks[1].time / 1e6 + 0.2) * rate)   # some 20 bytes into block 1
    x[start:start + rate // 50] = 0.0                        # a 20 ms dropout
    damaged = tmp_path / "damaged.wav"
    tape_audio.write_wav(damaged, x, rate)
    m, reason = load_from_wav(damaged)
    assert display_stream(m, reason).endswith("LOAD01\n ERROR      \n<")
    assert [m.peek(0x0300 + i) for i in range(48)] == DATA[:48]       # block 0's records are in
    assert [m.peek(0x0300 + i) for i in range(len(DATA))] != DATA
    assert main(["tape", "list", str(damaged)]) == 1
    assert main(["tape", "extract", str(damaged), "AB"]) == 1


def test_kim_file_made_by_the_tool_loads_with_tspeed_5a(tmp_path, capsys):
    image = tmp_path / "mem.bin"
    image.write_bytes(bytes(DATA[:12]))
    made = tmp_path / "kim.wav"
    assert main(["tape", "make", str(made), "--name", "01", "--memory", str(image), "--at", "0340",
                 "--format", "K"]) == 0
    assert main(["tape", "list", str(made)]) == 0
    assert "K file ID 01  0340-034B (12 bytes, kim tones)  ok" in capsys.readouterr().out
    # the tool's WAV played into unit 1 and loaded by the monitor's KIM reader
    m = machine(TapeFile(1, str(made), "play"))
    assert m.boot_monitor() == "keywait"
    m.poke(TSPEED, 0x5A)                     # after the reset, which sets TSPEED to $C7
    assert run_monitor_keys(m, "LK01\n1 ") == "keywait"
    assert [m.peek(0x0340 + i) for i in range(12)] == DATA[:12]


def test_basic_save_wav_load_list(tmp_path):
    program = '10 PRINT "HELLO";\n20 FOR I=1 TO 3:PRINT I:NEXT\n30 END\n'
    path = tmp_path / "prog.wav"
    m = machine(TapeFile(1, str(path), "record"))
    m.set_stop_on_open_bus(True)
    boot(m, enter_basic=True)
    assert run_keys(m, "\n\n" + program + "LIST\nSAVE\nTPROG\n1 ") == "keywait"
    listed = m.transcript.split("LIST\n", 1)[1].split("SAVE")[0]
    m.close()
    m = machine(TapeFile(1, str(path), "play"))
    m.set_stop_on_open_bus(True)
    boot(m, enter_basic=True)
    assert run_keys(m, "\n\nLOAD\nTPROG\n1 LIST\n") == "keywait"
    assert m.transcript.split("LIST\n", 1)[1] == listed
    assert listed == '\n 10 PRINT "HELLO";\n 20 FOR I=1 TO 3:PRINT I:NEXT\n 30 END\n'
    # the tool gives the listing
    out = tmp_path / "prog.bas"
    assert main(["tape", "extract", str(path), "PROG", "-o", str(out)]) == 0
    assert out.read_text() == ' 10 PRINT "HELLO";\n 20 FOR I=1 TO 3:PRINT I:NEXT\n 30 END\n'


def test_extract_a_basic_program_from_a_memory_dump(tmp_path, capsys):
    from basic.loader import build_image
    image = build_image("10 A=1\n20 PRINT A\n")
    obj = tmp_path / "basic.obj"
    records = [tf.Record(image.txttab + k, bytes(image.data[k:k + 24]), True)
               for k in range(0, len(image.data), 24)]
    obj.write_text(tf.records_text(records))
    made = tmp_path / "mem.wav"
    assert main(["tape", "make", str(made), "--name", "MEM", "--object", str(obj), "--gap", "0"]) == 0
    capsys.readouterr()
    assert main(["tape", "extract", str(made), "MEM", "--as", "basic"]) == 0
    assert capsys.readouterr().out == "10 A=1\n20 PRINT A\n"


@pytest.mark.parametrize("argv, message", [
    (["--tape1", "play:missing.wav"], "--tape1 missing.wav: no such file to play"),
    (["--tape2", "notawav.txt"], "--tape2 notawav.txt: not a WAV file (no RIFF/WAVE header)"),
    (["--tape1", "record:nofolder/x.wav"], "--tape1 nofolder/x.wav: the folder nofolder does not exist"),
])
def test_tape_options_are_checked_before_the_run(tmp_path, argv, message):
    (tmp_path / "notawav.txt").write_text("hello")
    proc = subprocess.run([sys.executable, "-m", "cli", "monitor", "--no-robot", "--keys", "-", *argv],
                          input=b"", capture_output=True, timeout=60, cwd=tmp_path,
                          env={"PYTHONPATH": str(REPO), "PATH": ""})
    assert proc.returncode == 2
    assert proc.stderr.decode().strip() == f"aim65: error: {message}"


def test_make_refuses_a_kim_file_in_aim_tones(tmp_path, capsys):
    image = tmp_path / "mem.bin"
    image.write_bytes(b"\x01")
    assert main(["tape", "make", str(tmp_path / "x.wav"), "--memory", str(image), "--at", "zz"]) == 2
    assert main(["tape", "make", str(tmp_path / "x.wav"), "--memory", str(image), "--at", "0300",
                 "--format", "K", "--tones", "aim"]) == 2
    assert "needs KIM tones" in capsys.readouterr().err


def test_written_wav_sizes(tmp_path):
    made = tmp_path / "m.wav"
    image = tmp_path / "mem.bin"
    image.write_bytes(bytes(10))
    assert main(["tape", "make", str(made), "--memory", str(image), "--at", "0300", "--rate", "8000",
                 "--bits", "8"]) == 0
    rate, samples = tape_audio.read_wav(made)
    assert rate == 8000 and samples.shape[1] == 1 and np.abs(samples).max() <= 0.51
