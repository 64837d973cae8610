"""Our AIM 65 monitor ROM (aim65/firmware): entry points, their register contracts and the command loop.

Each entry point is called from a small 6502 program placed in RAM at $0300, on
the whole emulated machine (with an empty BASIC socket, so these tests do not
depend on our BASIC). The program loads A/X/Y, JSRs the entry, stores A/X/Y/P
at $0280-$0283 and stops at a breakpoint. Page zero is filled with a pattern
before and must be unchanged after.
"""
from __future__ import annotations

import pytest

from aim65.firmware import monitor_rom
from aim65.machine import Machine

RESULT = 0x0280
PROG = 0x0300
DONE = 0x03F0
HANDLER = 0x0340
ZP_PATTERN = bytes((i * 7 + 3) & 0xFF for i in range(256))

PRIFLG, INFLG, OUTFLG, CURPO2, CURPOS = 0xA411, 0xA412, 0xA413, 0xA415, 0xA416
ADDR, HEXACC = 0xA41C, 0xA429
SAVPS, SAVA, SAVX, SAVY, SAVS, SAVPC = 0xA420, 0xA421, 0xA422, 0xA423, 0xA424, 0xA425
CARRY, ZERO = 0x01, 0x02

# the documented entry points (aim65-hardware.md section 8) and the vectors' targets
ENTRIES = {
    "NMIENT": 0xE075, "IRQENT": 0xE078, "NMIDEF": 0xE07B, "RSET": 0xE0BF, "IRQV3": 0xE154,
    "START": 0xE182, "COMIN": 0xE1A1, "DU11": 0xE50A, "DU13": 0xE520, "FROM": 0xE7A3,
    "TO": 0xE7A7, "KEP": 0xE7AF, "QM": 0xE7D4, "EQUAL": 0xE7D8, "PSLS": 0xE7DC, "PSL1": 0xE837,
    "BLANK2": 0xE83B, "BLANK": 0xE83E, "TTYTST": 0xE842, "WHEREI": 0xE848, "WHEREO": 0xE871,
    "INLOW": 0xE8F8, "LL": 0xE8FE, "OUTLOW": 0xE901, "RCHEK": 0xE907, "READ": 0xE93C,
    "RDRUB": 0xE95F, "KEPR": 0xE970, "REDOUT": 0xE973, "OUTPUT": 0xE97A, "INALL": 0xE993,
    "SEMI": 0xE9BA, "OUTALL": 0xE9BC, "CRLF": 0xE9F0, "CRLOW": 0xEA13, "CRCK": 0xEA24,
    "WRAX": 0xEA42, "NUMA": 0xEA46, "NOUT": 0xEA51, "HEX": 0xEA7D, "PACK": 0xEA84,
    "ADDIN": 0xEAAE, "CLR": 0xEB44, "PHXY": 0xEB9E, "PLXY": 0xEBAC, "GETKEY": 0xEC40,
    "GETKY": 0xEC43, "ROONEK": 0xECEF, "ONEKEY": 0xED05, "TIBYTE": 0xED3B, "OUTDP": 0xEEFC,
    "OUTDP1": 0xEF02, "OUTDIS": 0xEF05, "OUTPRI": 0xF000, "TOBYTE": 0xF18B, "CUREAD": 0xFE83,
    "RED1": 0xFE96,
}
E = ENTRIES


def empty_basic_socket() -> bytes:
    return bytes(0x2000)


@pytest.fixture
def m(tmp_path):
    """A machine booted to the monitor prompt, waiting for a key."""
    machine = Machine()
    machine.hostport.tape.folder = tmp_path
    assert machine.boot_monitor() == "keywait"
    yield machine
    machine.close()


def run_until(m: Machine, pc: int, max_runs: int = 20, cycles: int = 3_000_000) -> None:
    """Run until PC reaches pc (a breakpoint), going on past key waits."""
    m.breakpoints.add(pc)
    try:
        for _ in range(max_runs):
            reason = m.run(cycles)
            if reason == "breakpoint" and m.cpu.pc == pc:
                return
            assert reason in ("keywait", "breakpoint"), reason
        raise AssertionError(f"PC never reached ${pc:04X} (at ${m.cpu.pc:04X})")
    finally:
        m.breakpoints.discard(pc)


