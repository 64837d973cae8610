"""A model of what happens to a tape's sound between the AIM and a WAV file, for the tests:
the recorder's frequency response (AC coupling, treble loss), a speed error, a DC offset,
inverted polarity, hiss, the sample rate and the sample size, one or two channels.
Everything is seeded: the same arguments give the same samples."""
from __future__ import annotations

import numpy as np

from aim65.devices import tape_audio, tape_format

US = 1_000_000


def file_transitions(name: str, data: bytes, encoding: str = "aim", gap_us: float = 300_000.0):
    """A T file's blocks one after the other, gap_us of silence between them."""
    return tape_format.tape_edges(tape_format.file_streams(name, data), encoding, gap_us)


def _filter(x: np.ndarray, rate: int, low_pass_hz: float | None, high_pass_hz: float | None) -> np.ndarray:
    """One-pole low-pass and high-pass, applied in the frequency domain."""
    if low_pass_hz is None and high_pass_hz is None:
        return x
    n = len(x)
    f = np.fft.rfftfreq(n, 1 / rate)
    response = np.ones_like(f, dtype=complex)
    if low_pass_hz:
        response /= 1 + 1j * f / low_pass_hz
    if high_pass_hz:
        response *= (1j * f / high_pass_hz) / (1 + 1j * f / high_pass_hz)
    return np.fft.irfft(np.fft.rfft(x) * response, n)


def recording(transitions, rate: int = 44_100, speed: float = 1.0, noise: float = 0.0,
              offset: float = 0.0, invert: bool = False, low_pass_hz: float | None = 6_000,
              high_pass_hz: float | None = 80, hum: float = 0.0, seed: int = 1,
              lead_us: float = 200_000.0) -> np.ndarray:
    """Float samples of the tape as a recorder plays it: `speed` > 1 plays fast; `noise` is
    the hiss's RMS and `hum` a 50 Hz amplitude, both relative to the signal's peak; `offset`
    a DC offset in the same units."""
    scaled = [(t / speed, level) for t, level in transitions]
    x = tape_audio.transitions_to_samples(scaled, rate, lead_us=lead_us, amplitude=1.0)
    x = _filter(x, rate, low_pass_hz, high_pass_hz)
    x /= max(1e-9, np.abs(x).max())
    rng = np.random.default_rng(seed)
    t = np.arange(len(x)) / rate
    x = x + noise * rng.standard_normal(len(x)) + offset + hum * np.sin(2 * np.pi * 50 * t)
    if invert:
        x = -x
    return x * (0.9 / max(1e-9, np.abs(x).max()))


def wav_file(path, samples: np.ndarray, rate: int, bits: int = 16, channels: int = 1,
             other_channel: str = "same") -> None:
    """Write samples as a WAV; with two channels the second is the same, inverted, or silent."""
    if channels == 1 or other_channel == "same":
        tape_audio.write_wav(path, samples, rate, bits, channels)
        return
    second = -samples if other_channel == "inverted" else np.zeros_like(samples)
    both = np.stack([samples, second], axis=1).reshape(-1)
    import struct
    x = np.clip(both, -1, 1)
    data = (np.round(x * 127 + 128).astype(np.uint8) if bits == 8
            else np.round(x * 32767).astype("<i2")).tobytes()
    align = 2 * bits // 8
    header = (b"RIFF" + struct.pack("<I", 36 + len(data)) + b"WAVE" + b"fmt "
              + struct.pack("<IHHIIHH", 16, 1, 2, rate, rate * align, align, bits)
              + b"data" + struct.pack("<I", len(data)))
    with open(path, "wb") as f:
        f.write(header + data)
