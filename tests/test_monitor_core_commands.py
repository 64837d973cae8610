"""The new monitor's commands beyond the recorded transcripts (monitor reference A3-A5,
A8, A10, B6, B7): other addresses, counts, traces, breakpoints, devices, interrupts.
"""
from __future__ import annotations

import pytest

from aim65 import board
from aim65.firmware.entries import MONITOR_RAM
from monitor_core_rig import FLAG_C, CoreRig, label

ADDR = MONITOR_RAM["ADDR"]
BKS = MONITOR_RAM["BKS"]
HISTP = MONITOR_RAM["HISTP"]
HIST = MONITOR_RAM["NAME"]
INFLG = MONITOR_RAM["INFLG"]
OUTFLG = MONITOR_RAM["OUTFLG"]
PRIFLG = MONITOR_RAM["PRIFLG"]
REGF, DISFLG, BKFLG = MONITOR_RAM["REGF"], MONITOR_RAM["DISFLG"], MONITOR_RAM["BKFLG"]
SAVPS, SAVA, SAVX, SAVY, SAVS = (MONITOR_RAM[n] for n in ("SAVPS", "SAVA", "SAVX", "SAVY", "SAVS"))
SAVPC = MONITOR_RAM["SAVPC"]
IRQV4 = MONITOR_RAM["IRQV4"]
UIN, UOUT, KEYF1 = MONITOR_RAM["UIN"], MONITOR_RAM["UOUT"], MONITOR_RAM["KEYF1"]
INX, BRK = 0xE8, 0x00


@pytest.fixture
def rig():
    r = CoreRig()
    assert r.warm_boot() == "keywait"
    r.clear_stream()
    return r


def load(rig, addr, code):
    for i, b in enumerate(code):
        rig.poke(addr + i, b)


def saved_pc(rig):
    return rig.peek(SAVPC) | rig.peek(SAVPC + 1) << 8


def test_m_shows_four_bytes_anywhere(rig):
    rig.keys("ME000\nMFFFA\n M0FFE\n")
    assert rig.stream == ("M>=E000 46 52 4F 4D\n<M>=FFFA 75 E0 BF E0\n< > FFFE 78 E0 00 00\n"
                          "<M>=0FFE 00 00 FF FF\n<")
    assert rig.peek(ADDR) | rig.peek(ADDR + 1) << 8 == 0x0FFE


def test_alter_stores_advances_and_checks(rig):
    rig.keys("M0300\n/01020304/05\n")
    assert [rig.peek(0x0300 + i) for i in range(6)] == [1, 2, 3, 4, 5, 0]
    assert rig.peek(ADDR) | rig.peek(ADDR + 1) << 8 == 0x0305
    assert rig.stream.endswith("/> 0300 01 02 03 04\n</> 0304 05 \n<")


def test_alter_in_rom_is_mem_fail(rig):
    rig.keys("ME002\n/00")
    assert rig.stream.endswith("/> E002 00\n MEM FAIL E002\n<")


def test_register_commands_and_r(rig):
    rig.keys("A\n5AX7FY00P23SF7*1234\nR")
    assert [rig.peek(a) for a in (SAVPS, SAVA, SAVX, SAVY, SAVS)] == [0x23, 0x5A, 0x7F, 0x00, 0xF7]
    assert saved_pc(rig) == 0x1234
    assert rig.stream.startswith("A>=?=5A\n<X>=7F\n")
    assert rig.stream.endswith("R>\n **** PS AA XX YY SS\n 1234 23 5A 7F 00 F7\n<")
    assert rig.peek(ADDR) | rig.peek(ADDR + 1) << 8 == 0xA420


def test_go_on_run_ignores_the_count_and_a_brk_saves_the_registers(rig):
    load(rig, 0x0300, [0xA9, 0x42, 0xA2, 0x07, 0xA0, 0x99, BRK])
    rig.keys("*0300\nG05")
    assert [rig.peek(a) for a in (SAVA, SAVX, SAVY, SAVS)] == [0x42, 0x07, 0x99, 0xFF]
    assert rig.peek(SAVPS) & 0x30 == 0x30               # B set in the pushed status
    assert saved_pc(rig) == 0x0307                      # the byte after the BRK


def test_go_continues_after_a_brk(rig):
    load(rig, 0x0300, [INX, BRK, INX, INX, BRK])        # G goes on at the byte after a BRK
    rig.keys("*0300\nG\n")
    assert saved_pc(rig) == 0x0302
    rig.keys("G\n")
    assert saved_pc(rig) == 0x0305
    assert rig.peek(SAVX) == 3


