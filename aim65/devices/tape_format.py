"""The AIM 65's cassette format (monitor reference A7, B5): bytes <-> half-cycles <-> files.

A tape is a square wave; what carries the data is the length of each half-cycle
(from one edge to the next), in microseconds (= CPU cycles at the AIM's 1 MHz).
Two bit encodings, chosen on the AIM by TSPEED ($A408):

- AIM (TSPEED negative, default $C7): a bit is four half-cycles, the first short
  (210 us), the other three short (1) or long (418 us) (0). The reader calls a
  half-cycle short if it lasts at most 312 us, waits for a short one (the start of
  a bit), skips two and takes the fourth as the bit.
- KIM tones (TSPEED $5A, or $5B for the 3x speed): a bit is a burst of the high
  tone (130 us half-cycles) then one of the low tone (204 us): a 1 is H high and
  2L low half-cycles, a 0 is 2H high and L low (H, L = 18, 12 for $5A, 6, 4 for
  $5B). The reader calls a half-cycle high if it lasts at most 165 us and decides
  the bit by comparing the durations of the two bursts.

Bytes are eight bits, least significant first, back to back. Before a block (and a
KIM file) come 4 x GAP (GAP = 8 by default) sync bytes $16; a reader locks on when
it has shifted in $16 and then reads five more.

Two stream layouts:

- A block (the T device, any encoding): sync, `#`, 80 bytes, their 16-bit sum low
  byte first, one more byte (unused). A file is blocks 0, 1, 2 ...: byte 0 of each
  is its number; block 0 then holds the 5-character name and 74 data bytes, every
  other block 79 data bytes; the last block is padded with $00. There is no end
  mark. What D writes into a file: CR, then each record as bytes (`;`, count,
  address high, low, the data, the record's 16-bit sum high, low) and a CR after
  each, the end record (`;`, 0, the record count high, low, twice), CR. A text file
  (a BASIC SAVE, the editor) is ASCII lines ended by CR.
- A KIM-1 file (the K device, KIM tones): sync, `*`, then as ASCII hex characters
  the ID, the start address low and high and each data byte, then `/`, the
  16-bit sum of the address bytes and the data (low, high) in hex, two EOT ($04).

This module has both directions for both layouts and is shared by the cassette
decks, the tape tool and the tests; `tape_audio` turns half-cycles into sound and
back.
"""
from __future__ import annotations

from dataclasses import dataclass, field

AIM_SHORT, AIM_LONG, AIM_LIMIT = 210, 418, 312
KIM_HIGH, KIM_LOW, KIM_LIMIT = 130, 204, 165
KIM_COUNTS = {"kim": (18, 12), "kim3": (6, 4)}      # (H, L) for TSPEED $5A, $5B
ENCODINGS = ("aim", "kim", "kim3")
TSPEEDS = {"aim": 0xC7, "kim": 0x5A, "kim3": 0x5B}

SYNC = 0x16
GAP = 8                       # the monitor's default: 4 x GAP sync bytes
BLOCK_START, KIM_START = ord("#"), ord("*")
BLOCK_SIZE = 80               # the buffer: number, then data (block 0: number, name, data)
NAME_SIZE = 5
CR, LF, EOT, SEMI, SLASH, CTRL_Z = 0x0D, 0x0A, 0x04, ord(";"), ord("/"), 0x1A
RECORD_MAX = 24               # data bytes per object record
LOCK_SYNCS = 5                # $16 bytes a reader wants after the first


# ---------------------------------------------------------------- bytes -> half-cycles

def bit_half_cycles(bit: int, encoding: str = "aim") -> list[int]:
    """The half-cycle lengths (us) of one bit."""
    if encoding == "aim":
        x = AIM_SHORT if bit else AIM_LONG
        return [AIM_SHORT, x, x, x]
    high, low = KIM_COUNTS[encoding]
    if bit:
        return [KIM_HIGH] * high + [KIM_LOW] * (2 * low)
    return [KIM_HIGH] * (2 * high) + [KIM_LOW] * low