def poke(m: Machine, addr: int, value: int) -> None:
    """Store a byte in RAM or in the monitor's RIOT RAM."""
    m.poke(addr, value)


def load(m: Machine, addr: int, code: bytes) -> None:
    for i, b in enumerate(code):
        poke(m, addr + i, b)


def call(m: Machine, entry: int, a: int = 0, x: int = 0, y: int = 0, keys: str = "",
         fresh: bool = True, carry: bool | None = None) -> tuple[int, int, int, int]:
    """JSR entry with A/X/Y from a RAM program; returns (A, X, Y, P) after it.

    fresh: start on an empty display/printer line with a new transcript.
    """
    code = bytearray([0xA9, a, 0xA2, x, 0xA0, y])
    if carry is not None:
        code.append(0x38 if carry else 0x18)
    code += bytes([0x20, entry & 0xFF, entry >> 8,
                   0x08, 0x8D, 0x83, 0x02,            # PHP; STA $0283 (A pushed next)
                   0x8D, 0x80, 0x02, 0x8E, 0x81, 0x02, 0x8C, 0x82, 0x02,
                   0x68, 0x8D, 0x83, 0x02,            # PLA; STA $0283: P
                   0x4C, DONE & 0xFF, DONE >> 8])
    load(m, PROG, code)
    load(m, DONE, bytes([0x4C, DONE & 0xFF, DONE >> 8]))
    for i, b in enumerate(ZP_PATTERN):
        poke(m, i, b)
    if fresh:
        poke(m, CURPO2, 0)
        poke(m, CURPOS, 0)
        m.clear_transcript()
    if keys:
        m.type(keys)
    m.cpu.sp = 0xF0
    m.cpu.p &= ~0x08
    m.cpu.pc = PROG
    run_until(m, DONE)
    assert bytes(m.peek(i) for i in range(256)) == ZP_PATTERN, "page zero changed"
    return tuple(m.peek(RESULT + i) for i in range(4))


def out(m: Machine, text: str, entry: int = E["OUTPUT"]) -> None:
    """Send text through an output entry, one JSR per character, keeping the line."""
    for ch in text:
        a, x, y, _ = call(m, entry, ord(ch), 0x5A, 0xA5, fresh=False)
        assert (a, x, y) == (ord(ch), 0x5A, 0xA5)


def fresh_line(m: Machine) -> None:
    poke(m, CURPO2, 0)
    poke(m, CURPOS, 0)
    m.clear_transcript()


# ---- the ROM ---------------------------------------------------------------

def test_rom_is_8k_with_every_entry_at_its_genuine_address():
    rom = monitor_rom()
    assert len(rom.image) == 0x2000 and rom.origin == 0xE000
    for name, addr in ENTRIES.items():
        assert rom.labels[name] == addr, name
    vec = rom.image[0x1FFA:]
    assert vec == bytes([0x75, 0xE0, 0xBF, 0xE0, 0x78, 0xE0])
    img = rom.image
    assert img[0x075:0x078] == bytes([0x6C, 0x02, 0xA4])          # JMP ($A402)
    assert img[0x078:0x07B] == bytes([0x6C, 0x04, 0xA4])          # JMP ($A404)
    assert img[0x9BA] == 0xA9 and img[0x9BB] == ord(";")          # SEMI falls into OUTALL


# ---- reset -----------------------------------------------------------------

def test_power_up_message_prompt_and_ram(m):
    assert m.transcript == "\n  ROCKWELL AIM 65\n\n\n<"
    assert m.peek(PRIFLG) == 0x80 and m.peek(INFLG) == 0x0D and m.peek(OUTFLG) == 0x0D
    assert m.peek(0xA402) | m.peek(0xA403) << 8 == 0xE07B
    assert m.peek(0xA404) | m.peek(0xA405) << 8 == 0xE154
    assert m.peek(0xA406) | m.peek(0xA407) << 8 == 0xEF05
    assert [m.peek(0xA408 + i) for i in range(6)] == [0xC7, 0x08, 0x02, 0xCA, 0x03, 0x80]
    via = m.system_via.state()
    assert (via["ORB"], via["DDRB"], via["DDRA"], via["ACR"], via["PCR"]) == (0x34, 0x37, 0xFF, 0, 0xE1)
    assert via["IER"] == 0x80
    assert m.riot.ddra == 0xFF and m.riot.ddrb == 0x00
    assert m.display.text.startswith("<") and m.display.cursor is None
    assert not m.cpu.p & 0x04                      # CLI done


