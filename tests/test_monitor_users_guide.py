"""A user's program through the monitor, as the AIM 65 User's Guide walks through one:
typed in with I, listed with K, run with G, traced on STEP with Z and looked back on
with H, dumped with D and loaded again with L, on tape, through the terminal and
through the printer's paper.

The keys go in through the keyboard matrix (`machine.type_keys`, the notation of the
monitor transcripts); what is checked is what a user sees: the bytes in memory, the
paper (read back from the print head's dots), the display stream, the display, and
what was recorded on the cassette. Every expected value is built here from the rules
of the monitor reference (the disassembly line of A9, the records and tape blocks of
A7 and B5, the trace of A10, the registers of A5), not copied from a run.
"""
from __future__ import annotations

import pytest

from aim65.frontend.scripted import monitor_sections, run_monitor_keys
from basic.session import machine_with_basic

PROGRAM = 0x0300
TABLE = 0x0310            # the program stores 1, 2, 3 at $0310-$0312

# The program, one instruction per line: (address, keys typed at I, opcode, operand
# bytes, mnemonic, operand as the disassembler shows it). Implied mnemonics end by
# themselves (reference A9): the next mnemonic's letters follow at once.
#   LDX #$03 / loop: TXA / STA $030F,X / DEX / BNE loop / BRK
PROGRAM_LINES = [
    (0x0300, "LDX#03\n", 0xA2, [0x03], "LDX", "#03"),
    (0x0302, "TXA", 0x8A, [], "TXA", ""),
    (0x0303, "STA 030F,X\n", 0x9D, [0x0F, 0x03], "STA", "030F,X"),
    (0x0306, "DEX", 0xCA, [], "DEX", ""),
    (0x0307, "BNE 0302\n", 0xD0, [(0x0302 - 0x0309) & 0xFF], "BNE", "0302"),
    (0x0309, "BRK", 0x00, [], "BRK", ""),
]
PROGRAM_BYTES = [b for line in PROGRAM_LINES for b in [line[2], *line[3]]]
PROGRAM_END = PROGRAM + len(PROGRAM_BYTES)                 # $030A
DUMP_FROM, DUMP_TO = PROGRAM, TABLE + 2                    # D's range is inclusive
TABLE_AFTER_RUN = [1, 2, 3]


def disassembly(addr: int) -> str:
    """The disassembly line of A9 for the program's instruction at addr, as printed
    (the paper drops trailing spaces): space, address, space, opcode, space, mnemonic,
    space, operand."""
    for line_addr, _keys, opcode, _operand, mnemonic, shown in PROGRAM_LINES:
        if line_addr == addr:
            return f" {addr:04X} {opcode:02X} {mnemonic} {shown}".rstrip()
    if addr == PROGRAM_END:                                # the RAM after the BRK holds $00
        return f" {addr:04X} 00 BRK"
    raise KeyError(addr)


def under_prompt(line: str) -> str:
    """The display after a command: its last line, with the prompt over column 0."""
    return ("<" + line[1:]).ljust(20)[:20]


def hex_keys(data: list[int]) -> str:
    return "".join(f"{b:02X}" for b in data)


def clear_keys(start: int, count: int) -> str:
    """Keys that put $00 into count bytes from start with M and /, four to a line
    (a short last line ends with RETURN)."""
    keys = f"M{start:04X}\n"
    for i in range(0, count, 4):
        n = min(4, count - i)
        keys += "/" + "00" * n + ("" if n == 4 else "\n")
    return keys


def record(addr: int, data: list[int]) -> list[int]:
    """A data record's bytes after the ';' (A7): count, address high, low, the data,
    the 16-bit sum of all of these, high byte first."""
    body = [len(data), addr >> 8, addr & 0xFF, *data]
    total = sum(body) & 0xFFFF
    return body + [total >> 8, total & 0xFF]


def end_record(records: int) -> list[int]:
    """The end record's bytes after the ';': count 0 and the number of records
    (this one included), twice."""
    return [0, records >> 8, records & 0xFF, records >> 8, records & 0xFF]


def record_text(data_record: list[int]) -> str:
    return ";" + hex_keys(data_record)


