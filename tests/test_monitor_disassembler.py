"""The new monitor's disassembler: DISASM, REGQ and the K command (monitor reference A9, A5, A10).

DISASM runs on a bare py65 CPU (monitor_disasm_rig); py65's own disassembler
is the reference for the mnemonics, modes and lengths of all 256 opcodes.
"""
import pytest
from py65.devices.mpu6502 import MPU

from monitor_disasm_rig import LENGTH, REGF, SAVPC, Escape, MonitorRig, py65_line

DISBUF, DISBUF_END = 0x0116, 0x0125


def disassemble(rig, at, code):
    rig.poke(at, code)
    rig.set_word(SAVPC, at)
    rig.out.clear()
    assert rig.call("DISASM") == "rts"
    return rig.stream


@pytest.fixture(scope="module")
def rig():
    return MonitorRig()


@pytest.mark.parametrize("operand", [(0x12, 0x34), (0x80, 0xFF), (0x00, 0x7F)])
def test_every_opcode_matches_py65(rig, operand):
    for opcode in range(256):
        line = disassemble(rig, 0x0300, [opcode, *operand])
        expected, length = py65_line(opcode, operand, 0x0300)
        assert line == expected, f"opcode {opcode:02X}"
        assert rig.mem[LENGTH] + 1 == length, f"opcode {opcode:02X}"


def test_undocumented_opcodes_are_one_byte_question_marks(rig):
    undocumented = [op for op in range(256) if MPU().disassemble[op][0] == "???"]
    assert len(undocumented) == 105
    for opcode in undocumented:
        assert disassemble(rig, 0x0400, [opcode, 0xEA, 0xEA]) == f" 0400 {opcode:02X} ??? "
        assert rig.mem[LENGTH] == 0


@pytest.mark.parametrize("code, text", [
    ([0xA9, 0x12], " 0300 A9 LDA #12"),
    ([0xA5, 0x12], " 0300 A5 LDA 12"),
    ([0xB5, 0x12], " 0300 B5 LDA 12,X"),
    ([0xB6, 0x12], " 0300 B6 LDX 12,Y"),
    ([0x96, 0x80], " 0300 96 STX 80,Y"),
    ([0xAD, 0x34, 0x12], " 0300 AD LDA 1234"),
    ([0xBD, 0x34, 0x12], " 0300 BD LDA 1234,X"),
    ([0xB9, 0x34, 0x12], " 0300 B9 LDA 1234,Y"),
    ([0xBE, 0x34, 0x12], " 0300 BE LDX 1234,Y"),
    ([0xA1, 0x12], " 0300 A1 LDA (12,X)"),
    ([0xB1, 0x12], " 0300 B1 LDA (12),Y"),
    ([0x6C, 0x34, 0x12], " 0300 6C JMP (1234)"),
    ([0x4C, 0xFF, 0xFF], " 0300 4C JMP FFFF"),
    ([0x20, 0x00, 0x03], " 0300 20 JSR 0300"),
    ([0x0A], " 0300 0A ASL .A"),
    ([0x18], " 0300 18 CLC "),
    ([0x00], " 0300 00 BRK "),
    ([0xD0, 0x10], " 0300 D0 BNE 0312"),
    ([0xF0, 0xE2], " 0300 F0 BEQ 02E4"),
    ([0x10, 0x7F], " 0300 10 BPL 0381"),
    ([0x30, 0x80], " 0300 30 BMI 0282"),
    ([0x02], " 0300 02 ??? "),
])
def test_line_for_each_mode(rig, code, text):
    assert disassemble(rig, 0x0300, code) == text


def test_branch_targets_cross_pages_and_wrap(rig):
    assert disassemble(rig, 0x03F0, [0x90, 0x7F]) == " 03F0 90 BCC 0471"
    assert disassemble(rig, 0x0310, [0xB0, 0x80]) == " 0310 B0 BCS 0292"
    assert disassemble(rig, 0x0000, [0x50, 0xFD]) == " 0000 50 BVC FFFF"
    assert disassemble(rig, 0x0FFE, [0x70, 0x00]) == " 0FFE 70 BVS 1000"


def test_only_the_opcode_byte_is_shown_and_memory_is_read_at_savpc(rig):
    assert disassemble(rig, 0x0FFD, [0x8D, 0x00, 0x04]) == " 0FFD 8D STA 0400"
    # $1000 and up is no memory (reads $FF)
    assert disassemble(rig, 0x0FFE, [0x8D, 0x00]) == " 0FFE 8D STA FF00"