def test_warm_reset_keeps_priflg_cold_reset_restores_it(m):
    poke(m, PRIFLG, 0x00)
    poke(m, OUTFLG, ord("X"))
    m.reset()
    assert m.run(20_000_000) == "keywait"
    assert m.peek(PRIFLG) == 0x00 and m.peek(OUTFLG) == 0x0D
    poke(m, 0xA402, 0)                              # NMIV2 no longer ours: cold
    m.reset()
    assert m.run(20_000_000) == "keywait"
    assert m.peek(PRIFLG) == 0x80


# ---- output ----------------------------------------------------------------

def test_output_keeps_registers_and_feeds_stream_display_printer(m):
    a, x, y, _ = call(m, E["OUTPUT"], ord("A"), 0x12, 0x34)
    assert (a, x, y) == (ord("A"), 0x12, 0x34)
    assert m.transcript == "A"
    assert m.display.text == "A" + " " * 19
    assert m.peek(CURPO2) == 1 and m.peek(CURPOS) == 1
    call(m, E["OUTPUT"], 0xCE, fresh=False)       # bit 7 set: BASIC's error letters
    assert m.transcript == "AN"
    assert m.display.text.startswith("AN")


def test_output_scrolls_after_20_and_printer_wraps(m):
    text = "ABCDEFGHIJKLMNOPQRSTUVWXY"
    fresh_line(m)
    out(m, text)
    assert m.display.text == text[-20:]
    assert m.hostport.printer.lines[-1] == text[:20]
    assert m.transcript == text
    a, x, y, _ = call(m, E["CRCK"], 0x00, 0x11, 0x22, fresh=False)
    assert (x, y) == (0x11, 0x22)
    assert m.hostport.printer.lines[-1] == "UVWXY"
    assert m.transcript == text + "\n"
    assert m.display.text == text[-20:]           # CRCK leaves the text showing
    assert m.peek(CURPO2) == 0 and m.peek(CURPOS) == 0


def test_display_keeps_60_characters_of_a_line(m):
    fresh_line(m)
    text = "".join(chr(0x41 + i % 26) for i in range(65))
    out(m, text)
    assert m.peek(CURPO2) == 60
    assert m.display.text == text[40:60]


def test_crck_prints_only_a_nonempty_line(m):
    lines = len(m.hostport.printer.lines)
    call(m, E["CRCK"])
    assert len(m.hostport.printer.lines) == lines
    assert m.transcript == "\n"


def test_new_line_blanks_the_old_text_and_bit7_keeps_it(m):
    fresh_line(m)
    out(m, "ABCDE")
    call(m, E["CRCK"], fresh=False)
    out(m, "X")
    assert m.display.text == "X" + " " * 19
    call(m, E["CRCK"], fresh=False)
    out(m, "ABCDE")
    call(m, E["CRCK"], fresh=False)
    call(m, E["OUTPUT"], ord("X") | 0x80, fresh=False)
    assert m.display.text == "XBCDE" + " " * 15


def test_printer_off_prints_nothing(m):
    poke(m, PRIFLG, 0x00)
    lines = len(m.hostport.printer.lines)
    fresh_line(m)
    out(m, "HELLO WORLD, THIS IS LONG")
    call(m, E["CRCK"], fresh=False)
    assert len(m.hostport.printer.lines) == lines
    assert m.transcript == "HELLO WORLD, THIS IS LONG\n"




def test_outpri_keeps_registers_and_prints_on_cr(m):
    a, x, y, _ = call(m, E["OUTPRI"], ord("Q"), 3, 4)
    assert (a, x, y) == (ord("Q"), 3, 4)
    call(m, E["OUTPRI"], 0x0D, fresh=False)
    assert m.hostport.printer.lines[-1] == "Q" and m.transcript == ""


def test_crlf_crlow_and_one_character_helpers(m):
    _, x, y, _ = call(m, E["CRLF"], 0, 7, 8)
    assert (x, y) == (7, 8) and m.transcript == "\n" and m.display.text == " " * 20
    poke(m, OUTFLG, ord("X"))
    a, x, y, _ = call(m, E["CRLOW"], 0x42, 7, 8)
    assert (a, x, y) == (0x42, 7, 8) and m.transcript == "\n" and m.peek(OUTFLG) == ord("X")
    poke(m, OUTFLG, 0x0D)
    for name, text in (("QM", "?"), ("EQUAL", "="), ("PSL1", "/"), ("BLANK", " "),
                       ("BLANK2", "  "), ("SEMI", ";")):
        _, x, y, _ = call(m, E[name], 0, 9, 10)
        assert (x, y) == (9, 10) and m.transcript == text, name