@pytest.mark.parametrize("count, steps", [("03", 3), ("10", 10), ("\n", 1), ("01", 1)])
def test_go_on_step_runs_count_instructions_in_decimal(rig, count, steps):
    load(rig, 0x0300, [INX] * 30 + [BRK])
    rig.keys("*0300\n{STEP}G" + count)
    assert saved_pc(rig) == 0x0300 + steps
    assert rig.peek(SAVX) == steps


def test_a_letter_count_is_the_letter_xor_0c(rig):
    load(rig, 0x0300, [INX] * 60 + [BRK])
    rig.keys("*0300\n{STEP}GX")                          # 'X' = $58: $54, 54 steps
    assert saved_pc(rig) == 0x0300 + 54


def test_go_forever_until_esc(rig):
    load(rig, 0x0300, [INX] * 30 + [BRK])
    rig.keys("*0300\n{STEP}G {POLL 7}{ESC}")             # two looks per step
    assert saved_pc(rig) == 0x0304
    assert rig.peek(SAVX) == 4
    assert rig.stream.endswith("G>/ \n \n<")


def test_the_history_keeps_the_last_five_steps_and_h_shows_them_oldest_first(rig):
    load(rig, 0x0300, [INX] * 30 + [BRK])
    rig.keys("*0300\n{STEP}G03")
    assert rig.peek(HISTP) == 6
    assert [rig.peek(HIST + i) for i in range(6)] == [0x03, 0x01, 0x03, 0x02, 0x03, 0x03]
    rig.clear_stream()
    rig.keys("H")
    assert rig.stream == "H>\n 0000\n 0000\n 0301\n 0302\n 0303\n<"
    rig.clear_stream()
    rig.keys("G04H")
    assert rig.stream.endswith("H>\n 0303\n 0304\n 0305\n 0306\n 0307\n<")


def test_breakpoints_stop_a_trace_only_when_on(rig):
    load(rig, 0x0300, [INX] * 30 + [BRK])
    rig.keys("B10305\nB30309\n?")
    assert [rig.peek(BKS + i) for i in range(8)] == [0, 0, 0x05, 0x03, 0, 0, 0x09, 0x03]
    assert rig.stream.endswith("B>BRK/1=0305 \n<B>BRK/3=0309 \n<?>\n 0000 0305 0000 0309\n<")
    rig.keys("4*0300\n{STEP}G ")
    assert rig.peek(BKFLG) == 0x80
    assert saved_pc(rig) == 0x0305
    rig.keys("G ")
    assert saved_pc(rig) == 0x0309
    rig.keys("4G03")
    assert (rig.peek(BKFLG), saved_pc(rig)) == (0x00, 0x030C)
    rig.clear_stream()
    rig.keys("#?")
    assert [rig.peek(BKS + i) for i in range(8)] == [0] * 8
    assert rig.stream == "#>OFF\n<?>\n 0000 0000 0000 0000\n<"


def test_b_asks_again_for_a_bad_number_and_gives_up_on_a_bad_address(rig):
    rig.keys("B7X203G4\n")
    assert rig.stream == "B>BRK/7?/X?/2=03G4 ERROR      \n\n<"
    assert [rig.peek(BKS + i) for i in range(8)] == [0] * 8


@pytest.mark.parametrize("key, flag", [("V", REGF), ("Z", DISFLG), ("4", BKFLG)])
def test_toggles(rig, key, flag):
    rig.keys(key)
    assert rig.peek(flag) == 0x80
    rig.poke(flag, 0x01)
    rig.keys(key)
    assert rig.peek(flag) == 0x00
    assert rig.stream == f"{key}>ON \n<{key}>OFF\n<"


def test_function_keys_call_their_hooks(rig):
    load(rig, KEYF1, [0x4C, 0x40, 0x03, 0x4C, 0x48, 0x03, 0x4C, 0x50, 0x03])
    output = label("OUTPUT")
    for addr, ch in ((0x0340, "1"), (0x0348, "2"), (0x0350, "3")):
        load(rig, addr, [0xA9, ord(ch), 0x20, output & 0xFF, output >> 8, 0x60])
    rig.keys("{F1}{F2}{F3}")
    assert rig.stream == "[>1\n<]>2\n<^>3\n<"


def test_n_enters_the_assembler_socket(rig):
    assert rig.keys("N") == "no memory at D000"
    assert rig.stream == "N>"


