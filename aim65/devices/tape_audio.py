"""Cassette audio: a tape's PB7 transitions <-> the samples of a WAV file.

A tape here is what `cassette.Tape` holds: (position in us, PB7 level) pairs, each
level holding until the next pair. The AIM writes a square wave; what a reader
needs back is the time of every edge, since the data are in the half-cycle
lengths (`tape_format`).

Writing (`transitions_to_samples`, `write_wav`): the square wave at +-AMPLITUDE, each
sample the average of the wave over its interval (so an edge between two samples
lands between them in proportion, and a rate such as 44.1 kHz keeps edge times to a
fraction of a sample); a level held longer than HOLD_US (the motor stopped, the
tape not yet written) fades to silence, as on a tape.

Reading (`read_wav`, `samples_to_transitions`): what a real recording throws at a
reader, and what this decoder does about it:
- 8, 16, 24 or 32-bit integer or 32/64-bit float samples, any rate: all become
  floats in -1..1, times are kept in microseconds;
- stereo: the two channels are added if they carry the same signal, subtracted if
  one is inverted, else the louder one is taken;
- a DC offset or slow drift (hum): the local centre of the wave, a moving average
  over CENTRE_MS (20 ms also cancels 50 Hz hum), is taken away;
- inverted polarity: nothing to do, the readers time half-cycles edge to edge;
- noise: a hysteresis slicer switches only when the signal passes +-HYSTERESIS of
  its local amplitude (the largest excursion within ENVELOPE_MS), never below
  FLOOR of the loudest part of the file (so quiet hiss in the gaps stays silence);
  the edge is then placed at the zero crossing just before, interpolated between
  the two samples around it;
- speed error: the times are kept as they are; the AIM's reader (and
  `tape_format.decode`) classify half-cycles with thresholds half way between the
  short and the long ones, so a few per cent do not matter.
"""
from __future__ import annotations

import struct
from pathlib import Path

import numpy as np

US = 1_000_000
AMPLITUDE = 0.5
HOLD_US = 2_000
RAMP_US = 20_000
DEFAULT_RATE = 44_100
DEFAULT_BITS = 16
WINDOW_US = 1_200
LOW_PASS_HZ = 7_000
MIN_RATE = 40_000            # slower files are interpolated up to this before slicing
HYSTERESIS = 0.3
FLOOR = 0.05

PCM, FLOAT, EXTENSIBLE = 1, 3, 0xFFFE


class WavError(ValueError):
    """A file that is not a WAV this module can read: the message is one line."""


# ---------------------------------------------------------------- transitions -> samples

def half_cycles_to_transitions(lengths, start: float = 0.0, level: int = 0) -> list[tuple[float, int]]:
    """Edges for consecutive half-cycle lengths (us): the first edge at `start` to `level`,
    each length later the other level (one more edge ends the last half-cycle)."""
    out, t = [(start, level)], start
    for length in lengths:
        t += length
        level ^= 1
        out.append((t, level))
    return out


def transitions_to_samples(transitions, rate: int = DEFAULT_RATE, lead_us: float = 0.0,
                           tail_us: float = 500_000.0, amplitude: float = AMPLITUDE) -> np.ndarray:
    """The tape as float samples in -1..1: silence for lead_us, the square wave, silence for tail_us.

    Before the first edge the tape is at level 1 (a blank tape plays 1). Within
    HOLD_US of an edge the wave is at full level; further away it fades to
    silence over RAMP_US (and back before the next edge), as an AC-coupled
    recording of a held level does, so a pause makes no edge of its own."""
    times = np.array([t for t, _ in transitions], dtype=float) + lead_us
    end = (times[-1] if len(times) else lead_us) + tail_us
    n = int(np.ceil(end * rate / US))
    if not len(times):
        return np.zeros(n)
    levels = np.array([1.0 if lv else -1.0 for _, lv in transitions])
    # the square wave, each sample its average over the sample's interval (F = its integral)
    points = np.concatenate([[0.0], times, [max(end, times[-1])]])
    values = np.concatenate([[-levels[0]], levels])          # on [points[i], points[i+1])
    integral = np.concatenate([[0.0], np.cumsum(values * np.diff(points))])
    bounds = (np.arange(n + 1) - 0.5) * (US / rate)           # sample k is the wave at k / rate
    wave = np.diff(np.interp(bounds, points, integral)) * (rate / US)
    # the fade: by the distance from each sample to its nearest edge
    middle = np.arange(n) * (US / rate)
    k = np.searchsorted(times, middle)
    before = np.where(k > 0, middle - times[np.maximum(k - 1, 0)], np.inf)
    after = np.where(k < len(times), times[np.minimum(k, len(times) - 1)] - middle, np.inf)
    gain = np.clip(1.0 - (np.minimum(before, after) - HOLD_US) / RAMP_US, 0.0, 1.0)
    return wave * gain * amplitude