def test_kep_prints_a_message_and_leaves_y_past_it(m):
    _, x, y, _ = call(m, E["KEP"], 0, 0x77, 0)
    assert m.transcript == "  ROCKWELL AIM 65" and y == 17 and x == 0x77


def test_hex_output(m):
    a, x, y, _ = call(m, E["NUMA"], 0x3F, 1, 2)
    assert (a, x, y) == (0x3F, 1, 2) and m.transcript == "3F"
    a, x, y, _ = call(m, E["NOUT"], 0xAB, 1, 2)
    assert (a, x, y) == (0xAB, 1, 2) and m.transcript == "B"
    a, x, y, _ = call(m, E["WRAX"], 0xA5, 0xC3, 2)
    assert (a, x, y) == (0xA5, 0xC3, 2) and m.transcript == "A5C3"
    load(m, HANDLER, bytes([0xF8, 0xA9, 0xAF, 0x20, 0x46, 0xEA, 0xA9, ord("D"), 0x20, 0x7D, 0xEA,
                            0x08, 0xD8, 0x68, 0x60]))        # SED; NUMA $AF; HEX 'D'; P -> A
    a, _, _, _ = call(m, HANDLER)
    assert m.transcript == "AF" and m.peek(HEXACC) & 0x0F == 0x0D and a & 0x08


def test_psls_backs_up_display_and_printer_and_writes_rubout(m):
    fresh_line(m)
    out(m, "ABC")
    a, x, y, _ = call(m, E["PSLS"], 0x7F, 0x33, 0x44, fresh=False)
    assert (a, x, y) == (0x7F, 0x33, 0x44)
    assert m.transcript == "ABC\x08"
    assert m.display.text == "AB" + " " * 18
    assert m.peek(CURPO2) == 2 and m.peek(CURPOS) == 2


def test_psls_rescrolls_a_long_line(m):
    fresh_line(m)
    text = "ABCDEFGHIJKLMNOPQRSTUV"
    out(m, text)
    call(m, E["PSLS"], fresh=False)
    assert m.display.text == text[1:21]
    call(m, E["PSLS"], fresh=False)
    call(m, E["PSLS"], fresh=False)
    assert m.display.text == text[:19] + " "


def test_clr_and_device_resets(m):
    fresh_line(m)
    out(m, "AB")
    a, _, _, _ = call(m, E["CLR"], 0x55, fresh=False)
    assert a == 0x55 and m.peek(CURPO2) == 0 and m.peek(CURPOS) == 0
    for name, inflg, outflg in (("INLOW", 0x0D, ord("T")), ("OUTLOW", ord("T"), 0x0D),
                                ("LL", 0x0D, 0x0D)):
        poke(m, INFLG, ord("T"))
        poke(m, OUTFLG, ord("T"))
        _, x, y, _ = call(m, E[name], 0, 1, 2)
        assert (x, y) == (1, 2) and (m.peek(INFLG), m.peek(OUTFLG)) == (inflg, outflg), name


def test_ttytst_reports_the_keyboard_setting(m):
    _, x, y, p = call(m, E["TTYTST"], 0, 1, 2)
    assert (x, y) == (1, 2) and not p & ZERO


def test_phxy_plxy_keep_x_y_under_the_return_address(m):
    code = bytes([0xA2, 0x11, 0xA0, 0x22, 0xA9, 0x33, 0x20, 0x9E, 0xEB,   # LDX LDY LDA JSR PHXY
                  0xA2, 0x00, 0xA0, 0x00, 0xA9, 0x44, 0x20, 0xAC, 0xEB,   # LDX LDY LDA JSR PLXY
                  0x60])
    load(m, HANDLER, code)
    a, x, y, _ = call(m, HANDLER)
    assert (a, x, y) == (0x44, 0x11, 0x22)


# ---- input -----------------------------------------------------------------

