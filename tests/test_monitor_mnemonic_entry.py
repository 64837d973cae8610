"""The new monitor's mnemonic entry, MNEENT / the I command (monitor reference A9).

Every documented instruction is typed, stored and disassembled back; the
expected bytes and text come from py65's opcode table and disassembler.
"""
import pytest
from py65.devices.mpu6502 import MPU

from monitor_disasm_rig import ADDR, LENGTH, SAVPC, MonitorRig, py65_line

OPCODES = MPU().disassemble
BY_NAME = {(mnemonic, mode): op for op, (mnemonic, mode) in enumerate(OPCODES)}
SCRATCH = [(0x0116, 0x0146), (0x01C0, 0x01FF), (LENGTH, LENGTH), (ADDR, ADDR + 1),
           (SAVPC, SAVPC + 1)]


def enter(keys, at=0x0300, tty=False, memory=()):
    """I at `at`: type `keys`, then ESC."""
    rig = MonitorRig(tty=tty)
    for addr, values in memory:
        rig.poke(addr, values)
    rig.set_word(SAVPC, at)
    rig.type(keys + "\x1b")
    assert rig.call("MNEENT") == "esc"
    return rig


def operand_forms(mode, at):
    """(what is typed, the operand bytes) for a mode, at the extremes of its values."""
    if mode == "imp":
        return [("", [])]
    if mode == "acc":
        return [("A", [])]
    one = {"imm": "#{}", "zpg": "{}", "zpx": "{},X", "zpy": "{},Y", "inx": "({},X)",
           "iny": "({}),Y"}
    two = {"abs": "{}", "abx": "{},X", "aby": "{},Y", "ind": "({})"}
    if mode in one:
        return [(one[mode].format(f"{v:02X}"), [v]) for v in (0x00, 0x5A, 0xFF)]
    if mode in two:
        return [(two[mode].format(f"{v:04X}"), [v & 0xFF, v >> 8])
                for v in (0x0000, 0x12AB, 0xFFFF)]
    assert mode == "rel"
    forms = [(f"{(at + 2 + d) & 0xFFFF:04X}", [d & 0xFF]) for d in (0, 1, 0x7F, -0x80, -2, -1)]
    return forms + [(f"{b:02X}", [b]) for b in (0x05, 0x80)]


def round_trips():
    for op, (mnemonic, mode) in enumerate(OPCODES):
        if mnemonic != "???" and op != 0xBE:
            for typed, operand in operand_forms(mode, 0x0340):
                yield pytest.param(op, mnemonic, typed, operand, id=f"{op:02X}-{typed}")


@pytest.mark.parametrize("op, mnemonic, typed, operand", list(round_trips()))
def test_every_instruction_round_trips(op, mnemonic, typed, operand):
    rig = enter(f"{mnemonic} {typed}\n" if typed else mnemonic, at=0x0340)
    code = [op, *operand]
    assert rig.mem[0x0340:0x0340 + len(code)] == code
    line, length = py65_line(op, operand, 0x0340)
    assert length == len(code)
    echo = f"{mnemonic}  {typed}" if typed else f"{mnemonic} "
    assert rig.stream == f"\n 0340    {echo}{line}\n\n {0x0340 + length:04X}    "
    assert rig.word(SAVPC) == 0x0340 + length


def test_all_151_documented_opcodes_are_reachable():
    reached = {op for op, (mnemonic, _) in enumerate(OPCODES) if mnemonic != "???"}
    assert len(reached) == 151
    assert {p.values[0] for p in round_trips()} | {0xBE} == reached


def test_ldx_absolute_y_stores_its_opcode_alone():
    rig = enter("LDX 1234,Y\n", memory=[(0x0300, [0x00, 0xEA, 0xEA])])
    assert rig.mem[0x0300:0x0303] == [0xBE, 0xEA, 0xEA]
    assert rig.stream == "\n 0300    LDX  1234,Y 0300 BE LDX EAEA,Y\n\n 0301    "
    assert rig.word(SAVPC) == 0x0301


def test_ldx_absolute_y_with_space_shows_one_byte():
    rig = enter("LDX 1234,Y ")
    assert rig.stream == "\n 0300    LDX  1234,Y  0300 BE LDX 0000,Y\n 0300 BE \n 0301    "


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
def test_operand_forms_taken_loosely(typed, code, text):
    rig = enter(typed)
    assert rig.mem[0x0300:0x0300 + len(code)] == code
    assert text + "\n\n" in rig.stream