def byte_half_cycles(data: bytes, encoding: str = "aim") -> list[int]:
    """The half-cycles of bytes, least significant bit first, nothing between bytes."""
    cache = {bit: bit_half_cycles(bit, encoding) for bit in (0, 1)}
    out: list[int] = []
    for byte in data:
        for k in range(8):
            out.extend(cache[(byte >> k) & 1])
    return out


def sync_bytes(gap: int = GAP) -> bytes:
    return bytes([SYNC]) * (4 * gap)


def block_stream(block: bytes, gap: int = GAP) -> bytes:
    """One tape block as written: sync, `#`, the 80 bytes, their sum (low, high), a spare byte."""
    if len(block) != BLOCK_SIZE:
        raise ValueError(f"a block is {BLOCK_SIZE} bytes, not {len(block)}")
    total = sum(block) & 0xFFFF
    return sync_bytes(gap) + bytes([BLOCK_START]) + block + bytes([total & 0xFF, total >> 8, 0])


def file_blocks(name: str, data: bytes) -> list[bytes]:
    """A file's 80-byte blocks: number, (block 0: the name padded to five), data, $00 padding."""
    label = name_bytes(name)
    blocks, number, chunk = [], 0, bytes([0]) + label
    for byte in data:
        chunk += bytes([byte])
        if len(chunk) == BLOCK_SIZE:
            blocks.append(chunk)
            number = (number + 1) & 0xFF
            chunk = bytes([number])
    if len(chunk) > 1 or not blocks:
        blocks.append(chunk + bytes(BLOCK_SIZE - len(chunk)))
    return blocks


def name_bytes(name: str) -> bytes:
    raw = name.upper().encode("ascii", "replace")[:NAME_SIZE]
    return raw + b" " * (NAME_SIZE - len(raw))


def object_stream(segments: list[tuple[int, bytes]]) -> bytes:
    """What D writes to a T file for these (address, bytes) ranges: CR, records, end record, CR."""
    out, count = bytearray([CR]), 0
    for address, data in segments:
        for i in range(0, len(data), RECORD_MAX):
            piece = data[i:i + RECORD_MAX]
            at = (address + i) & 0xFFFF
            head = bytes([len(piece), at >> 8, at & 0xFF])
            total = sum(head + piece) & 0xFFFF
            out += bytes([SEMI]) + head + piece + bytes([total >> 8, total & 0xFF, CR])
            count += 1
    count += 1
    out += bytes([SEMI, 0, count >> 8 & 0xFF, count & 0xFF, count >> 8 & 0xFF, count & 0xFF, CR])
    return bytes(out)


def text_stream(text: str) -> bytes:
    """A text file as BASIC's SAVE writes one: each line ended by CR, then CR LF CR LF and ^Z."""
    lines = [line.rstrip("\r") for line in text.replace("\r\n", "\n").split("\n")]
    while lines and not lines[-1].strip():
        lines.pop()
    body = b"".join(line.encode("latin-1") + bytes([CR]) for line in lines)
    return body + bytes([CR, LF, CR, LF, CTRL_Z])


def kim_stream(file_id: int, address: int, data: bytes, gap: int = GAP) -> bytes:
    """A KIM-1 file as DUMPKI writes it."""
    def hex2(value: int) -> bytes:
        return f"{value:02X}".encode()
    total = (address & 0xFF) + (address >> 8) + sum(data)
    body = hex2(file_id) + hex2(address & 0xFF) + hex2(address >> 8) + b"".join(hex2(b) for b in data)
    return (sync_bytes(gap) + bytes([KIM_START]) + body + bytes([SLASH]) + hex2(total & 0xFF)
            + hex2(total >> 8 & 0xFF) + bytes([EOT, EOT]))


def kim_id(name: str) -> int:
    """The KIM-1 file ID of a file name, as KIMID makes it: its last two hex digits."""
    digits = [c for c in name.upper() if c in "0123456789ABCDEF"]
    return int("".join(digits[-2:]) or "0", 16)


# ---------------------------------------------------------------- half-cycles -> bits