def write_wav(path, samples: np.ndarray, rate: int = DEFAULT_RATE, bits: int = DEFAULT_BITS,
              channels: int = 1) -> None:
    """PCM WAV: 8-bit (unsigned) or 16-bit, the same signal on every channel."""
    x = np.clip(np.asarray(samples, dtype=float), -1.0, 1.0)
    if bits == 8:
        data = np.round(x * 127 + 128).astype(np.uint8)
    elif bits == 16:
        data = np.round(x * 32767).astype("<i2")
    else:
        raise ValueError(f"WAV samples of 8 or 16 bits, not {bits}")
    if channels > 1:
        data = np.repeat(data, channels)
    raw = data.tobytes()
    align = channels * bits // 8
    header = (b"RIFF" + struct.pack("<I", 36 + len(raw)) + b"WAVE"
              + b"fmt " + struct.pack("<IHHIIHH", 16, PCM, channels, rate, rate * align, align, bits)
              + b"data" + struct.pack("<I", len(raw)))
    Path(path).write_bytes(header + raw + (b"\0" if len(raw) & 1 else b""))


def write_tape_wav(path, transitions, rate: int = DEFAULT_RATE, bits: int = DEFAULT_BITS,
                   channels: int = 1, lead_us: float = 500_000.0) -> float:
    """A tape's transitions as a WAV file; returns its length in seconds."""
    samples = transitions_to_samples(transitions, rate, lead_us=lead_us)
    write_wav(path, samples, rate, bits, channels)
    return len(samples) / rate


# ---------------------------------------------------------------- WAV files -> samples

def wav_info(path) -> tuple[int, int, int, int, int, int]:
    """(format, channels, rate, bits, data offset, data length) of a WAV file; WavError if it is not one."""
    try:
        with open(path, "rb") as f:
            head = f.read(12)
            if len(head) < 12 or head[:4] != b"RIFF" or head[8:12] != b"WAVE":
                raise WavError("not a WAV file (no RIFF/WAVE header)")
            size = Path(path).stat().st_size
            fmt = None
            while True:
                chunk = f.read(8)
                if len(chunk) < 8:
                    raise WavError("no audio data in the WAV file")
                name, length = chunk[:4], struct.unpack("<I", chunk[4:])[0]
                if name == b"fmt ":
                    body = f.read(length)
                    if len(body) < 16:
                        raise WavError("a WAV format chunk too short")
                    tag, channels, rate, _, _, bits = struct.unpack("<HHIIHH", body[:16])
                    if tag == EXTENSIBLE and len(body) >= 26:
                        tag = struct.unpack("<H", body[24:26])[0]
                    fmt = (tag, channels, rate, bits)
                elif name == b"data":
                    if fmt is None:
                        raise WavError("WAV data before its format chunk")
                    offset = f.tell()
                    length = min(length, size - offset)
                    return (*fmt, offset, length)
                else:
                    f.seek(length + (length & 1), 1)
                if name == b"fmt " and length & 1:
                    f.seek(1, 1)
    except OSError as exc:
        raise WavError(f"cannot read it: {exc.strerror}") from None


def read_wav(path) -> tuple[int, np.ndarray]:
    """(rate, samples as floats in -1..1, shape (frames, channels))."""
    tag, channels, rate, bits, offset, length = wav_info(path)
    if channels < 1 or rate < 1000:
        raise WavError(f"{channels} channels at {rate} Hz is not audio this reader takes")
    kinds = {(PCM, 8): ("u1", 128, 128), (PCM, 16): ("<i2", 0, 32768), (PCM, 32): ("<i4", 0, 2 ** 31),
             (FLOAT, 32): ("<f4", 0, 1), (FLOAT, 64): ("<f8", 0, 1)}
    with open(path, "rb") as f:
        f.seek(offset)
        raw = f.read(length)
    if (tag, bits) == (PCM, 24):
        usable = len(raw) - len(raw) % 3
        b = np.frombuffer(raw[:usable], dtype=np.uint8).reshape(-1, 3).astype(np.int32)
        values = ((b[:, 0] | b[:, 1] << 8 | b[:, 2] << 16) ^ 0x800000) - 0x800000
        x = values / float(2 ** 23)
    elif (tag, bits) in kinds:
        dtype, zero, scale = kinds[(tag, bits)]
        size = np.dtype(dtype).itemsize
        x = (np.frombuffer(raw[:len(raw) - len(raw) % size], dtype=dtype).astype(float) - zero) / scale
    else:
        raise WavError(f"WAV format {tag} with {bits}-bit samples is not supported "
                       "(PCM 8/16/24/32 bits or float 32/64)")
    frames = len(x) // channels
    return rate, x[:frames * channels].reshape(frames, channels)


