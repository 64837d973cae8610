"""KIM-1 format tapes through WAV files, read by the monitor's L command under the distortions of a
real recording: the tape a few per cent fast or slow, every edge moved at random (jitter), hiss
added, 8- and 16-bit samples at several rates; and T files (the AIM tones) under the same.

Each case: the file's edges (from tape_format, or what the monitor's own D wrote), each edge moved
by a seeded Gaussian, the sound of the tape played at `speed` with noise (tests/tape_channel.py),
written to a WAV, played into unit 1 as a recorder would; L loads it; the bytes in memory are
checked. The cases keep a margin: at $5A the reader was also seen to take jitter alone of 15 us
RMS, speed errors of -8 to +8 per cent, hiss alone of 0.2, but not jitter 8 with hiss 0.15, nor
11025 Hz with jitter 5 and hiss 0.1; $5B (its bursts are a third as long) takes less."""
import numpy as np
import pytest
from tape_channel import recording, wav_file

from aim65.config import MachineConfig, TapeFile
from aim65.devices import tape_audio, tape_format as tf
from aim65.frontend.scripted import run_monitor_keys
from basic.session import machine_with_basic

TSPEED = 0xA408
DATA = bytes((i * 37 + 11) & 0xFF for i in range(40))
AT = 0x0340


def jittered(edges, jitter_us: float, seed: int):
    """Every edge moved by a Gaussian of jitter_us (RMS), seeded; the order kept."""
    rng = np.random.default_rng(seed)
    times = np.array([t for t, _ in edges], dtype=float) + rng.normal(0.0, jitter_us, len(edges))
    return [(float(t), level) for t, (_, level) in zip(np.maximum.accumulate(times), edges)]


def wav_of(path, edges, rate, bits, speed, jitter_us, noise, seed):
    samples = recording(jittered(edges, jitter_us, seed), rate=rate, speed=speed, noise=noise,
                        seed=seed)
    wav_file(path, samples, rate, bits=bits)
    return path


def load(path, keys, tspeed):
    """Boot with the WAV in unit 1 (PLAY), set TSPEED, run the keys: (machine, stop reason)."""
    m = machine_with_basic(MachineConfig(tapes=(TapeFile(1, str(path), "play"),)))
    assert m.boot_monitor() == "keywait"
    m.poke(TSPEED, tspeed)                   # after the reset, which sets it to $C7
    return m, run_monitor_keys(m, keys)


def memory(m, start, n):
    return bytes(m.peek(start + i) for i in range(n))


KIM_CASES = [
    # encoding, TSPEED, rate, bits, speed, jitter (us RMS), noise (RMS / peak), seed
    ("kim", 0x5A, 44_100, 16, 1.03, 5, 0.1, 1),
    ("kim", 0x5A, 22_050, 8, 0.97, 5, 0.1, 2),
    ("kim", 0x5A, 48_000, 16, 0.97, 5, 0.1, 3),
    ("kim", 0x5A, 44_100, 8, 1.03, 12, 0.0, 4),
    ("kim", 0x5A, 44_100, 16, 0.97, 0, 0.15, 5),
    ("kim3", 0x5B, 44_100, 16, 1.03, 3, 0.05, 6),
    ("kim3", 0x5B, 22_050, 8, 0.97, 3, 0.05, 7),
]


@pytest.mark.parametrize("encoding, tspeed, rate, bits, speed, jitter, noise, seed", KIM_CASES)
def test_a_distorted_kim_file_loads(tmp_path, encoding, tspeed, rate, bits, speed, jitter, noise, seed):
    edges = tf.tape_edges([tf.kim_stream(0x01, AT, DATA)], encoding, start_us=1000)
    path = wav_of(tmp_path / "kim.wav", edges, rate, bits, speed, jitter, noise, seed)
    m, reason = load(path, "LK01\n1 ", tspeed)
    assert reason == "keywait"
    assert memory(m, AT, len(DATA)) == DATA
    assert m.transcript.endswith("<L>IN=K F=01 T=1\n\n\n<")


def test_the_monitors_own_kim_dump_loads_after_distortion(tmp_path):
    recorded = tmp_path / "dump.wav"
    m = machine_with_basic(MachineConfig(tapes=(TapeFile(1, str(recorded), "record"),)))
    assert m.boot_monitor() == "keywait"
    m.poke(TSPEED, 0x5A)
    for i, b in enumerate(DATA):
        m.poke(AT + i, b)
    assert run_monitor_keys(m, f"D{AT:04X} {AT + len(DATA):04X}\nK01\n1 ") == "keywait"
    m.close()
    edges = tape_audio.wav_transitions(recorded)
    path = wav_of(tmp_path / "played.wav", edges, 22_050, 8, 1.03, 5, 0.1, 8)
    m, reason = load(path, "LK01\n1 ", 0x5A)
    assert reason == "keywait"
    assert memory(m, AT, len(DATA)) == DATA


AIM_CASES = [
    # TSPEED, rate, bits, speed, jitter, noise, seed
    (0xC7, 22_050, 8, 0.97, 5, 0.1, 9),
    (0xC7, 44_100, 16, 1.03, 5, 0.1, 10),
    (0xC7, 48_000, 16, 1.03, 12, 0.0, 11),
]


@pytest.mark.parametrize("tspeed, rate, bits, speed, jitter, noise, seed", AIM_CASES)
def test_a_distorted_t_file_in_aim_tones_loads(tmp_path, tspeed, rate, bits, speed, jitter, noise, seed):
    stream = tf.object_stream([(AT, DATA)])          # what D writes to T: two records
    edges = tf.tape_edges(tf.file_streams("AB", stream), "aim", 300_000, start_us=1000)
    path = wav_of(tmp_path / "t.wav", edges, rate, bits, speed, jitter, noise, seed)
    m, reason = load(path, "LTAB\n1 ", tspeed)
    assert reason == "keywait"
    assert memory(m, AT, len(DATA)) == DATA
    assert m.transcript.endswith("<L>IN=T F=AB T=1\n00 SRCH F=AB    BLK= 00 LOAD\n\n<")