def half_cycles(transitions: list[tuple[float, int]]) -> list[tuple[float, float]]:
    """(start, length) of each half-cycle between consecutive edges."""
    return [(a[0], b[0] - a[0]) for a, b in zip(transitions, transitions[1:])]


def aim_bits(halves: list[tuple[float, float]], limit: float = AIM_LIMIT) -> list[tuple[float, int]]:
    """(time, bit) as the AIM reader takes them: a short half-cycle starts a bit, the fourth is the bit."""
    bits, i, n = [], 0, len(halves)
    while i + 3 < n:
        if halves[i][1] > limit:
            i += 1
            continue
        bits.append((halves[i][0], 1 if halves[i + 3][1] <= limit else 0))
        i += 4
    return bits


def kim_bits(halves: list[tuple[float, float]], limit: float = KIM_LIMIT,
             longest: float = 4 * KIM_LOW) -> list[tuple[float, int]]:
    """(time, bit) of KIM tones: a high burst then a low burst; 1 if the low burst lasts longer.
    A half-cycle longer than `longest` (silence, the other encoding's long half) ends a bit."""
    bits: list[tuple[float, int]] = []
    start, high, low = None, 0.0, 0.0

    def flush():
        if start is not None and high and low:
            bits.append((start, 1 if low > high else 0))
    for t, length in halves:
        if length > longest:
            flush()
            start, high, low = None, 0.0, 0.0
        elif length <= limit:
            if low:
                flush()
                start, high, low = None, 0.0, 0.0
            if start is None:
                start = t
            high += length
        elif start is not None:
            low += length
    flush()
    return bits


def bits_to_bytes(bits: list[tuple[float, int]], start: int, count: int) -> bytes:
    out = bytearray()
    for k in range(count):
        chunk = bits[start + 8 * k: start + 8 * k + 8]
        if len(chunk) < 8:
            break
        out.append(sum(bit << i for i, (_, bit) in enumerate(chunk)))
    return bytes(out)


def find_syncs(bits: list[tuple[float, int]]):
    """Each place the reader locks on: (index of the first bit after the sync, sync bytes seen).

    As the monitor does: shift bits in until the last eight read $16, then five more
    whole $16 bytes (else start over), then skip $16 bytes."""
    i, n = 0, len(bits)
    shift = 0
    while i < n:
        shift = (shift >> 1) | (bits[i][1] << 7)
        i += 1
        if shift != SYNC:
            continue
        j, seen = i, 1
        while j + 8 <= n and bits_to_bytes(bits, j, 1)[0] == SYNC:
            j += 8
            seen += 1
        if seen < 1 + LOCK_SYNCS:
            continue
        yield j, seen
        i, shift = j, 0


# ---------------------------------------------------------------- what a tape holds

@dataclass
class Block:
    """A `#` block found on the tape."""
    time: float                 # us from the start of the tape
    encoding: str
    data: bytes                 # the 80 bytes (fewer if the tape ended)
    stored_sum: int | None

    @property
    def number(self) -> int:
        return self.data[0] if self.data else -1

    @property
    def computed_sum(self) -> int:
        return sum(self.data) & 0xFFFF

    @property
    def ok(self) -> bool:
        return len(self.data) == BLOCK_SIZE and self.stored_sum == self.computed_sum


@dataclass
class KimFile:
    """A `*` KIM-1 file found on the tape."""
    time: float
    encoding: str
    file_id: int | None
    address: int | None
    data: bytes
    stored_sum: int | None
    computed_sum: int
    complete: bool              # the `/`, the sum and the EOTs were there

    @property
    def ok(self) -> bool:
        return self.complete and self.stored_sum == self.computed_sum


@dataclass
class TapeFile:
    """A file of blocks: block 0 with its name, then the blocks that follow it in order."""
    name: str
    encoding: str
    blocks: list[Block] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)

    @property
    def time(self) -> float:
        return self.blocks[0].time

    @property
    def data(self) -> bytes:
        """The file's bytes: block 0 after the name, every other block after its number."""
        out = bytearray()
        for block in self.blocks:
            out += block.data[1 + NAME_SIZE:] if block.number == 0 else block.data[1:]
        return bytes(out)

    @property
    def ok(self) -> bool:
        return not self.errors