def test_curead_shows_cursor_reads_without_echo_keeps_x_y(m):
    fresh_line(m)
    out(m, "AB")
    a, x, y, _ = call(m, E["CUREAD"], 0, 0x12, 0x34, keys="Q", fresh=False)
    assert (a, x, y) == (ord("Q"), 0x12, 0x34)
    assert m.transcript == "AB"                    # no echo
    assert m.display.text[2] == "^"
    call(m, E["CRCK"], fresh=False)                # $8D takes the cursor away, keeps the text
    assert m.display.text == "AB" + " " * 18


def test_getky_decodes_shift_and_ctrl(m):
    for typed, code in (("!", 0x21), ("<", 0x3C), ("?", 0x3F), ("@", 0x40), ("0", 0x30),
                        ("\x01", 0x01), ("\x0f", 0x0F), ("\r", 0x0D), ("[", 0x5B), ("\x7f", 0x7F)):
        a, _, _, _ = call(m, E["GETKEY"], keys=typed)
        assert a == code, typed


def test_roonek_returns_the_row_without_waiting(m):
    _, x, y, _ = call(m, E["ROONEK"], 0, 0x99, 0x77)
    assert y == 0 and x == 0x99
    _, x, y, _ = call(m, E["ROONEK"], 0, 0x99, 0x77, keys="Q")
    assert y == 8 and x == 0x99                   # Q is on PB7
    a, _, _, _ = call(m, E["GETKY"])
    assert a == ord("Q")


def test_getkey_waits_for_release_then_reads_next_key(m):
    call(m, E["GETKEY"], keys="AA")
    a, _, _, _ = call(m, E["GETKEY"])
    assert a == ord("A")
    assert not m.typist.queue


def test_read_red1_redout_echo(m):
    a, x, y, _ = call(m, E["READ"], 0, 5, 6, keys="K")
    assert (a, x, y) == (ord("K"), 5, 6) and m.transcript == ""
    a, x, y, _ = call(m, E["RED1"], 0, 5, 6, keys="K")
    assert (a, x, y) == (ord("K"), 5, 6) and m.transcript == "K"
    a, x, y, _ = call(m, E["REDOUT"], 0, 5, 6, keys="\r")
    assert (a, x, y) == (0x0D, 5, 6) and m.transcript == ""
    call(m, E["KEPR"], 0, 5, 0, keys="Z")
    assert m.transcript == "  ROCKWELL AIM 65Z"


def test_rdrub_backs_up_with_the_callers_count(m):
    a, x, y, _ = call(m, E["RDRUB"], 0, 5, 3, keys="\x7f")
    assert (a, x, y) == (0x7F, 5, 2) and m.transcript == "\x08"
    a, x, y, _ = call(m, E["RDRUB"], 0, 5, 0, keys="\x7fW")   # Y = 0: rubout ignored
    assert (a, x, y) == (ord("W"), 5, 0) and m.transcript == "W"


def test_read_escape_returns_to_the_monitor_prompt(m):
    poke(m, INFLG, ord("T"))
    poke(m, OUTFLG, ord("X"))
    load(m, PROG, bytes([0x20, 0x3C, 0xE9, 0x4C, DONE & 0xFF, DONE >> 8]))
    fresh_line(m)
    m.type("\x1b")
    m.cpu.pc = PROG
    assert m.run(3_000_000) == "keywait"
    assert m.transcript == "\n<"
    assert m.peek(INFLG) == 0x0D and m.peek(OUTFLG) == 0x0D


def test_hex_and_pack(m):
    poke(m, HEXACC, 0x0C)
    a, x, y, p = call(m, E["HEX"], ord("B"), 1, 2)
    assert (a, x, y) == (0x0B, 1, 2) and not p & CARRY and m.peek(HEXACC) == 0xCB
    a, _, _, p = call(m, E["HEX"], ord("G"))
    assert a == ord("G") and p & CARRY
    a, _, _, p = call(m, E["PACK"], 0x07)
    assert m.peek(HEXACC) == 0xB7 and not p & CARRY


def test_addin_reads_an_address(m):
    _, x, y, p = call(m, E["ADDIN"], 0, 1, 2, keys="12AB")
    assert (x, y) == (1, 2) and not p & CARRY
    assert m.peek(ADDR) | m.peek(ADDR + 1) << 8 == 0x12AB
    assert m.transcript == "=12AB"
    _, _, _, p = call(m, E["ADDIN"], keys="3F\r")
    assert not p & CARRY and m.peek(ADDR) == 0x3F and m.peek(ADDR + 1) == 0
    _, _, _, p = call(m, E["ADDIN"], keys="Z")
    assert p & CARRY




