"""The tape format (aim65/devices/tape_format.py) and the tape sound (tape_audio.py) without the
machine: files -> half-cycles -> WAV -> edges -> files, through what real recordings do to the
sound (tests/tape_channel.py): noise, a DC offset and hum, inverted polarity, a speed error,
treble loss, 8 or 16 bits, mono or stereo, sample rates from 11025 to 96000 Hz."""
import struct

import numpy as np
import pytest
from tape_channel import file_transitions, recording, wav_file

from aim65.devices import tape_audio, tape_format as tf

DATA = bytes((i * 37 + 11) & 0xFF for i in range(150))      # two blocks of object records
STREAM = tf.object_stream([(0x0300, DATA)])


def decoded_files(samples, rate):
    items = tf.decode(tape_audio.samples_to_transitions(samples, rate))
    return [item for item in items if isinstance(item, tf.TapeFile)]


def loads_back(samples, rate, name="AB   "):
    files = decoded_files(samples, rate)
    if len(files) != 1 or files[0].name != name or not files[0].ok:
        return False
    records, count = tf.parse_objects(files[0].data)
    return tf.memory_image(records) == (0x0300, DATA) and count == len(records) + 1


@pytest.fixture(scope="module")
def edges():
    return {tones: file_transitions("AB", STREAM, tones) for tones in tf.ENCODINGS}


# ---------------------------------------------------------------- the format

def test_bits_are_the_monitors_half_cycles():
    assert tf.bit_half_cycles(1) == [210, 210, 210, 210]
    assert tf.bit_half_cycles(0) == [210, 418, 418, 418]
    assert tf.bit_half_cycles(1, "kim") == [130] * 18 + [204] * 24
    assert tf.bit_half_cycles(0, "kim3") == [130] * 12 + [204] * 4
    # least significant bit first: $01 is a 1 then seven 0s
    assert tf.byte_half_cycles(b"\x01") == [210] * 4 + [210, 418, 418, 418] * 7


def test_a_file_in_blocks():
    blocks = tf.file_blocks("ab", bytes(range(100)))
    assert [b[0] for b in blocks] == [0, 1]
    assert blocks[0][1:6] == b"AB   " and blocks[0][6:] == bytes(range(74))
    assert blocks[1][1:27] == bytes(range(74, 100)) and blocks[1][27:] == bytes(53)
    stream = tf.block_stream(blocks[1])
    assert stream[:33] == b"\x16" * 32 + b"#" and len(stream) == 32 + 1 + 83
    total = sum(blocks[1])
    assert stream[33 + 80:] == bytes([total & 0xFF, total >> 8, 0])


def test_object_stream_is_what_d_writes_to_tape():
    stream = tf.object_stream([(0x0300, bytes([0x11, 0x22]))])
    assert stream == bytes([13, 0x3B, 2, 0x03, 0x00, 0x11, 0x22, 0x00, 0x38, 13,
                            0x3B, 0, 0, 2, 0, 2, 13])
    records, count = tf.parse_objects(stream)
    assert [(r.address, r.data, r.ok) for r in records] == [(0x0300, b"\x11\x22", True)] and count == 2
    assert tf.records_text(records) == ";0203001122\x30\x30\x33\x38\n;0000020002\n"
    assert tf.parse_records_text(tf.records_text(records)) == [(0x0300, b"\x11\x22")]
    with pytest.raises(ValueError, match="checksum"):
        tf.parse_records_text(";02030011220039\n")


def test_kim_stream_as_dumpki_writes_it():
    stream = tf.kim_stream(0x01, 0x0300, bytes([0xAB, 0x05]))
    assert stream == b"\x16" * 32 + b"*" + b"01" + b"0003" + b"AB05" + b"/" + b"B3" + b"00" + b"\x04\x04"
    assert tf.kim_id("F01") == 0x01 and tf.kim_id("PROG") == 0x00 and tf.kim_id("AB") == 0xAB


def test_text_as_save_writes_it_and_back():
    stream = tf.text_stream('10 PRINT "HI"\n20 GOTO 10\n')
    assert stream == b'10 PRINT "HI"\r20 GOTO 10\r\r\n\r\n\x1a'
    assert tf.text_lines(b' \r 10 A=1\r\n 20 END\r\r\n\r\n\x1a\x00\x00') == [" 10 A=1", " 20 END"]


def test_decoding_edges_finds_files_blocks_and_kim_files():
    kim = tf.kim_stream(0x42, 0x0400, bytes(range(8)))
    edges = tf.tape_edges(tf.file_streams("AB", STREAM), "aim", gap_us=100_000)
    edges += tf.tape_edges([kim], "kim", start_us=edges[-1][0] + 100_000)
    items = tf.decode(edges)
    assert [type(i).__name__ for i in items] == ["TapeFile", "KimFile"]
    assert items[0].ok and [b.number for b in items[0].blocks] == [0, 1, 2][:len(items[0].blocks)]
    kim = items[1]
    assert (kim.file_id, kim.address, kim.data, kim.ok) == (0x42, 0x0400, bytes(range(8)), True)


