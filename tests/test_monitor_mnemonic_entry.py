"""The monitor's mnemonic entry, MNEENT / the I command (monitor reference A9), on the real
machine (tests/monitor_core_rig.py): I typed at the prompt, the instructions typed on the
keyboard, ESC back to the monitor.

Every documented instruction is typed, stored and disassembled back; the expected
bytes and text come from py65's opcode table and disassembler (test_monitor_disassembler).
"""
import pytest
from py65.devices.mpu6502 import MPU

from aim65.firmware.entries import MONITOR_RAM
from monitor_core_rig import label
from test_monitor_disassembler import LENGTH, TERMINAL, py65_line

OPCODES = MPU().disassemble
SAVPC, ADDR, CKSUM = MONITOR_RAM["SAVPC"], MONITOR_RAM["ADDR"], MONITOR_RAM["CKSUM"]
# what the mnemonic entry may write (A9, A12): its scratch in page 1, the stack, LENGTH,
# ADDR (where it stores) and SAVPC
SCRATCH = {*range(0x0116, 0x0147), *range(0x0100, 0x0200), LENGTH, ADDR, ADDR + 1, SAVPC, SAVPC + 1}
ESCAPED = " \n<"                  # ESC: one space, then the monitor's prompt


def entry(monitor, keys, at=0x0300, memory=(), escape=True):
    """I at `at`: type keys (then ESC); the stream between `I>` and the ESC."""
    for addr, values in memory:
        monitor.load(addr, values)
    monitor.set_word(SAVPC, at)
    assert monitor.keys("I" + keys + ("{ESC}" if escape else "")) == "keywait"
    stream = monitor.stream
    assert stream.startswith("I>")
    if escape:
        assert stream.endswith(ESCAPED)
        return stream[2:-len(ESCAPED)]
    return stream[2:]


@pytest.fixture
def enter(monitor):
    def enter(keys, at=0x0300, memory=()):
        return entry(monitor, keys, at, memory)
    return enter


# ---- every instruction -------------------------------------------------------------

VALUES_1 = (0x00, 0x5A, 0xFF)
VALUES_2 = (0x0000, 0x12AB, 0xFFFF)
BRANCH_OFFSETS = (0, 1, 0x7F, -0x80, -2, -1)
ONE = {"imm": "#{}", "zpg": "{}", "zpx": "{},X", "zpy": "{},Y", "inx": "({},X)", "iny": "({}),Y"}
TWO = {"abs": "{}", "abx": "{},X", "aby": "{},Y", "ind": "({})"}
MODES = ("imp", "acc", "imm", "zpg", "zpx", "zpy", "inx", "iny", "abs", "abx", "aby", "ind", "rel")


def operand_form(mode, k, at):
    """(what is typed, the operand bytes) of the k-th instruction of a mode, at `at`:
    the k-th of the mode's forms at the extremes of its values, round robin."""
    if mode == "imp":
        return "", []
    if mode == "acc":
        return "A", []
    if mode in ONE:
        v = VALUES_1[k % len(VALUES_1)]
        return ONE[mode].format(f"{v:02X}"), [v]
    if mode in TWO:
        v = VALUES_2[k % len(VALUES_2)]
        return TWO[mode].format(f"{v:04X}"), [v & 0xFF, v >> 8]
    assert mode == "rel"
    forms = [(f"{(at + 2 + d) & 0xFFFF:04X}", [d & 0xFF]) for d in BRANCH_OFFSETS]
    forms += [(f"{b:02X}", [b]) for b in (0x05, 0x80)]      # two characters: the offset itself
    return forms[k % len(forms)]


def opcodes_of(mode):
    """The documented opcodes of a mode (LDX abs,Y has its own test: a quirk)."""
    return [op for op, (name, m) in enumerate(OPCODES) if m == mode and name != "???" and op != 0xBE]


def test_all_151_documented_opcodes_are_typed():
    documented = {op for op, (name, _) in enumerate(OPCODES) if name != "???"}
    assert len(documented) == 151
    assert {op for mode in MODES for op in opcodes_of(mode)} | {0xBE} == documented


@pytest.mark.parametrize("mode", MODES)
def test_every_instruction_of_a_mode_round_trips(monitor, mode):
    """Each opcode of the mode typed once, one after the other from $0340 in one I
    session; the operand values run round robin through the mode's extremes (for the
    branches: targets from -128 to +127 and the two-character offset form)."""
    at, keys, code, expected = 0x0340, "", [], ""
    for k, op in enumerate(opcodes_of(mode)):
        mnemonic = OPCODES[op][0]
        typed, operand = operand_form(mode, k, at)
        keys += f"{mnemonic} {typed}\n" if typed else mnemonic
        line, length = py65_line(op, operand, at)
        assert length == 1 + len(operand)
        echo = f"{mnemonic}  {typed}" if typed else f"{mnemonic} "
        expected += f"\n {at:04X}    {echo}{line}\n"
        code += [op, *operand]
        at += length
    stream = entry(monitor, keys, at=0x0340)
    for got, want in zip(stream.split("\n\n"), (expected + f"\n {at:04X}    ").split("\n\n")):
        assert got == want
    assert stream == expected + f"\n {at:04X}    "
    assert monitor.memory(0x0340, len(code)) == code
    assert monitor.word(SAVPC) == at


