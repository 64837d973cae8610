"""`aim65 tape`: what a cassette recording (WAV) holds, files out of it, and WAVs to play into an AIM 65.

  aim65 tape list TAPE.wav [--blocks]
  aim65 tape extract TAPE.wav [NAME] [-o OUT] [--as records|image|text|basic]
  aim65 tape make OUT.wav --name NAME (--memory FILE --at ADDR | --object FILE | --bas FILE)

The format is `aim65/devices/tape_format.py` (docs/tape.md); the sound is
`aim65/devices/tape_audio.py`. Exit status: 0, 1 when the tape has damaged
blocks or the file asked for is not there, 2 for bad input.
"""
from __future__ import annotations

import sys
from pathlib import Path

from cli.options import UsageError, check_output_path

KINDS = ("records", "image", "text", "basic")
SPEED_HELP = ("the recording plays X times too fast (e.g. 1.25; default 1); the reader's thresholds "
              "already allow about 20 per cent")


def register(subparsers) -> None:
    p = subparsers.add_parser("tape", help="list, extract and make AIM 65 cassette recordings (WAV)",
                              description="AIM 65 cassette recordings: list what a WAV holds, extract a "
                                          "file, make a WAV from memory, an object file or a BASIC program.")
    sub = p.add_subparsers(dest="tape_command", metavar="ACTION")
    sub.required = True

    lst = sub.add_parser("list", help="the files and blocks on a tape")
    lst.add_argument("wav", metavar="TAPE.wav")
    lst.add_argument("--blocks", action="store_true", help="also every block: time, number, checksum")
    lst.add_argument("--speed", type=float, default=1.0, metavar="X", help=SPEED_HELP)
    lst.set_defaults(run=run_list)

    ext = sub.add_parser("extract", help="a file from a tape")
    ext.add_argument("wav", metavar="TAPE.wav")
    ext.add_argument("name", nargs="?", metavar="NAME",
                     help="the file's name (a KIM-1 file: its ID, two hex digits); default: the only file")
    ext.add_argument("-o", "--output", metavar="FILE", help="where to write it (default: standard output)")
    ext.add_argument("--as", dest="kind", choices=KINDS,
                     help="records: object records in the A7 hex format; image: the bytes from the lowest "
                          "address to the highest; text: a text file's lines (a BASIC SAVE is its listing); "
                          "basic: list the BASIC program in an object file's memory (default: records for "
                          "object files, text for text files)")
    ext.add_argument("--txttab", default="0212", metavar="ADDR",
                     help="with --as basic: where the program starts (default 0212)")
    ext.add_argument("--force", action="store_true", help="write the file even if blocks are damaged")
    ext.add_argument("--speed", type=float, default=1.0, metavar="X", help=SPEED_HELP)
    ext.set_defaults(run=run_extract)

    mk = sub.add_parser("make", help="a WAV file to play into an AIM 65")
    mk.add_argument("wav", metavar="OUT.wav")
    mk.add_argument("--name", default="", metavar="NAME",
                    help="the file name asked by F= (up to 5 characters); for a KIM-1 file the ID is "
                         "its last two hex digits")
    source = mk.add_mutually_exclusive_group(required=True)
    source.add_argument("--memory", metavar="FILE",
                        help="the bytes of FILE, loaded at --at (as D dumps them)")
    source.add_argument("--object", metavar="FILE", help="an object file of A7 records (;NNAAAA...)")
    source.add_argument("--bas", metavar="FILE", help="a BASIC program as text (as SAVE writes it)")
    mk.add_argument("--at", metavar="ADDR", help="with --memory: the load address (hex)")
    mk.add_argument("--format", choices=("T", "K"), default="T",
                    help="T: a file of blocks (default); K: a KIM-1 format file (one range)")
    mk.add_argument("--tones", choices=("aim", "kim", "kim3"),
                    help="aim: the AIM tones (TSPEED $C7, the default for T); kim: KIM-1 tones (TSPEED "
                         "$5A, the default for K); kim3: the 3x KIM-1 tones ($5B)")
    mk.add_argument("--gap", type=float, default=2.0, metavar="SECONDS",
                    help="silence between blocks, for the AIM to handle a block while the tape runs on "
                         "(default 2)")
    mk.add_argument("--rate", type=int, default=44_100, metavar="HZ", help="sample rate (default 44100)")
    mk.add_argument("--bits", type=int, choices=(8, 16), default=16, help="sample size (default 16)")
    mk.set_defaults(run=run_make)


# -- reading -------------------------------------------------------------------