def read_blocks(bits: list[tuple[float, int]], encoding: str) -> list:
    """The blocks and KIM files on one bit stream, in tape order."""
    found = []
    for i, _ in find_syncs(bits):
        head = bits_to_bytes(bits, i, 1)
        if not head:
            break
        time = bits[i][0]
        if head[0] == BLOCK_START:
            body = bits_to_bytes(bits, i + 8, BLOCK_SIZE + 2)
            data, tail = body[:BLOCK_SIZE], body[BLOCK_SIZE:]
            stored = tail[0] | tail[1] << 8 if len(tail) == 2 else None
            found.append(Block(time, encoding, data, stored))
        elif head[0] == KIM_START:
            found.append(_kim_file(bits, i + 8, time, encoding))
    return found


def _kim_file(bits, i: int, time: float, encoding: str) -> KimFile:
    chars = bytearray()
    while i + 8 <= len(bits) and len(chars) < 2 * 0x10000 + 16:
        c = bits_to_bytes(bits, i, 1)[0]
        i += 8
        chars.append(c)
        if c == SLASH:
            break
    ended = bool(chars) and chars[-1] == SLASH
    body = bytes(chars[:-1]) if ended else bytes(chars)
    values = _hex_pairs(body)
    tail = _hex_pairs(bits_to_bytes(bits, i, 4)) if ended else []
    eots = bits_to_bytes(bits, i + 32, 2) if ended else b""
    file_id = values[0] if values else None
    address = values[1] | values[2] << 8 if len(values) >= 3 else None
    data = bytes(values[3:])
    computed = (sum(values[1:3]) + sum(data)) & 0xFFFF
    stored = tail[0] | tail[1] << 8 if len(tail) == 2 else None
    return KimFile(time, encoding, file_id, address, data, stored, computed,
                   complete=ended and len(tail) == 2 and eots == bytes([EOT, EOT]))


def _hex_pairs(text: bytes) -> list[int]:
    digits = [chr(c) for c in text if chr(c) in "0123456789ABCDEF"]
    return [int(digits[k] + digits[k + 1], 16) for k in range(0, len(digits) - 1, 2)]


def decode(transitions: list[tuple[float, int]], speed: float = 1.0) -> list:
    """Everything on a tape, in order: TapeFile (blocks grouped into files), KimFile, and
    Block for blocks that belong to no file (a block before any block 0).

    Both encodings are tried over the whole tape (a tape may hold both); `speed` > 1
    means the tape plays fast (its half-cycles are shorter than written)."""
    halves = half_cycles(transitions)
    found = (read_blocks(aim_bits(halves, AIM_LIMIT / speed), "aim")
             + read_blocks(kim_bits(halves, KIM_LIMIT / speed, 4 * KIM_LOW / speed), "kim"))
    found.sort(key=lambda item: item.time)
    return group_files(found)


def group_files(found: list) -> list:
    """Blocks into files (a block 0 opens one; then the numbers must follow 1, 2, ...)."""
    out: list = []
    current: TapeFile | None = None
    for item in found:
        if isinstance(item, KimFile):
            out.append(item)
            current = None
            continue
        if item.number == 0:
            current = TapeFile(item.data[1:1 + NAME_SIZE].decode("latin-1"), item.encoding, [item])
            out.append(current)
            if not item.ok:
                current.errors.append("block 00: checksum error")
            continue
        if current is None:
            out.append(item)
            continue
        expected = (current.blocks[-1].number + 1) & 0xFF
        if item.number != expected:
            current.errors.append(f"block {item.number:02X} where {expected:02X} was expected")
        if not item.ok:
            current.errors.append(f"block {item.number:02X}: checksum error")
        current.blocks.append(item)
    return out


# ---------------------------------------------------------------- what a file holds

@dataclass
class Record:
    address: int
    data: bytes
    ok: bool