def test_an_unknown_key_resets_the_devices(rig):
    rig.poke(INFLG, ord("T"))
    rig.poke(OUTFLG, ord("X"))
    rig.keys("W")
    assert rig.stream == "W>?\n<"
    assert (rig.peek(INFLG), rig.peek(OUTFLG)) == (0x0D, 0x0D)


def test_esc_in_a_dialogue_prints_the_pending_line_and_returns(rig):
    rig.poke(PRIFLG, 0x80)
    rig.keys("M12{ESC}")
    assert rig.stream == "M>=12 \n<"
    assert rig.paper == ["<M>=12"]


def test_outall_to_p_prints_without_the_display_and_x_discards(rig):
    rig.poke(OUTFLG, ord("X"))
    rig.call("OUTALL", a=ord("Q"), x=1, y=2)
    assert (rig.stream, rig.cpu.a, rig.cpu.x, rig.cpu.y) == ("", ord("Q"), 1, 2)
    rig.poke(OUTFLG, ord("P"))
    rig.poke(MONITOR_RAM["CURPOS"], 0)
    for ch in b"PRINTED":
        rig.call("OUTALL", a=ch)
    rig.call("OUTALL", a=0x0D)
    assert rig.paper == ["PRINTED"]                     # forced on for each character
    assert rig.peek(PRIFLG) == 0x00
    assert rig.stream == ""


def test_the_user_output_device_gets_the_character_on_the_stack(rig):
    # $0380: STA $0391 / PHP / PLA / STA $0392 / PLA / STA $0390 / RTS
    load(rig, 0x0380, [0x8D, 0x91, 0x03, 0x08, 0x68, 0x8D, 0x92, 0x03, 0x68, 0x8D, 0x90, 0x03, 0x60])
    load(rig, UOUT, [0x80, 0x03])
    rig.poke(OUTFLG, ord("U"))
    assert rig.call("OUTALL", a=ord("K"), x=0x12, y=0x34) == "returned"
    assert (rig.peek(0x0390), rig.peek(0x0391), rig.peek(0x0392) & FLAG_C) == (ord("K"), 0x55, FLAG_C)
    assert (rig.cpu.x, rig.cpu.y) == (0x12, 0x34)


def test_the_user_input_device_is_entered_with_c_set(rig):
    # $0380: STA $0391 / PHP / PLA / STA $0392 / LDA #$4B / RTS
    load(rig, 0x0380, [0x8D, 0x91, 0x03, 0x08, 0x68, 0x8D, 0x92, 0x03, 0xA9, 0x4B, 0x60])
    load(rig, UIN, [0x80, 0x03])
    rig.poke(INFLG, ord("U"))
    assert rig.call("INALL") == "returned"
    assert (rig.cpu.a, rig.peek(0x0391), rig.peek(0x0392) & FLAG_C) == (0x4B, 0x55, FLAG_C)


def test_inall_from_the_terminal_reads_with_echo_and_rubout(rig):
    rig.call("INALL", keys="A", y=0)
    assert (rig.cpu.a, rig.stream) == (ord("A"), "A")


def test_a_real_irq_goes_to_irqv4_with_a_restored(rig):
    # $0380: STA $0390 / RTI; the frame returns to the sentinel
    load(rig, 0x0380, [0x8D, 0x90, 0x03, 0x40])
    load(rig, IRQV4, [0x80, 0x03])
    from monitor_core_rig import SENTINEL
    cpu = rig.cpu
    cpu.sp = 0xFF
    for b in (SENTINEL >> 8, SENTINEL & 0xFF, 0x20):    # PC, then P with B clear
        rig.poke(0x100 + cpu.sp, b)
        cpu.sp -= 1
    cpu.a, cpu.pc = 0x5A, label("IRQ")
    assert rig.run() == "returned"
    assert (rig.peek(0x0390), rig.peek(SAVA)) == (0x5A, 0x5A)


def test_crlf_and_crck_on_tty_send_cr_lf_and_a_null(rig):
    sent = []
    rig.m.add_fetch_hook(label("OUTTTY"), lambda pc: sent.append(rig.cpu.a) or False)
    board.set_switches(rig.m, kb=False)
    rig.call("CRLF")
    rig.call("CRCK")
    assert sent == [0x0D, 0x0A, 0xFF] * 2
    rig.poke(OUTFLG, ord("P"))
    sent.clear()
    rig.call("CRLF")
    assert sent == []                                   # CR to the printer only, no LF


def test_rchek_on_tty_with_the_line_idle_returns(rig):
    board.set_switches(rig.m, kb=False)
    assert rig.call("RCHEK", limit=100_000) == "returned"
