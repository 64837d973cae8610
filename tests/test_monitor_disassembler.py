"""The monitor's disassembler: DISASM, REGQ and the K command (monitor reference A9, A5, A10),
on the real machine (tests/monitor_core_rig.py).

DISASM is called as a subroutine with SAVPC set; py65's own disassembler is the
reference for the mnemonics, modes and lengths of all 256 opcodes (the reference
says the genuine one agrees with it). K is typed at the prompt.
"""
import pytest
from py65.devices.mpu6502 import MPU
from py65.disassembler import Disassembler

from aim65.firmware.entries import MONITOR_RAM
from monitor_core_rig import label

SAVPC, REGF, SAVPS = MONITOR_RAM["SAVPC"], MONITOR_RAM["REGF"], MONITOR_RAM["SAVPS"]
LENGTH = 0xEA
DISBUF = range(0x0116, 0x0126)              # the disassembler's scratch in page 1 (A12)
STACK = range(0x0100, 0x0200)
# the terminal's RAM (A12): its pointers, STIY/CPIY, the display and printer lines and the
# printer's work area
TERMINAL = {MONITOR_RAM["CURPO2"], MONITOR_RAM["CURPOS"], *range(0xA427, 0xA42E),
            *range(MONITOR_RAM["DIBUFF"], 0xA47D)}


def py65_line(opcode, operand, at):
    """The DISASM line for an instruction, derived from py65's disassembler, and the
    instruction's length."""
    mpu = MPU()
    mpu.memory[at:at + 3] = [opcode, *operand]
    length, text = Disassembler(mpu).instruction_at(at)
    mnemonic, _, arg = text.partition(" ")
    if mpu.disassemble[opcode][1] == "acc":
        arg = ".A"
    return f" {at:04X} {opcode:02X} {mnemonic} {arg.replace('$', '').upper()}", length


def disassemble(monitor, at, code):
    """DISASM of code placed at `at`; the line it printed."""
    monitor.load(at, code)
    monitor.set_word(SAVPC, at)
    monitor.clear_stream()
    assert monitor.call("DISASM") == "returned"
    return monitor.stream


@pytest.mark.parametrize("operand", [(0x12, 0x34), (0x80, 0xFF), (0x00, 0x7F)])
def test_every_opcode_matches_py65(monitor, operand):
    for opcode in range(256):
        line = disassemble(monitor, 0x0300, [opcode, *operand])
        expected, length = py65_line(opcode, operand, 0x0300)
        assert line == expected, f"opcode {opcode:02X}"
        assert monitor.peek(LENGTH) + 1 == length, f"opcode {opcode:02X}"


def test_undocumented_opcodes_are_one_byte_question_marks(monitor):
    undocumented = [op for op in range(256) if MPU().disassemble[op][0] == "???"]
    assert len(undocumented) == 105
    for opcode in undocumented:
        assert disassemble(monitor, 0x0400, [opcode, 0xEA, 0xEA]) == f" 0400 {opcode:02X} ??? "
        assert monitor.peek(LENGTH) == 0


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
def test_line_for_each_mode(monitor, code, text):
    assert disassemble(monitor, 0x0300, code) == text


def test_branch_targets_cross_pages_and_wrap(monitor):
    assert disassemble(monitor, 0x03F0, [0x90, 0x7F]) == " 03F0 90 BCC 0471"
    assert disassemble(monitor, 0x0310, [0xB0, 0x80]) == " 0310 B0 BCS 0292"
    assert disassemble(monitor, 0x0000, [0x50, 0xFD]) == " 0000 50 BVC FFFF"
    assert disassemble(monitor, 0x0FFE, [0x70, 0x00]) == " 0FFE 70 BVS 1000"


def test_only_the_opcode_byte_is_shown_and_memory_is_read_at_savpc(monitor):
    assert disassemble(monitor, 0x0FFD, [0x8D, 0x00, 0x04]) == " 0FFD 8D STA 0400"
    # $1000 and up is no memory (reads $FF)
    assert disassemble(monitor, 0x0FFE, [0x8D, 0x00]) == " 0FFE 8D STA FF00"