def test_a_damaged_block_and_a_missing_block_are_reported():
    streams = tf.file_streams("AB", bytes(300))
    assert len(streams) == 4
    bad = bytearray(streams[1])
    bad[40] ^= 0x01                          # one bit of block 1's data
    edges = tf.tape_edges([streams[0], bytes(bad), streams[3]], gap_us=50_000)
    (item,) = tf.decode(edges)
    assert not item.ok
    assert item.errors == ["block 01: checksum error", "block 03 where 02 was expected"]


# ---------------------------------------------------------------- sound

def test_written_wav_edges_come_back_within_a_fraction_of_a_sample(tmp_path, edges):
    path = tmp_path / "t.wav"
    seconds = tape_audio.write_tape_wav(path, edges["kim"], lead_us=500_000)
    assert path.read_bytes()[:4] == b"RIFF"
    assert seconds == pytest.approx(edges["kim"][-1][0] / 1e6 + 1.0, abs=0.01)
    times = np.array([t for t, _ in tape_audio.wav_transitions(path)])
    truth = np.array([t for t, _ in edges["kim"]]) + 500_000
    k = np.clip(np.searchsorted(times, truth), 1, len(times) - 1)
    error = np.minimum(np.abs(times[k] - truth), np.abs(times[k - 1] - truth))
    sample = 1e6 / 44_100
    blocks = len(tf.file_blocks("AB", STREAM))
    assert np.percentile(error, 99.9) < 0.1 * sample
    assert np.count_nonzero(error > 0.5 * sample) <= 6 * blocks     # the first and last edges of a block
    assert loads_back(tape_audio.read_wav(path)[1], 44_100)


@pytest.mark.parametrize("tones", tf.ENCODINGS)
def test_clean_recordings_of_each_encoding(edges, tones):
    assert loads_back(recording(edges[tones]), 44_100)


@pytest.mark.parametrize("tones, noise", [("aim", 0.2), ("kim", 0.1), ("kim3", 0.1)])
def test_noise(edges, tones, noise):
    # white noise over the whole band, RMS relative to the signal's peak (0.2: about 14 dB)
    assert loads_back(recording(edges[tones], noise=noise, seed=3), 44_100)


def test_too_much_noise_is_not_a_silent_load(edges):
    files = decoded_files(recording(edges["aim"], noise=0.6, seed=3), 44_100)
    assert not any(f.ok and f.data.startswith(STREAM) for f in files)


@pytest.mark.parametrize("tones", tf.ENCODINGS)
def test_dc_offset_hum_and_inverted_polarity(edges, tones):
    assert loads_back(recording(edges[tones], offset=0.5, hum=0.3, invert=True), 44_100)


@pytest.mark.parametrize("tones, speed", [("aim", 0.85), ("aim", 1.2), ("kim", 0.9), ("kim", 1.1),
                                          ("kim3", 0.95), ("kim3", 1.05)])
def test_speed_error(edges, tones, speed):
    assert loads_back(recording(edges[tones], speed=speed), 44_100)


@pytest.mark.parametrize("low_pass_hz", [2_000, 4_000])
def test_treble_loss(edges, low_pass_hz):
    assert loads_back(recording(edges["kim"], low_pass_hz=low_pass_hz), 44_100)


@pytest.mark.parametrize("rate", [11_025, 22_050, 48_000, 96_000])
def test_sample_rates(edges, rate):
    assert loads_back(recording(edges["kim"], rate=rate), rate)


def test_aim_tones_even_at_8000_hz(edges):
    assert loads_back(recording(edges["aim"], rate=8_000), 8_000)


@pytest.mark.parametrize("bits, channels, other", [(8, 1, "same"), (16, 2, "same"), (8, 2, "inverted"),
                                                   (16, 2, "silent")])
def test_wav_sample_sizes_and_channels(tmp_path, edges, bits, channels, other):
    path = tmp_path / "t.wav"
    wav_file(path, recording(edges["aim"], rate=22_050, noise=0.05), 22_050, bits, channels, other)
    rate, samples = tape_audio.read_wav(path)
    assert (rate, samples.shape[1]) == (22_050, channels)
    assert loads_back(samples, rate)


def test_24_bit_and_float_wavs(tmp_path, edges):
    x = recording(edges["aim"], rate=22_050)
    for tag, bits, data in ((1, 24, b"".join(struct.pack("<i", int(v * 8_000_000))[:3] for v in x)),
                            (3, 32, x.astype("<f4").tobytes())):
        path = tmp_path / f"t{bits}.wav"
        path.write_bytes(b"RIFF" + struct.pack("<I", 36 + len(data)) + b"WAVE" + b"fmt "
                         + struct.pack("<IHHIIHH", 16, tag, 1, 22_050, 22_050 * bits // 8, bits // 8, bits)
                         + b"data" + struct.pack("<I", len(data)) + data)
        assert loads_back(tape_audio.read_wav(path)[1], 22_050)


def test_not_a_wav(tmp_path):
    path = tmp_path / "t.wav"
    path.write_bytes(b"hello")
    with pytest.raises(tape_audio.WavError, match="not a WAV file"):
        tape_audio.read_wav(path)
    with pytest.raises(tape_audio.WavError, match="cannot read"):
        tape_audio.read_wav(tmp_path / "missing.wav")