def test_ldx_absolute_y_stores_its_opcode_alone(enter, monitor):
    stream = enter("LDX 1234,Y\n", memory=[(0x0300, [0x00, 0xEA, 0xEA])])
    assert monitor.memory(0x0300, 3) == [0xBE, 0xEA, 0xEA]
    assert stream == "\n 0300    LDX  1234,Y 0300 BE LDX EAEA,Y\n\n 0301    "
    assert monitor.word(SAVPC) == 0x0301


def test_ldx_absolute_y_with_space_shows_one_byte(enter):
    assert enter("LDX 1234,Y ") == "\n 0300    LDX  1234,Y  0300 BE LDX 0000,Y\n 0300 BE \n 0301    "


@pytest.mark.parametrize("typed, code, text", [
    ("LDA (12,Y)\n", [0xA1, 0x12], " 0300 A1 LDA (12,X)"),
    ("LDA (12X)\n", [0xA1, 0x12], " 0300 A1 LDA (12,X)"),
    ("LDA (12)Y\n", [0xB1, 0x12], " 0300 B1 LDA (12),Y"),
    ("LDA 12X\n", [0xB5, 0x12], " 0300 B5 LDA 12,X"),
    ("STX 12Y\n", [0x96, 0x12], " 0300 96 STX 12,Y"),
    ("LDA 1234X\n", [0xBD, 0x34, 0x12], " 0300 BD LDA 1234,X"),
    ("ORA 1234Y\n", [0x19, 0x34, 0x12], " 0300 19 ORA 1234,Y"),
    ("ROL X\n", [0x2A], " 0300 2A ROL .A"),
    ("STA    0400\n", [0x8D, 0x00, 0x04], " 0300 8D STA 0400"),
    ("LDY#7F\n", [0xA0, 0x7F], " 0300 A0 LDY #7F"),
])
def test_operand_forms_taken_loosely(enter, monitor, typed, code, text):
    stream = enter(typed)
    assert monitor.memory(0x0300, len(code)) == code
    assert text + "\n\n" in stream


def test_first_operand_character_is_taken_even_if_return(enter, monitor):
    # LSR, RETURN, RETURN: one character, the accumulator
    stream = enter("LSR\n\n")
    assert monitor.peek(0x0300) == 0x4A
    assert stream == "\n 0300    LSR  0300 4A LSR .A\n\n 0301    "


@pytest.mark.parametrize("keys, echo", [
    ("XYZ", "XYZ"),
    ("???", "???"),
    ("STA #12\n", "STA  #12"),
    ("JMP #12\n", "JMP  #12"),
    ("LDX 12,X\n", "LDX  12,X"),
    ("LDA 12Y\n", "LDA  12Y"),
    ("STX 1234,Y\n", "STX  1234,Y"),
    ("INC A\n", "INC  A"),
    ("LDA (1234)\n", "LDA  (1234)"),
    ("JMP (12,X)\n", "JMP  (12,X)"),
    ("BNE 12,X\n", "BNE  12,X"),
    ("LDA #1G\n", "LDA  #1G"),
    ("LDA G0\n", "LDA  G0"),
    ("LDA 12G4\n", "LDA  12G4"),
    ("LDA (1G),Y\n", "LDA  (1G),Y"),
    ("LDA 1234567", "LDA  1234567"),
    ("LDA (1234\n", "LDA  (1234"),
    ("LDA (12)\n", "LDA  (12)"),
    ("LDA 123\n", "LDA  123"),
    ("LDA 12345\n", "LDA  12345"),
    ("LSR\n5A\n", "LSR 5A"),
    ("BNE 0400\n", "BNE  0400"),
    ("BEQ 0382\n", "BEQ  0382"),
    ("BCS 0281\n", "BCS  0281"),
    ("BPL 1300\n", "BPL  1300"),
])
def test_errors_store_nothing_and_ask_again(enter, monitor, keys, echo):
    stream = enter(keys, memory=[(0x0300, [0xEA, 0xEA, 0xEA])])
    assert stream == f"\n 0300    {echo} ERROR      \n 0300    "
    assert monitor.memory(0x0300, 3) == [0xEA, 0xEA, 0xEA]
    assert monitor.word(SAVPC) == 0x0300


def test_branch_range_edges(enter, monitor):
    enter("BNE 0282\nBEQ 0383\n", at=0x0300)
    assert monitor.memory(0x0300, 4) == [0xD0, 0x80, 0xF0, 0x7F]
    assert monitor.word(SAVPC) == 0x0304