def test_writes_nothing_but_length_its_scratch_and_the_stack(monitor):
    own = range(label("REGQ"), label("EDIT"))        # the disassembler's stretch of the ROM
    allowed = {LENGTH, *DISBUF, *STACK}
    for opcode in range(256):
        monitor.load(0x0300, [opcode, 0x12, 0x34])
        monitor.set_word(SAVPC, 0x0300)
        with monitor.recording_stores() as stores:
            monitor.call("DISASM")
        by_disasm = {addr for addr, pc in stores if pc - 1 in own}
        assert LENGTH in by_disasm and by_disasm <= allowed, f"opcode {opcode:02X}: {by_disasm}"
        # the routines it calls write only the terminal's pointers, lines and work area
        others = {addr for addr, _ in stores} - allowed
        assert others <= TERMINAL, f"opcode {opcode:02X}: {sorted(map(hex, others - TERMINAL))}"


def test_regq_without_v_is_the_disassembly_alone(monitor):
    monitor.poke(REGF, 0)
    monitor.load(0x0305, [0xEA])
    monitor.set_word(SAVPC, 0x0305)
    entered = monitor.watch("REGLIN", "CRCK")
    assert monitor.call("REGQ") == "returned"
    assert monitor.stream == " 0305 EA NOP "
    assert entered == []


def test_regq_with_v_shows_the_registers_first(monitor):
    monitor.poke(REGF, 0x80)
    monitor.load(SAVPS, [0x30, 0x42, 0x10, 0x00, 0xFF])
    monitor.load(0x0307, [0x00])
    monitor.set_word(SAVPC, 0x0307)
    entered = monitor.watch("REGLIN", "CRCK")
    monitor.call("REGQ")
    assert monitor.stream == " 0307 30 42 10 00 FF\n 0307 00 BRK "
    assert entered == ["REGLIN", "CRCK"]


PROGRAM = [0xA9, 0x42, 0x8D, 0x00, 0x04, 0xE8, 0xD0, 0xFA, 0x60, 0xEA, 0xEA, 0xEA]
LISTING = [" 0300 A9 LDA #42", " 0302 8D STA 0400", " 0305 E8 INX ", " 0306 D0 BNE 0302",
           " 0308 60 RTS ", " 0309 EA NOP ", " 030A EA NOP ", " 030B EA NOP ",
           " 030C 00 BRK ", " 030D 00 BRK ", " 030E 00 BRK "]


def listed(n):
    return "".join(line + "\n" for line in LISTING[:n])


@pytest.fixture
def k(monitor):
    """k(keys): K typed at the prompt with PROGRAM at $0300, then keys."""
    monitor.load(0x0300, PROGRAM)

    def k(keys):
        assert monitor.keys("K" + keys) == "keywait"
        return monitor
    return k


def test_k_with_return_lists_one_instruction(k):
    m = k("0300\n\n")
    assert m.stream == "K>*=0300\n/\n" + listed(1) + "\n<"       # START's CRCK: an empty line
    assert m.word(SAVPC) == 0x0302


def test_k_count_is_decimal_and_savpc_is_left_after_the_last_line(k):
    m = k("0300\n10")
    assert m.stream == "K>*=0300\n/10\n" + listed(10) + "\n<"
    assert m.word(SAVPC) == 0x030E


def test_k_call_order_and_a_keyboard_look_between_lines(k, monitor):
    entered = monitor.watch("ADDIN", "CRLOW", "PSL1", "GCNT", "CRCK", "DONE", "RCHEK")
    m = k("0300 03")
    assert entered == ["ADDIN", "CRLOW", "PSL1", "GCNT", "CRCK",
                       "CRCK", "DONE", "RCHEK", "CRCK", "DONE", "RCHEK", "CRCK", "DONE",
                       "CRCK"]                                      # the prompt's
    assert m.stream == "K>*=0300 \n/03\n" + listed(3) + "\n<"


def test_k_address_error_asks_again(k):
    m = k("G1\n0305\n\n")
    assert m.stream == "K>*=G1 ERROR      \n*=0305\n/\n" + LISTING[2] + "\n\n<"
    assert m.word(SAVPC) == 0x0306


def test_k_for_ever_until_escape_at_a_keyboard_look(k):
    m = k("0300\n.{POLL 4}{ESC}")
    assert m.stream == "K>*=0300\n/.\n" + listed(4) + " \n<"


def test_k_default_address_is_0200(k):
    m = k("\n\n")
    assert m.stream == "K>*=\n/\n 0200 00 BRK \n\n<"
    assert m.word(SAVPC) == 0x0201