def paper_lines(text: str) -> list[str]:
    """How the printer puts text on the paper: 20 characters to a line."""
    return [text[i:i + 20] for i in range(0, len(text), 20)]


class Session:
    """A user at the machine: type some keys, let the monitor answer until it waits for
    the next key, and see what each step showed."""

    def __init__(self) -> None:
        self.machine = machine_with_basic()
        self.reason = None
        self.type("")                                      # power-up to the first prompt

    def type(self, keys: str) -> tuple[list[str], str]:
        """Type keys; (the lines they printed, the display stream they produced)."""
        m = self.machine
        paper_before = len(self.paper())
        stream_before = len(m.transcript)
        self.reason = run_monitor_keys(m, keys)
        assert self.reason == "keywait", self.reason
        return self.paper()[paper_before:], m.transcript[stream_before:]

    def paper(self) -> list[str]:
        return self.machine.printer.text().splitlines()

    def memory(self, start: int, count: int) -> list[int]:
        return [self.machine.peek(start + i) for i in range(count)]

    def display(self) -> str:
        """The 20 display positions now."""
        return self.machine.display.transcript_text

    def enter_program(self) -> list[str]:
        """The program typed with I from $0300 (`*` at the mnemonic asks for the address),
        left with ESC; the paper it printed."""
        printed, _ = self.type("I*" + f"{PROGRAM:04X}\n" + "".join(k for _, k, *_ in PROGRAM_LINES) + "{ESC}")
        return printed

    def close(self) -> None:
        self.machine.close()


@pytest.fixture
def session():
    s = Session()
    yield s
    s.close()


def decode_tape(transitions: list[tuple[int, int]]) -> list[int]:
    """The bytes of the first block on a tape recorded in the T format (reference B5):
    a bit is four half-cycles, the first short, the other three short (1) or long (0);
    bytes go least significant bit first; the block is sync bytes $16, '#', then the
    80 buffer bytes and their 16-bit sum. Returns the 82 bytes after the '#'."""
    halves = ["S" if b - a < 312 else "L" for (a, _), (b, _) in zip(transitions, transitions[1:])]
    # the first bit of the recording lost its first half-cycle (the level before the
    # first change is not a change): start at the first short after a long, a bit's start
    start = next(i for i in range(1, len(halves)) if halves[i - 1] == "L" and halves[i] == "S")
    bits = []
    for i in range(start, len(halves) - 3, 4):
        group = halves[i:i + 4]
        assert group[0] == "S" and group[1] == group[2] == group[3], (i, group)
        bits.append(1 if group[1] == "S" else 0)
    shift, k = 0, 0
    while shift != 0x16:                                   # bit-align on the sync byte
        shift = (shift >> 1) | (bits[k] << 7)
        k += 1
    data = [sum(bits[j + n] << n for n in range(8)) for j in range(k, len(bits) - 7, 8)]
    while data[0] == 0x16:
        data.pop(0)
    assert data[0] == ord("#"), data[:4]
    return data[1:83]