def parse_objects(data: bytes) -> tuple[list[Record], int | None] | None:
    """The object records of a T file (binary bytes, as D writes them), and the record count of
    the end record; None if the file is not object records."""
    records: list[Record] = []
    i, n = 0, len(data)
    while True:
        while i < n and data[i] != SEMI:
            if data[i] not in (CR, LF, 0):
                return None
            i += 1
        if i + 3 > n:
            return None
        count, hi, lo = data[i + 1], data[i + 2], data[i + 3] if i + 3 < n else 0
        if count == 0:
            return records, hi << 8 | lo
        end = i + 4 + count
        if end + 2 > n:
            return None
        body = data[i + 1:end]
        stored = data[end] << 8 | data[end + 1]
        records.append(Record(hi << 8 | lo, data[i + 4:end], stored == sum(body) & 0xFFFF))
        i = end + 2


def records_text(records: list[Record]) -> str:
    """Records in the A7 hex format (as D prints to the terminal), one per line, and the end record."""
    lines = []
    for rec in records:
        head = bytes([len(rec.data), rec.address >> 8, rec.address & 0xFF])
        total = sum(head + rec.data) & 0xFFFF
        lines.append(";" + (head + rec.data).hex().upper() + f"{total:04X}")
    count = len(records) + 1
    lines.append(f";00{count:04X}{count:04X}")
    return "\n".join(lines) + "\n"


def parse_records_text(text: str) -> list[tuple[int, bytes]]:
    """(address, data) of each record of an object file in the A7 hex format; checksums checked."""
    segments = []
    for number, line in enumerate(text.splitlines(), 1):
        line = line.strip()
        if not line:
            continue
        if not line.startswith(";"):
            raise ValueError(f"line {number}: a record starts with ';'")
        try:
            raw = bytes.fromhex(line[1:])
        except ValueError:
            raise ValueError(f"line {number}: not hex digits") from None
        if not raw or raw[0] == 0:
            break
        count = raw[0]
        if len(raw) != count + 5:
            raise ValueError(f"line {number}: {count} data bytes announced, {max(0, len(raw) - 5)} there")
        if sum(raw[:count + 3]) & 0xFFFF != raw[-2] << 8 | raw[-1]:
            raise ValueError(f"line {number}: checksum error")
        segments.append((raw[1] << 8 | raw[2], raw[3:count + 3]))
    return segments


def text_lines(data: bytes) -> list[str]:
    """A text file's lines: CR ends a line; LF, $FF and NUL are dropped; ^Z ends the text; blank
    lines at the start and the end are left out (SAVE writes a space and a CR first)."""
    end = data.find(bytes([CTRL_Z]))
    if end >= 0:
        data = data[:end]
    text = bytes(b for b in data if b not in (LF, 0xFF, 0)).decode("latin-1")
    lines = text.split("\r")
    while lines and not lines[-1].strip():
        lines.pop()
    while lines and not lines[0].strip():
        lines.pop(0)
    return lines


def memory_image(records) -> tuple[int, bytes]:
    """(lowest address, the bytes from there to the highest, gaps as $00) of records or segments."""
    segments = [(r.address, r.data) if isinstance(r, Record) else r for r in records]
    if not segments:
        return 0, b""
    low = min(a for a, _ in segments)
    high = max(a + len(d) for a, d in segments)
    image = bytearray(high - low)
    for address, data in segments:
        image[address - low:address - low + len(data)] = data
    return low, bytes(image)


# ---------------------------------------------------------------- streams -> a tape

def tape_edges(streams: list[bytes], encoding: str = "aim", gap_us: float = 0.0,
               start_us: float = 0.0) -> list[tuple[float, int]]:
    """The edges (us, level) of byte streams written one after the other, gap_us apart, each
    starting as the AIM's writer does (T1 started: PB7 to 0, then a change every half-cycle)."""
    out: list[tuple[float, int]] = []
    t = start_us
    for stream in streams:
        level = 0
        out.append((t, level))
        for length in byte_half_cycles(stream, encoding):
            t += length
            level ^= 1
            out.append((t, level))
        t += gap_us
    return out


def file_streams(name: str, data: bytes, gap: int = GAP) -> list[bytes]:
    """The block streams of a T file."""
    return [block_stream(block, gap) for block in file_blocks(name, data)]