def mono(samples: np.ndarray) -> np.ndarray:
    """One signal from the channels: their sum if they agree, difference if one is inverted,
    else the louder channel."""
    if samples.ndim == 1 or samples.shape[1] == 1:
        return samples.reshape(-1)
    a, b = samples[:, 0] - samples[:, 0].mean(), samples[:, 1] - samples[:, 1].mean()
    sa, sb = a.std(), b.std()
    if sa == 0 or sb == 0:
        return samples[:, 0] if sa >= sb else samples[:, 1]
    corr = float(np.mean(a * b) / (sa * sb))
    if corr > 0.5:
        return (samples[:, 0] + samples[:, 1]) / 2
    if corr < -0.5:
        return (samples[:, 0] - samples[:, 1]) / 2
    return samples[:, 0] if sa >= sb else samples[:, 1]


# ---------------------------------------------------------------- samples -> transitions

def band_limit(x: np.ndarray, rate: int, cutoff_hz: float = None, up: int = 1) -> np.ndarray:
    """A zero-phase low-pass (Gaussian response, -3 dB at cutoff_hz) and, with up > 1, the
    band-limited interpolation to up x the rate; in overlapping pieces of 64 Ki samples."""
    cutoff_hz = cutoff_hz or LOW_PASS_HZ
    piece, overlap = 1 << 16, 1024
    sigma = cutoff_hz / np.sqrt(2 * np.log(2))
    out = np.empty(len(x) * up)
    for start in range(0, len(x), piece):
        a, b = max(0, start - overlap), min(len(x), start + piece + overlap)
        n = b - a
        spectrum = np.fft.rfft(x[a:b]) * np.exp(-0.5 * (np.fft.rfftfreq(n, 1 / rate) / sigma) ** 2)
        y = np.fft.irfft(spectrum, n * up) * up
        take = min(piece, len(x) - start)
        out[start * up:(start + take) * up] = y[(start - a) * up:(start - a + take) * up]
    return out


def _moving_average(x: np.ndarray, width: int) -> np.ndarray:
    width = max(1, min(width, len(x)))
    c = np.concatenate([[0.0], np.cumsum(np.pad(x, (width // 2, width - 1 - width // 2), mode="edge"))])
    return (c[width:] - c[:-width]) / width


def _running(x: np.ndarray, width: int, reduce) -> np.ndarray:
    """reduce (np.maximum or np.minimum) of x over about `width` samples around each sample:
    block extremes of width/4, widened by two blocks each way."""
    block = max(1, width // 4)
    n = len(x)
    fill = -np.inf if reduce is np.maximum else np.inf
    padded = np.concatenate([x, np.full((-n) % block, fill)])
    peaks = reduce.reduce(padded.reshape(-1, block), axis=1)
    wide = peaks.copy()
    for shift in (1, 2):
        wide[shift:] = reduce(wide[shift:], peaks[:-shift])
        wide[:-shift] = reduce(wide[:-shift], peaks[shift:])
    return np.repeat(wide, block)[:n]


def samples_to_transitions(samples: np.ndarray, rate: int) -> list[tuple[float, int]]:
    """The edges a comparator with hysteresis finds in the audio: [(time in us, level)]."""
    x = mono(np.asarray(samples, dtype=float))
    if len(x) < 3:
        return []
    up = max(1, int(np.ceil(MIN_RATE / rate)))
    x = band_limit(x, rate, LOW_PASS_HZ, up)
    rate *= up
    width = max(4, int(rate * WINDOW_US / US))
    high, low = _running(x, width, np.maximum), _running(x, width, np.minimum)
    s = x - _moving_average((high + low) / 2, 4 * width)    # the wave about its local middle
    swing = (high - low) / 2                                # and its local amplitude
    loud = float(np.percentile(swing, 99.5))
    if loud <= 0:
        return []
    h = np.maximum(HYSTERESIS * swing, FLOOR * loud)
    up, down = s > h, s < -h
    events = np.flatnonzero(up | down)
    if not len(events):
        return []
    kind = up[events]
    keep = np.concatenate([[True], kind[1:] != kind[:-1]])
    switches, levels = events[keep], kind[keep]
    # each switch's edge: the last zero crossing of s before it
    positive = s > 0
    crossings = np.flatnonzero(positive[1:] != positive[:-1]) + 1       # s changes sign between j-1, j
    idx = np.searchsorted(crossings, switches, side="right") - 1
    j = np.where(idx >= 0, crossings[np.maximum(idx, 0)], switches)
    j = np.maximum(j, 1)
    a, b = s[j - 1], s[j]
    frac = np.where(a != b, a / np.where(a != b, a - b, 1.0), 0.0)
    times = (j - 1 + np.clip(frac, 0.0, 1.0)) * (US / rate)
    return [(float(t), int(lv)) for t, lv in zip(times, levels)]


def wav_transitions(path) -> list[tuple[float, int]]:
    """The edges of a WAV file, in us from its start."""
    rate, samples = read_wav(path)
    return samples_to_transitions(samples, rate)