def test_outall_devices(m):
    poke(m, OUTFLG, ord("X"))
    a, x, y, _ = call(m, E["OUTALL"], ord("A"), 1, 2)
    assert (a, x, y) == (ord("A"), 1, 2) and m.transcript == "" and m.peek(CURPO2) == 0
    poke(m, OUTFLG, ord("P"))
    poke(m, PRIFLG, 0x00)
    out(m, "PR\r", E["OUTALL"])
    assert m.hostport.printer.lines[-1] == "PR" and m.transcript == "" and m.peek(PRIFLG) == 0
    poke(m, OUTFLG, 0x0D)
    a, x, y, _ = call(m, E["OUTALL"], ord("T"), 1, 2)
    assert (a, x, y) == (ord("T"), 1, 2) and m.transcript == "T"


def test_user_devices_jump_through_uin_uout_with_carry(m):
    # handler: store A and P at $0290/$0291, return A = 'U'
    load(m, HANDLER, bytes([0x8D, 0x90, 0x02, 0x08, 0x68, 0x8D, 0x91, 0x02, 0xA9, 0x55, 0x60]))
    for vec in (0x0108, 0x010A):
        poke(m, vec, HANDLER & 0xFF)
        poke(m, vec + 1, HANDLER >> 8)
    poke(m, OUTFLG, ord("U"))
    call(m, E["OUTALL"], ord("C"), carry=False)
    assert m.peek(0x0290) == ord("C") and m.peek(0x0291) & CARRY
    poke(m, INFLG, ord("U"))
    a, _, _, _ = call(m, E["INALL"], carry=False)
    assert a == 0x55 and m.peek(0x0291) & CARRY


def test_inall_terminal_reads_with_echo(m):
    a, x, y, _ = call(m, E["INALL"], 0, 1, 2, keys="R")
    assert (a, x, y) == (ord("R"), 1, 2) and m.transcript == "R"


def test_save_and_load_through_the_tape_dialogues(m, tmp_path):
    call(m, E["WHEREO"], keys="TPROG 1 ")
    assert m.transcript == "OUT=T F=PROG T=1\n"
    assert m.peek(OUTFLG) == ord("T")
    out(m, "10 X\r", E["OUTALL"])
    m.clear_transcript()
    call(m, E["OUTALL"], 0x1A)
    call(m, E["DU11"])
    assert m.peek(OUTFLG) == 0x0D and m.peek(INFLG) == 0x0D
    assert m.transcript == "\n"                    # CRLOW
    assert (tmp_path / "PROG.tap").read_bytes() == b"10 X\r\x1a"
    call(m, E["WHEREI"], keys="TPROG\r\r ")
    assert m.transcript == "IN=T F=PROG T=\n"
    assert m.peek(INFLG) == ord("T")
    got = []
    for _ in range(6):
        a, x, y, _ = call(m, E["INALL"], 0, 1, 2)
        assert (x, y) == (1, 2)
        got.append(a)
    assert bytes(got) == b"10 X\r\x1a"
    call(m, E["DU13"])
    assert m.peek(INFLG) == 0x0D and m.transcript == "\n"


def test_tape_unit_must_be_1_or_2(m):
    call(m, E["WHEREO"], keys="TAB\r3" + "2 ")
    assert m.transcript == "OUT=T F=AB T=3? T=2\n"
    assert m.peek(0xA435) == 2


def test_whereo_other_letters_just_store_them(m):
    call(m, E["WHEREO"], keys="X")
    assert m.peek(OUTFLG) == ord("X") and m.transcript == "OUT=X\n"
    call(m, E["WHEREI"], keys="\r")
    assert m.peek(INFLG) == 0x0D and m.transcript == "IN="


# ---- interrupts ------------------------------------------------------------