def test_the_users_guide_session_assemble_list_run_trace_dump_and_load_from_tape(session):
    # I: one line per instruction; the line assembler's disassembly goes on the paper
    printed = session.enter_program()
    assert session.memory(PROGRAM, len(PROGRAM_BYTES)) == PROGRAM_BYTES
    # I starts at the saved PC ($0000 after power-up); `*` moved it to $0300. ESC
    # printed the pending line: the address of the next instruction
    assert printed == (["<I>", " 0000    *=0300"] + [disassembly(a) for a, *_ in PROGRAM_LINES]
                       + [f" {PROGRAM_END:04X}"])

    # K: from $0300, six lines (a count is decimal). A command's last line is printed by
    # the next prompt, and stays on the display with the prompt over its first column
    printed, _ = session.type(f"K{PROGRAM:04X}\n06")
    assert printed == ["<K>*=0300", "/06"] + [disassembly(a) for a, *_ in PROGRAM_LINES]
    assert session.display() == under_prompt(disassembly(0x0309) + " ")

    # G on RUN: the BRK stops it; the monitor shows the instruction after the BRK
    printed, _ = session.type(f"*{PROGRAM:04X}\nG\nR")
    assert session.memory(TABLE, 3) == TABLE_AFTER_RUN
    # R: PC = the byte after the BRK; P = the status BRK pushed (B, bit 5 and Z from the
    # last DEX), A = 1 (the last TXA), X = 0, Y = 0 as it was, S = $FF as it was
    registers = f" {PROGRAM_END:04X} 32 01 00 00 FF"
    assert printed == ["<*>=0300", "<G>/", disassembly(PROGRAM_END),
                       "<R>", " **** PS AA XX YY SS", registers]
    assert session.display() == under_prompt(registers)

    # Trace on STEP: clear the table, Z on, seven instructions from $0300
    session.type(clear_keys(TABLE, 3))
    assert session.memory(TABLE, 3) == [0, 0, 0]
    session.machine.type_keys("{STEP}")
    printed, _ = session.type(f"*{PROGRAM:04X}\nZG07")
    executed = [0x0300, 0x0302, 0x0303, 0x0306, 0x0307, 0x0302, 0x0303]
    next_pcs = executed[1:] + [0x0306]
    # Z lists the next instruction after each of the first six; the stop after the
    # seventh (REGQ) shows the seventh's next instruction
    assert printed == ["<*>=0300", "<Z>ON", "<G>/07"] + [disassembly(a) for a in next_pcs]
    assert session.display() == under_prompt(disassembly(next_pcs[-1]) + " ")
    assert session.memory(TABLE, 3) == [0, 2, 3]        # STA ran for X = 3 and X = 2

    # H: the last five trace addresses, oldest first; R: the registers the trace saved
    printed, _ = session.type("HR")
    registers = " 0306 20 02 02 00 FF"     # the NMI pushed B clear; A = X = 2 (TXA), Z clear
    assert printed == (["<H>"] + [f" {a:04X}" for a in next_pcs[-5:]]
                       + ["<R>", " **** PS AA XX YY SS", registers])
    assert next_pcs[-5:] == [0x0306, 0x0307, 0x0302, 0x0303, 0x0306]
    session.type("Z")
    session.machine.type_keys("{RUN}")
    session.type(f"*{PROGRAM:04X}\nG\n")                  # on RUN again: to the BRK
    assert session.memory(TABLE, 3) == TABLE_AFTER_RUN

    # D to tape 1 as file PROG, on a rewound tape: FROM= SPACE TO= RETURN, OUT=T F=PROG
    # RETURN T=1, a key to start the recorder, MORE? N
    printed, _ = session.type(f"{{REWIND}}D{DUMP_FROM:04X} {DUMP_TO:04X}\nTPROG\n1 N")
    assert printed == ["<D>", "FROM=0300  TO=0312", "OUT=T F=PROG T=1", "MORE?N"]
    block = decode_tape(session.machine.cassettes.tapes[0].transitions)
    dumped = session.memory(DUMP_FROM, DUMP_TO - DUMP_FROM + 1)
    assert dumped == PROGRAM_BYTES + [0] * (TABLE - PROGRAM_END) + TABLE_AFTER_RUN
    # block 0: its number, the name padded to five, then what D wrote: CR, each record as
    # raw bytes and a CR, the end record (two records with itself), CR, zeros to the end
    content = ([0x00] + list(b"PROG ") + [0x0D, ord(";")] + record(DUMP_FROM, dumped) + [0x0D]
               + [ord(";")] + end_record(2) + [0x0D])
    assert block[:80] == content + [0] * (80 - len(content))
    total = sum(block[:80])
    assert block[80:82] == [total & 0xFF, (total >> 8) & 0xFF]

    # clear the memory, rewind, and L from tape 1
    session.type(clear_keys(DUMP_FROM, len(dumped)))
    assert session.memory(DUMP_FROM, len(dumped)) == [0] * len(dumped)
    printed, stream = session.type("{REWIND}LTPROG\n1 ")
    # the search shows each file's name on the display only; the load's end (DU13)
    # prints the empty printer line
    assert printed == ["<L>IN=T F=PROG T=1", ""]
    assert " SRCH F=PROG " in stream and " LOAD" in stream
    assert session.memory(DUMP_FROM, len(dumped)) == dumped

    # and the program is the same program: listed and run again
    printed, _ = session.type(f"K{PROGRAM:04X}\n06")
    assert printed[-6:] == [disassembly(a) for a, *_ in PROGRAM_LINES]
    session.type(clear_keys(TABLE, 3) + f"*{PROGRAM:04X}\nG\n")
    assert session.memory(TABLE, 3) == TABLE_AFTER_RUN
    # the transcript's last display line: the BRK's next instruction under the prompt,
    # and the run ended waiting for a key
    transcript = monitor_sections(session.machine, session.reason)
    assert transcript.endswith(f"|{under_prompt(disassembly(PROGRAM_END) + ' ')}| (end)\n")