def read_tape(path: str, speed: float = 1.0):
    """(what the WAV holds, its length in seconds); UsageError if it cannot be read."""
    from aim65.devices import tape_audio, tape_format
    if not Path(path).is_file():
        raise UsageError(f"{path}: no such file")
    if not 0.5 <= speed <= 2.0:
        raise UsageError(f"--speed {speed:g}: give 0.5..2")
    try:
        rate, samples = tape_audio.read_wav(path)
    except tape_audio.WavError as exc:
        raise UsageError(f"{path}: {exc}") from None
    edges = tape_audio.samples_to_transitions(samples, rate)
    return tape_format.decode(edges, speed), len(samples) / rate, (rate, samples.shape[1])


def describe(item) -> str:
    """One line for a file found on the tape."""
    from aim65.devices import tape_format as tf
    at = f"{item.time / 1e6:8.2f} s  "
    if isinstance(item, tf.KimFile):
        if item.address is None:
            return at + "K file, cut short"
        end = (item.address + len(item.data) - 1) & 0xFFFF
        state = "ok" if item.ok else ("checksum error" if item.complete else "cut short")
        return (at + f"K file ID {item.file_id:02X}  {item.address:04X}-{end:04X} "
                     f"({len(item.data)} bytes, {item.encoding} tones)  {state}")
    if isinstance(item, tf.Block):
        return at + f"block {item.number:02X} outside a file" + ("" if item.ok else ", checksum error")
    head = at + f'T file "{item.name}"  {len(item.blocks)} block{"s" if len(item.blocks) != 1 else ""} ' \
           f"({item.encoding} tones)  "
    parsed = tf.parse_objects(item.data)
    if parsed is not None:
        records, _ = parsed
        ranges = _ranges(records)
        bad = sum(1 for r in records if not r.ok)
        head += f"object: {len(records)} records, " + " ".join(f"{a:04X}-{b:04X}" for a, b in ranges[:6])
        if len(ranges) > 6:
            head += " ..."
        if bad:
            head += f", {bad} record checksum errors"
    else:
        lines = tf.text_lines(item.data)
        head += f"text: {len(lines)} lines"
    return head + "  " + ("ok" if item.ok else "; ".join(item.errors))


def _ranges(records) -> list[tuple[int, int]]:
    out: list[list[int]] = []
    for rec in records:
        if not rec.data:
            continue
        end = rec.address + len(rec.data) - 1
        if out and out[-1][1] + 1 == rec.address:
            out[-1][1] = end
        else:
            out.append([rec.address, end])
    return [(a, b) for a, b in out]


def run_list(args) -> int:
    from aim65.devices import tape_format as tf
    items, seconds, (rate, channels) = read_tape(args.wav, args.speed)
    print(f"{args.wav}: {seconds:.1f} s at {rate} Hz, {'mono' if channels == 1 else f'{channels} channels'}")
    if not items:
        print("  nothing found")
    damaged = False
    for item in items:
        print("  " + describe(item))
        damaged |= not item.ok
        if args.blocks and isinstance(item, tf.TapeFile):
            for block in item.blocks:
                state = "ok" if block.ok else f"checksum error (stored {block.stored_sum}, " \
                                              f"computed {block.computed_sum:04X})"
                print(f"      {block.time / 1e6:8.2f} s  block {block.number:02X}  {state}")
    return 1 if damaged else 0


def choose(items, name: str | None):
    from aim65.devices import tape_format as tf
    files = [i for i in items if isinstance(i, (tf.TapeFile, tf.KimFile))]
    if not files:
        raise LookupError("no file on this tape")
    names = ", ".join(label(f) for f in files)
    if name is None:
        if len(files) > 1:
            raise LookupError(f"several files on this tape: give a name ({names})")
        return files[0]
    for item in files:
        if isinstance(item, tf.TapeFile) and item.name.strip() == name.strip().upper():
            return item
        if isinstance(item, tf.KimFile) and label(item) == f"KIM ID {name.upper()}":
            return item
    raise LookupError(f"no file {name} on this tape ({names})")


def label(item) -> str:
    from aim65.devices import tape_format as tf
    if isinstance(item, tf.KimFile):
        return f"KIM ID {item.file_id:02X}" if item.file_id is not None else "KIM ?"
    return item.name.strip() or '""'


def extracted(item, kind: str | None, txttab: int) -> bytes:
    """The file's contents in the form asked for."""
    from aim65.devices import tape_format as tf
    if isinstance(item, tf.KimFile):
        records = [tf.Record(item.address or 0, item.data, item.ok)]
        kind = kind or "records"
        if kind == "text":
            raise UsageError("a KIM-1 file holds memory, not text: use --as records, image or basic")
    else:
        parsed = tf.parse_objects(item.data)
        records = parsed[0] if parsed is not None else None
        kind = kind or ("records" if records is not None else "text")
        if kind == "text":
            return ("\n".join(tf.text_lines(item.data)) + "\n").encode("latin-1")
        if records is None:
            raise UsageError(f"{label(item)} is a text file, not object records: use --as text")
    if kind == "records":
        return tf.records_text(records).encode()
    low, image = tf.memory_image(records)
    if kind == "image":
        return image
    from basic.lister import list_program
    try:
        lines = list_program(image, txttab=txttab, base=low)
    except (IndexError, ValueError) as exc:
        raise UsageError(f"no BASIC program at {txttab:04X} in {label(item)}: {exc}") from None
    return ("\n".join(line.strip() for line in lines) + "\n").encode("latin-1")