def test_brk_saves_registers_and_shows_them(m):
    load(m, PROG, bytes([0xA9, 0x11, 0xA2, 0x22, 0xA0, 0x33, 0x00, 0xEA]))
    fresh_line(m)
    m.cpu.sp = 0xE0
    m.cpu.pc = PROG
    assert m.run(3_000_000) == "keywait"
    assert (m.peek(SAVA), m.peek(SAVX), m.peek(SAVY), m.peek(SAVS)) == (0x11, 0x22, 0x33, 0xE0)
    assert m.peek(SAVPC) | m.peek(SAVPC + 1) << 8 == PROG + 8
    p = m.peek(SAVPS)
    assert m.transcript == f"\n**** PS AA XX YY SP\n0308 {p:02X} 11 22 33 E0\n<"


def test_real_irq_goes_through_irqv4(m):
    # user VIA T1 one-shot interrupt; the handler counts in $0290, clears the flag, RTI
    load(m, HANDLER, bytes([0xEE, 0x90, 0x02, 0xAD, 0x04, 0xA0, 0x40]))
    poke(m, 0xA400, HANDLER & 0xFF)
    poke(m, 0xA401, HANDLER >> 8)
    poke(m, 0x0290, 0)
    code = bytes([0xA9, 0xC0, 0x8D, 0x0E, 0xA0,          # IER: enable T1
                  0xA9, 0x40, 0x8D, 0x04, 0xA0, 0xA9, 0x00, 0x8D, 0x05, 0xA0,   # T1 = 64
                  0x58, 0xA2, 0x00, 0xCA, 0xD0, 0xFD,   # CLI; wait
                  0x60])
    load(m, 0x0360, code)
    call(m, 0x0360, 0x5A)
    assert m.peek(0x0290) == 1


# ---- the command loop ------------------------------------------------------

def command(m: Machine, keys: str) -> str:
    m.clear_transcript()
    m.type(keys)
    assert m.run(20_000_000) == "keywait"
    return m.transcript


def test_memory_display_and_next(m):
    load(m, 0x0200, bytes(range(0x10, 0x18)))
    assert command(m, "M0200") == "M>=0200 10 11 12 13\n<"
    assert command(m, " ") == " >0204 14 15 16 17\n<"


def test_alter_memory_ends_at_cr(m):
    command(m, "M0200")
    assert command(m, "/A1\r") == "/>0200 A1 \n<"
    assert m.peek(0x0200) == 0xA1 and m.peek(ADDR) == 0x01


def test_alter_four_bytes_and_skip(m):
    command(m, "M0210")
    poke(m, 0x0211, 0x99)
    t = command(m, "/01 0304")
    assert t == "/>0210 01   03 04\n<"
    assert [m.peek(0x210 + i) for i in range(4)] == [0x01, 0x99, 0x03, 0x04]
    assert m.peek(ADDR) == 0x14


def test_registers_alter_and_go(m):
    # the program stores A, X, Y and stops at DONE
    load(m, PROG, bytes([0x8D, 0x80, 0x02, 0x8E, 0x81, 0x02, 0x8C, 0x82, 0x02,
                         0x4C, DONE & 0xFF, DONE >> 8]))
    load(m, DONE, bytes([0x4C, DONE & 0xFF, DONE >> 8]))
    assert command(m, "*0300") == "*>=0300\n<"
    command(m, "A12")
    command(m, "X34")
    command(m, "Y56")
    command(m, "SF0")
    t = command(m, "R")
    assert t.startswith("R>\n**** PS AA XX YY SP\n0300 ") and t.endswith(" 12 34 56 F0\n<")
    m.type("G")
    run_until(m, DONE)
    assert [m.peek(RESULT + i) for i in range(3)] == [0x12, 0x34, 0x56]
    assert m.cpu.sp == 0xF0


def test_unknown_key_and_escape(m):
    assert command(m, "Q") == "Q>?\n<"
    assert command(m, "\x1b") == "\n<"


@pytest.mark.parametrize("key,target", [("5", 0xB000), ("6", 0xB003), ("N", 0xD000),
                                        ("[", 0x010C), ("]", 0x010F), ("^", 0x0112)])
def test_keys_that_start_programs(m, key, target):
    m.cpu.p |= 0x08
    m.type(key)
    run_until(m, target)
    assert not m.cpu.p & 0x08                      # entered with D = 0
    assert m.transcript.endswith(f"<{key}>")





def test_from_and_to_prompt_for_an_address(m):
    _, x, y, _ = call(m, E["FROM"], 0, 1, 2, keys="0123")
    assert (x, y) == (1, 2) and m.transcript == "FROM=0123"
    call(m, E["TO"], keys="4567")
    assert m.transcript == "TO=4567" and m.peek(ADDR) == 0x67 and m.peek(ADDR + 1) == 0x45