def test_spaces_and_del_while_typing(enter, monitor):
    stream = enter("  L{DEL}LQ{DEL}DX #01\nLDA 12{DEL}{DEL}34\n{DEL}NOP")
    assert monitor.memory(0x0300, 5) == [0xA2, 0x01, 0xA5, 0x34, 0xEA]
    assert stream == ("\n 0300      L\bLQ\bDX  #01 0300 A2 LDX #01\n"
                      "\n 0302    LDA  12\b\b34 0302 A5 LDA 34\n"
                      "\n 0304    NOP  0304 EA NOP \n"
                      "\n 0305    ")


def test_star_moves_the_address(enter, monitor):
    stream = enter("*0400\nNOP")
    assert stream == "\n 0300    *=0400\n 0400    NOP  0400 EA NOP \n\n 0401    "
    assert monitor.peek(0x0400) == 0xEA and monitor.peek(0x0300) == 0
    assert monitor.word(SAVPC) == 0x0401


def test_star_with_a_bad_address_asks_again(enter):
    stream = enter("*G\n*0280\nINX")
    assert stream == "\n 0300    *=G ERROR      \n*=*0280\n 0280    INX  0280 E8 INX \n\n 0281    "


def test_implied_instructions_end_by_themselves(enter, monitor):
    # the RETURN after CLC is the first letter of the next mnemonic
    stream = enter("CLC\nSEC")
    assert stream == "\n 0300    CLC  0300 18 CLC \n\n 0301    SE ERROR      \n 0301    C"
    assert monitor.memory(0x0300, 2) == [0x18, 0x00]


def test_space_after_the_operand_shows_the_code_bytes(enter):
    stream = enter("JSR 1234 RTSLDA #AB ")
    assert stream == ("\n 0300    JSR  1234  0300 20 JSR 1234\n 0300 20 34 12 "
                      "\n 0303    RTS  0303 60 RTS \n"
                      "\n 0304    LDA  #AB  0304 A9 LDA #AB\n 0304 A9 AB "
                      "\n 0306    ")


def test_tty_shows_the_code_bytes_after_the_line(monitor):
    monitor.set_word(SAVPC, 0x0300)
    tty = monitor.attach_teletype(1200)
    tty.switch = "TTY"                         # I still comes from the keyboard
    assert monitor.keys("I") == "ttywait"
    assert monitor.send("LDA #AB\rJSR 1234 CLC") == "ttywait"
    # four spaces and the bytes after every instruction; CRCK is CRLOW (CR LF null)
    assert tty.read() == (b"I>\r\n\xff 0300    LDA  #AB    A9 AB "
                          b"\r\n\xff 0302    JSR  1234     20 34 12 "
                          b"\r\n\xff 0305    CLC     18 "
                          b"\r\n\xff 0306    ")
    assert monitor.memory(0x0300, 6) == [0xA9, 0xAB, 0x20, 0x34, 0x12, 0x18]
    assert monitor.stream == ("I>\n 0300    LDA  #AB    A9 AB \n 0302    JSR  1234     20 34 12 "
                              "\n 0305    CLC     18 \n 0306    ")      # OUTTTY shows them too


def test_stores_without_checking(enter, monitor):
    stream = enter("LDA #01\n", at=0x1000)
    assert monitor.peek(0x1000) == 0xFF
    assert stream == "\n 1000    LDA  #01 1000 FF ??? \n\n 1002    "
    assert monitor.word(SAVPC) == 0x1002


def test_line_is_written_over_before_the_disassembly(monitor):
    entered = monitor.watch("CLR", "CRCK", "WRAX")
    entry(monitor, "NOP", escape=False)
    assert entered == ["CRCK", "WRAX", "CLR", "WRAX", "CRCK", "CRCK", "WRAX"]


def test_writes_only_its_scratch_and_the_instruction(monitor):
    own = range(label("MNEENT"), label("CUREAD"))    # the mnemonic entry's stretch of the ROM
    with monitor.recording_stores() as stores:
        entry(monitor, "LDA (12),Y\nJMP (1234)\nBNE 0300\n*0310\nSTA 12\nXYZ", escape=False)
    assert {addr for addr, pc in stores if pc - 1 in own} <= SCRATCH
    # the instructions are stored through the monitor's STA abs,Y (STIY); besides them only
    # the terminal's RAM, ADDNE's ADDR and CKSUM and the keyboard's ROLLFL are written
    instructions = {*range(0x0300, 0x0307), 0x0310, 0x0311}
    others = TERMINAL | {CKSUM, CKSUM + 1, MONITOR_RAM["ROLLFL"]}
    assert {addr for addr, _ in stores} - SCRATCH - others == instructions
    assert monitor.memory(0x0300, 7) == [0xB1, 0x12, 0x6C, 0x34, 0x12, 0xD0, 0xF9]
    assert monitor.memory(0x0310, 2) == [0x85, 0x12]