def run_extract(args) -> int:
    from aim65.devices import tape_format as tf
    txttab = _address(args.txttab, "--txttab")
    if args.output:
        check_output_path(args.output, "-o")
    items, _, _ = read_tape(args.wav, args.speed)
    try:
        item = choose(items, args.name)
    except LookupError as exc:
        print(f"aim65 tape: {exc}", file=sys.stderr)
        return 1
    if not item.ok:
        problem = "; ".join(item.errors) if isinstance(item, tf.TapeFile) else "checksum error or cut short"
        print(f"aim65 tape: {label(item)}: {problem}", file=sys.stderr)
        if not args.force:
            return 1
    data = extracted(item, args.kind, txttab)
    if args.output:
        Path(args.output).write_bytes(data)
    else:
        sys.stdout.buffer.write(data)
        sys.stdout.flush()
    return 0 if item.ok else 1


# -- making --------------------------------------------------------------------

def _address(text: str | None, option: str) -> int:
    if text is None:
        raise UsageError(f"{option} is needed")
    try:
        value = int(text.lstrip("$"), 16)
    except ValueError:
        raise UsageError(f"{option} {text}: a hex address such as 0300") from None
    if not 0 <= value <= 0xFFFF:
        raise UsageError(f"{option} {text}: an address is 0000..FFFF")
    return value


def _read(path: str, what: str) -> bytes:
    try:
        return Path(path).read_bytes()
    except OSError as exc:
        raise UsageError(f"cannot read the {what} {path}: {exc.strerror}") from None


def tape_streams(args) -> tuple[list[bytes], str]:
    """The byte streams to write, and the tones."""
    from aim65.devices import tape_format as tf
    tones = args.tones or ("aim" if args.format == "T" else "kim")
    if args.format == "K" and tones == "aim":
        raise UsageError("a KIM-1 format file needs KIM tones (--tones kim or kim3): the monitor cannot "
                         "read K files in the AIM tones")
    if args.memory:
        data = _read(args.memory, "memory image")
        at = _address(args.at, "--at")
        if not data or at + len(data) > 0x10000:
            raise UsageError(f"--memory {args.memory}: {len(data)} bytes do not fit from {at:04X} to FFFF")
        segments = [(at, data)]
    elif args.object:
        try:
            segments = tf.parse_records_text(_read(args.object, "object file").decode("latin-1"))
        except ValueError as exc:
            raise UsageError(f"--object {args.object}: {exc}") from None
        if not segments:
            raise UsageError(f"--object {args.object}: no records")
    else:
        if args.format == "K":
            raise UsageError("a BASIC program is a text file: use --format T")
        text = _read(args.bas, "BASIC program").decode("latin-1")
        return tf.file_streams(args.name, tf.text_stream(text)), tones
    if args.format == "K":
        low, image = tf.memory_image(segments)
        if len(segments) > 1 and sum(len(d) for _, d in segments) != len(image):
            raise UsageError("a KIM-1 file is one range of memory; these records have gaps")
        return [tf.kim_stream(tf.kim_id(args.name), low, image)], tones
    return tf.file_streams(args.name, tf.object_stream(segments)), tones


def run_make(args) -> int:
    from aim65.devices import tape_audio, tape_format as tf
    if args.at is not None and not args.memory:
        raise UsageError("--at goes with --memory")
    if not 8000 <= args.rate <= 192_000:
        raise UsageError(f"--rate {args.rate}: 8000..192000 Hz")
    if not 0 <= args.gap <= 60:
        raise UsageError(f"--gap {args.gap:g}: 0..60 seconds")
    if len(args.name) > tf.NAME_SIZE:
        raise UsageError(f"--name {args.name}: at most {tf.NAME_SIZE} characters")
    check_output_path(args.wav, "the WAV file")
    streams, tones = tape_streams(args)
    edges = tf.tape_edges(streams, tones, gap_us=args.gap * 1e6)
    seconds = tape_audio.write_tape_wav(args.wav, edges, rate=args.rate, bits=args.bits)
    kind = "KIM-1 file" if args.format == "K" else f"{len(streams)} block{'s' if len(streams) > 1 else ''}"
    print(f"{args.wav}: {kind}, {tones} tones, {seconds:.1f} s")
    return 0