def test_tibyte_tobyte_talk_to_the_tape_port(m, tmp_path):
    (tmp_path / "T1.tap").write_bytes(b"Z")
    for ch in "T1":
        m.bus[0xA7F4] = ord(ch)
    m.bus[0xA7F3] = 0x01
    a, x, y, _ = call(m, E["TIBYTE"], 0, 1, 2)
    assert (a, x, y) == (ord("Z"), 1, 2)
    a, _, _, _ = call(m, E["TIBYTE"])
    assert a == 0x1A
    for ch in "T2":
        m.bus[0xA7F4] = ord(ch)
    m.bus[0xA7F3] = 0x02
    a, x, y, _ = call(m, E["TOBYTE"], ord("Q"), 1, 2)
    assert (a, x, y) == (ord("Q"), 1, 2)
    m.bus[0xA7F3] = 0x00
    assert (tmp_path / "T2.tap").read_bytes() == b"Q"


def test_a_basic_style_line_input_gives_the_conformance_stream(m):
    # CUREAD, echo through OUTPUT, DEL -> PSLS, CR -> CRCK: what BASIC's line input does
    code = bytes([0x20, 0x83, 0xFE,             # loop: JSR CUREAD
                  0xC9, 0x7F, 0xF0, 0x0B,       # CMP #$7F; BEQ rub
                  0xC9, 0x0D, 0xF0, 0x0E,       # CMP #$0D; BEQ cr
                  0x20, 0x7A, 0xE9, 0xE8,       # JSR OUTPUT; INX
                  0x4C, 0x40, 0x03,             # JMP loop
                  0x20, 0xDC, 0xE7, 0xCA,       # rub: JSR PSLS; DEX
                  0x4C, 0x40, 0x03,
                  0x20, 0x24, 0xEA, 0x60])      # cr: JSR CRCK; RTS
    load(m, HANDLER, code)
    _, x, _, _ = call(m, HANDLER, keys="ABX\x7fC\r")
    assert x == 3
    assert m.transcript == "ABX\x08C\n"
    assert m.display.text == "ABC" + " " * 17
    assert m.hostport.printer.lines[-1] == "ABC"


def test_break_key_check_then_getkey_consumes_f1(m):
    call(m, E["GETKEY"], keys="R")                 # a key read before: rollover armed
    # BASIC's break check: DRA2 = $7F, DRB2 bit 7 = 0 means F1 is down; then GETKEY
    code = bytes([0xAD, 0x80, 0xA4, 0x48, 0xA9, 0x7F, 0x8D, 0x80, 0xA4,
                  0xAD, 0x82, 0xA4, 0x0A, 0x68, 0x8D, 0x80, 0xA4,
                  0xA9, 0x00, 0xB0, 0x03, 0x20, 0x40, 0xEC, 0x60])
    load(m, HANDLER, code)
    a, _, _, _ = call(m, HANDLER)
    assert a == 0x00                               # no key down: no GETKEY
    m.type_keys("{POLL}{F1}")                      # pressed at the break check's look
    a, _, _, _ = call(m, HANDLER)
    assert a == ord("[")


def test_nmi_shows_the_registers_of_the_interrupted_program(m):
    load(m, PROG, bytes([0xA9, 0x44, 0xA2, 0x55, 0xA0, 0x66, 0x4C, 0x06, 0x03]))   # ...; JMP *
    m.cpu.pc = PROG
    m.cpu.sp = 0xE8
    assert m.run(1000) == "limit"
    fresh_line(m)
    m.cpu.nmi()
    assert m.run(3_000_000) == "keywait"
    assert (m.peek(SAVA), m.peek(SAVX), m.peek(SAVY), m.peek(SAVS)) == (0x44, 0x55, 0x66, 0xE8)
    assert m.peek(SAVPC) | m.peek(SAVPC + 1) << 8 == 0x0306
    assert m.transcript.startswith("\n**** PS AA XX YY SP\n0306 ")


def test_characters_without_a_key_are_returned_by_getky(m):
    for typed in ("|", "a", "~"):
        a, _, _, _ = call(m, E["GETKEY"], keys=typed)
        assert a == ord(typed)
    a, _, _, _ = call(m, E["GETKEY"], keys="A")
    assert a == ord("A")