def test_first_operand_character_is_taken_even_if_return():
    # LSR, RETURN, RETURN: one character, the accumulator
    rig = enter("LSR\n\n")
    assert rig.mem[0x0300] == 0x4A
    assert rig.stream == "\n 0300    LSR  0300 4A LSR .A\n\n 0301    "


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
def test_errors_store_nothing_and_ask_again(keys, echo):
    rig = enter(keys, memory=[(0x0300, [0xEA, 0xEA, 0xEA])])
    assert rig.stream == f"\n 0300    {echo} ERROR      \n 0300    "
    assert rig.mem[0x0300:0x0303] == [0xEA, 0xEA, 0xEA]
    assert rig.word(SAVPC) == 0x0300


def test_branch_range_edges():
    rig = enter("BNE 0282\nBEQ 0383\n", at=0x0300)
    assert rig.mem[0x0300:0x0304] == [0xD0, 0x80, 0xF0, 0x7F]
    assert rig.word(SAVPC) == 0x0304


def test_spaces_and_del_while_typing():
    rig = enter("  L\x7fLQ\x7fDX #01\nLDA 12\x7f\x7f34\n\x7fNOP")
    assert rig.mem[0x0300:0x0305] == [0xA2, 0x01, 0xA5, 0x34, 0xEA]
    assert rig.stream == ("\n 0300      L\bLQ\bDX  #01 0300 A2 LDX #01\n"
                          "\n 0302    LDA  12\b\b34 0302 A5 LDA 34\n"
                          "\n 0304    NOP  0304 EA NOP \n"
                          "\n 0305    ")


def test_star_moves_the_address():
    rig = enter("*0400\nNOP")
    assert rig.stream == "\n 0300    *=0400\n 0400    NOP  0400 EA NOP \n\n 0401    "
    assert rig.mem[0x0400] == 0xEA and rig.mem[0x0300] == 0
    assert rig.word(SAVPC) == 0x0401


def test_star_with_a_bad_address_asks_again():
    rig = enter("*G\n*0280\nINX")
    assert rig.stream == "\n 0300    *=G ERROR      \n*=*0280\n 0280    INX  0280 E8 INX \n\n 0281    "


def test_implied_instructions_end_by_themselves():
    rig = enter("CLC\nSEC")
    # the RETURN after CLC is the first letter of the next mnemonic
    assert rig.stream == "\n 0300    CLC  0300 18 CLC \n\n 0301    SE ERROR      \n 0301    C"
    assert rig.mem[0x0300:0x0302] == [0x18, 0x00]


def test_space_after_the_operand_shows_the_code_bytes():
    rig = enter("JSR 1234 RTSLDA #AB ")
    assert rig.stream == ("\n 0300    JSR  1234  0300 20 JSR 1234\n 0300 20 34 12 "
                          "\n 0303    RTS  0303 60 RTS \n"
                          "\n 0304    LDA  #AB  0304 A9 LDA #AB\n 0304 A9 AB "
                          "\n 0306    ")


def test_tty_shows_the_code_bytes_after_the_line():
    rig = enter("LDA #AB\nJSR 1234 CLC", tty=True)
    assert rig.stream == ("\n 0300    LDA  #AB    A9 AB "
                          "\n 0302    JSR  1234     20 34 12 "
                          "\n 0305    CLC     18 "
                          "\n 0306    ")


def test_stores_without_checking():
    rig = enter("LDA #01\n", at=0x1000)
    assert rig.mem[0x1000] == 0xFF
    assert rig.stream == "\n 1000    LDA  #01 1000 FF ??? \n\n 1002    "
    assert rig.word(SAVPC) == 0x1002


def test_line_is_written_over_before_the_disassembly():
    rig = enter("NOP")
    names = [c for c in rig.calls if c in ("CLR", "CRCK", "WRAX")]
    assert names == ["CRCK", "WRAX", "CLR", "WRAX", "CRCK", "CRCK", "WRAX"]


def test_writes_only_its_scratch_and_the_instruction():
    rig = enter("LDA (12),Y\nJMP (1234)\nBNE 0300\n*0310\nSTA 12\nXYZ")
    stray = {a for a in rig.mem.writes if not any(lo <= a <= hi for lo, hi in SCRATCH)}
    assert stray == set()
    assert rig.mem[0x0300:0x0307] == [0xB1, 0x12, 0x6C, 0x34, 0x12, 0xD0, 0xF9]
    assert rig.mem[0x0310:0x0312] == [0x85, 0x12]