def test_writes_nothing_but_length_its_scratch_and_the_stack(rig):
    disassemble(rig, 0x0300, [0x00])
    for opcode in range(256):
        rig.poke(0x0300, [opcode, 0x12, 0x34])
        rig.call("DISASM")
        stray = {a for a in rig.mem.writes
                 if a != LENGTH and not DISBUF <= a <= DISBUF_END and not 0x01C0 <= a <= 0x01FF}
        assert not stray, f"opcode {opcode:02X} wrote {sorted(map(hex, stray))}"


def test_regq_without_v_is_the_disassembly_alone(rig):
    rig.mem[REGF] = 0
    rig.poke(0x0305, [0xEA])
    rig.set_word(SAVPC, 0x0305)
    rig.out.clear()
    rig.calls.clear()
    assert rig.call("REGQ") == "rts"
    assert rig.stream == " 0305 EA NOP "
    assert "REGLIN" not in rig.calls and "CRCK" not in rig.calls


def test_regq_with_v_shows_the_registers_first(rig):
    rig.mem[REGF] = 0x80
    rig.poke(0xA420, [0x30, 0x42, 0x10, 0x00, 0xFF])
    rig.poke(0x0307, [0x00])
    rig.set_word(SAVPC, 0x0307)
    rig.out.clear()
    rig.calls.clear()
    rig.call("REGQ")
    assert rig.stream == " 0307 30 42 10 00 FF\n 0307 00 BRK "
    assert rig.calls[:2] == ["REGLIN", "CRCK"]
    rig.mem[REGF] = 0


PROGRAM = [0xA9, 0x42, 0x8D, 0x00, 0x04, 0xE8, 0xD0, 0xFA, 0x60, 0xEA, 0xEA, 0xEA]
LISTING = [" 0300 A9 LDA #42", " 0302 8D STA 0400", " 0305 E8 INX ", " 0306 D0 BNE 0302",
           " 0308 60 RTS ", " 0309 EA NOP ", " 030A EA NOP ", " 030B EA NOP ",
           " 030C 00 BRK ", " 030D 00 BRK ", " 030E 00 BRK "]


def k_command(keys, rchek=None):
    rig = MonitorRig()
    rig.poke(0x0300, PROGRAM)
    rig.rchek_hook = rchek
    rig.type(keys)
    result = rig.call("DISCMD")
    return rig, result


def test_k_with_return_lists_one_instruction():
    rig, result = k_command("0300\n\n")
    assert result == "rts"
    assert rig.stream == "*=0300\n/\n" + LISTING[0] + "\n"
    assert rig.word(SAVPC) == 0x0302


def test_k_count_is_decimal_and_savpc_is_left_after_the_last_line():
    rig, _ = k_command("0300\n10")
    assert rig.stream == "*=0300\n/10\n" + "".join(line + "\n" for line in LISTING[:10])
    assert rig.word(SAVPC) == 0x030E


def test_k_call_order_and_a_keyboard_look_between_lines():
    rig, _ = k_command("0300 03")
    names = [c for c in rig.calls if c in ("ADDIN", "CRLOW", "PSL1", "GCNT", "CRCK", "DONE", "RCHEK")]
    assert names == ["ADDIN", "CRLOW", "PSL1", "GCNT", "CRCK",
                     "CRCK", "DONE", "RCHEK", "CRCK", "DONE", "RCHEK", "CRCK", "DONE"]
    assert rig.stream == "*=0300 \n/03\n" + "".join(line + "\n" for line in LISTING[:3])


def test_k_address_error_asks_again():
    rig, _ = k_command("G1\n0305\n\n")
    assert rig.stream == "*=G1 ERROR      \n*=0305\n/\n" + LISTING[2] + "\n"
    assert rig.word(SAVPC) == 0x0306


def test_k_for_ever_until_escape_at_a_keyboard_look():
    looks = []

    def rchek():
        looks.append(1)
        if len(looks) == 4:
            raise Escape

    rig, result = k_command("0300\n.", rchek)
    assert result == "esc"
    assert rig.stream == "*=0300\n/.\n" + "".join(line + "\n" for line in LISTING[:4])


def test_k_default_address_is_0200():
    rig, _ = k_command("\n\n")
    assert rig.stream == "*=\n/\n 0200 00 BRK \n"
    assert rig.word(SAVPC) == 0x0201