def test_dump_to_the_terminal_and_type_the_records_back_with_L(session):
    session.enter_program()
    session.type(f"*{PROGRAM:04X}\nG\n")
    dumped = session.memory(DUMP_FROM, DUMP_TO - DUMP_FROM + 1)
    data_text = record_text(record(DUMP_FROM, dumped))
    end_text = record_text(end_record(2))
    # D, OUT= RETURN (the terminal), MORE? N
    printed, stream = session.type(f"D{DUMP_FROM:04X} {DUMP_TO:04X}\n\nN")
    assert data_text == ";130300A2038A9D0F03CAD0F900000000000000010203048D"
    # the stream (the prompt `<` came before the keys): each record after a CRLF, MORE?
    # and the end record on one line, then CRLF, DU13's CRLOW and the prompt's CRCK
    assert stream == f"D>\nFROM=0300  TO=0312\nOUT=\n\n{data_text}\nMORE?N{end_text}\n\n\n<"
    assert printed == (["<D>", "FROM=0300  TO=0312", "OUT=", ""] + paper_lines(data_text)
                       + [f"MORE?N{end_text}", ""])

    session.type(clear_keys(DUMP_FROM, len(dumped)))
    assert session.memory(DUMP_FROM, len(dumped)) == [0] * len(dumped)
    # L, IN= RETURN (the keyboard), the records as D showed them; after the end record
    # six more characters and a key (A7)
    printed, stream = session.type(f"L\n{data_text}{end_text}000000\n")
    assert session.memory(DUMP_FROM, len(dumped)) == dumped
    assert stream == f"L>IN={data_text}{end_text}000000\n\n<"
    assert printed == paper_lines(f"<L>IN={data_text}{end_text}000000")
    # a record whose checksum does not match: the data are stored, then ERROR and the
    # address after them
    bad = record(TABLE, [7, 8])
    bad[-1] ^= 1
    printed, stream = session.type(f"L\n{record_text(bad)}")
    assert session.memory(TABLE, 2) == [7, 8]
    assert stream == f"L>IN={record_text(bad)}\n ERROR      {TABLE + 2:04X}\n<"


def test_dump_to_the_printer_and_type_the_paper_back_with_L(session):
    session.enter_program()
    session.type(f"*{PROGRAM:04X}\nG\n")
    dumped = session.memory(DUMP_FROM, DUMP_TO - DUMP_FROM + 1)
    data_text = record_text(record(DUMP_FROM, dumped))
    # D, OUT=P: the records go to the paper only (each after a CR: the blank line),
    # MORE? to the terminal; the display gets none of the records
    printed, stream = session.type(f"D{DUMP_FROM:04X} {DUMP_TO:04X}\nPN")
    assert printed == (["<D>", "FROM=0300  TO=0312", "OUT=P", ""] + paper_lines(data_text)
                       + ["MORE?N;0000020002", ""])
    assert stream == "D>\nFROM=0300  TO=0312\nOUT=PMORE?N\n\n<"
    assert session.machine.typist.lines[-1] == "|MORE?^              | N"

    # read the record off the paper: the lines between the blank one and MORE?
    paper = session.paper()
    top = len(paper) - 1 - paper[::-1].index("OUT=P")
    typed_back = "".join(paper[top + 2:paper.index("MORE?N;0000020002", top)])
    assert typed_back == data_text
    session.type(clear_keys(DUMP_FROM, len(dumped)))
    session.type(f"L\n{typed_back};0000020002000000\n")
    assert session.memory(DUMP_FROM, len(dumped)) == dumped
