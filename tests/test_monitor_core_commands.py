"""The new monitor's commands beyond the recorded transcripts (monitor reference A3-A5,
A8, A10, B6, B7): other addresses, counts, traces, breakpoints, devices, interrupts.
"""
from __future__ import annotations

import pytest

from aim65 import board
from aim65.firmware.entries import MONITOR_RAM
from monitor_core_rig import FLAG_C, SENTINEL, label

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


def test_m_shows_four_bytes_anywhere(monitor):
    monitor.keys("ME000\nMFFFA\n M0FFE\n")
    assert monitor.stream == ("M>=E000 46 52 4F 4D\n<M>=FFFA 75 E0 BF E0\n< > FFFE 78 E0 00 00\n"
                          "<M>=0FFE 00 00 FF FF\n<")
    assert monitor.word(ADDR) == 0x0FFE


def test_alter_stores_advances_and_checks(monitor):
    monitor.keys("M0300\n/01020304/05\n")
    assert [monitor.peek(0x0300 + i) for i in range(6)] == [1, 2, 3, 4, 5, 0]
    assert monitor.word(ADDR) == 0x0305
    assert monitor.stream.endswith("/> 0300 01 02 03 04\n</> 0304 05 \n<")


def test_alter_in_rom_is_mem_fail(monitor):
    monitor.keys("ME002\n/00")
    assert monitor.stream.endswith("/> E002 00\n MEM FAIL E002\n<")


def test_register_commands_and_r(monitor):
    monitor.keys("A\n5AX7FY00P23SF7*1234\nR")
    assert [monitor.peek(a) for a in (SAVPS, SAVA, SAVX, SAVY, SAVS)] == [0x23, 0x5A, 0x7F, 0x00, 0xF7]
    assert monitor.word(SAVPC) == 0x1234
    assert monitor.stream.startswith("A>=?=5A\n<X>=7F\n")
    assert monitor.stream.endswith("R>\n **** PS AA XX YY SS\n 1234 23 5A 7F 00 F7\n<")
    assert monitor.word(ADDR) == 0xA420


def test_go_on_run_ignores_the_count_and_a_brk_saves_the_registers(monitor):
    monitor.load(0x0300, [0xA9, 0x42, 0xA2, 0x07, 0xA0, 0x99, BRK])
    monitor.keys("*0300\nG05")
    assert [monitor.peek(a) for a in (SAVA, SAVX, SAVY, SAVS)] == [0x42, 0x07, 0x99, 0xFF]
    assert monitor.peek(SAVPS) & 0x30 == 0x30               # B set in the pushed status
    assert monitor.word(SAVPC) == 0x0307                      # the byte after the BRK


def test_go_continues_after_a_brk(monitor):
    monitor.load(0x0300, [INX, BRK, INX, INX, BRK])        # G goes on at the byte after a BRK
    monitor.keys("*0300\nG\n")
    assert monitor.word(SAVPC) == 0x0302
    monitor.keys("G\n")
    assert monitor.word(SAVPC) == 0x0305
    assert monitor.peek(SAVX) == 3


@pytest.mark.parametrize("count, steps", [("03", 3), ("10", 10), ("\n", 1), ("01", 1)])
def test_go_on_step_runs_count_instructions_in_decimal(monitor, count, steps):
    monitor.load(0x0300, [INX] * 30 + [BRK])
    monitor.keys("*0300\n{STEP}G" + count)
    assert monitor.word(SAVPC) == 0x0300 + steps
    assert monitor.peek(SAVX) == steps


def test_a_letter_count_is_the_letter_xor_0c(monitor):
    monitor.load(0x0300, [INX] * 60 + [BRK])
    monitor.keys("*0300\n{STEP}GX")                          # 'X' = $58: $54, 54 steps
    assert monitor.word(SAVPC) == 0x0300 + 54


def test_go_forever_until_esc(monitor):
    monitor.load(0x0300, [INX] * 30 + [BRK])
    monitor.keys("*0300\n{STEP}G {POLL 7}{ESC}")             # two looks per step
    assert monitor.word(SAVPC) == 0x0304
    assert monitor.peek(SAVX) == 4
    assert monitor.stream.endswith("G>/ \n \n<")


def test_the_history_keeps_the_last_five_steps_and_h_shows_them_oldest_first(monitor):
    monitor.load(0x0300, [INX] * 30 + [BRK])
    monitor.keys("*0300\n{STEP}G03")
    assert monitor.peek(HISTP) == 6
    assert [monitor.peek(HIST + i) for i in range(6)] == [0x03, 0x01, 0x03, 0x02, 0x03, 0x03]
    monitor.clear_stream()
    monitor.keys("H")
    assert monitor.stream == "H>\n 0000\n 0000\n 0301\n 0302\n 0303\n<"
    monitor.clear_stream()
    monitor.keys("G04H")
    assert monitor.stream.endswith("H>\n 0303\n 0304\n 0305\n 0306\n 0307\n<")


def test_breakpoints_stop_a_trace_only_when_on(monitor):
    monitor.load(0x0300, [INX] * 30 + [BRK])
    monitor.keys("B10305\nB30309\n?")
    assert [monitor.peek(BKS + i) for i in range(8)] == [0, 0, 0x05, 0x03, 0, 0, 0x09, 0x03]
    assert monitor.stream.endswith("B>BRK/1=0305 \n<B>BRK/3=0309 \n<?>\n 0000 0305 0000 0309\n<")
    monitor.keys("4*0300\n{STEP}G ")
    assert monitor.peek(BKFLG) == 0x80
    assert monitor.word(SAVPC) == 0x0305
    monitor.keys("G ")
    assert monitor.word(SAVPC) == 0x0309
    monitor.keys("4G03")
    assert (monitor.peek(BKFLG), monitor.word(SAVPC)) == (0x00, 0x030C)
    monitor.clear_stream()
    monitor.keys("#?")
    assert [monitor.peek(BKS + i) for i in range(8)] == [0] * 8
    assert monitor.stream == "#>OFF\n<?>\n 0000 0000 0000 0000\n<"


def test_b_asks_again_for_a_bad_number_and_gives_up_on_a_bad_address(monitor):
    monitor.keys("B7X203G4\n")
    assert monitor.stream == "B>BRK/7?/X?/2=03G4 ERROR      \n\n<"
    assert [monitor.peek(BKS + i) for i in range(8)] == [0] * 8


@pytest.mark.parametrize("key, flag", [("V", REGF), ("Z", DISFLG), ("4", BKFLG)])
def test_toggles(monitor, key, flag):
    monitor.keys(key)
    assert monitor.peek(flag) == 0x80
    monitor.poke(flag, 0x01)
    monitor.keys(key)
    assert monitor.peek(flag) == 0x00
    assert monitor.stream == f"{key}>ON \n<{key}>OFF\n<"


def test_function_keys_call_their_hooks(monitor):
    monitor.load(KEYF1, [0x4C, 0x40, 0x03, 0x4C, 0x48, 0x03, 0x4C, 0x50, 0x03])
    output = label("OUTPUT")
    for addr, ch in ((0x0340, "1"), (0x0348, "2"), (0x0350, "3")):
        monitor.load(addr, [0xA9, ord(ch), 0x20, output & 0xFF, output >> 8, 0x60])
    monitor.keys("{F1}{F2}{F3}")
    assert monitor.stream == "[>1\n<]>2\n<^>3\n<"


def test_n_enters_the_assembler_socket(monitor):
    assert monitor.keys("N") == "no memory at D000"
    assert monitor.stream == "N>"


def test_an_unknown_key_resets_the_devices(monitor):
    monitor.poke(INFLG, ord("T"))
    monitor.poke(OUTFLG, ord("X"))
    monitor.keys("W")
    assert monitor.stream == "W>?\n<"
    assert (monitor.peek(INFLG), monitor.peek(OUTFLG)) == (0x0D, 0x0D)


def test_esc_in_a_dialogue_prints_the_pending_line_and_returns(monitor):
    monitor.poke(PRIFLG, 0x80)
    monitor.keys("M12{ESC}")
    assert monitor.stream == "M>=12 \n<"
    assert monitor.paper == ["<M>=12"]


def test_outall_to_p_prints_without_the_display_and_x_discards(monitor):
    monitor.poke(OUTFLG, ord("X"))
    monitor.call("OUTALL", a=ord("Q"), x=1, y=2)
    assert (monitor.stream, monitor.cpu.a, monitor.cpu.x, monitor.cpu.y) == ("", ord("Q"), 1, 2)
    monitor.poke(OUTFLG, ord("P"))
    monitor.poke(MONITOR_RAM["CURPOS"], 0)
    for ch in b"PRINTED":
        monitor.call("OUTALL", a=ch)
    monitor.call("OUTALL", a=0x0D)
    assert monitor.paper == ["PRINTED"]                     # forced on for each character
    assert monitor.peek(PRIFLG) == 0x00
    assert monitor.stream == ""


def test_the_user_output_device_gets_the_character_on_the_stack(monitor):
    # $0380: STA $0391 / PHP / PLA / STA $0392 / PLA / STA $0390 / RTS
    monitor.load(0x0380, [0x8D, 0x91, 0x03, 0x08, 0x68, 0x8D, 0x92, 0x03, 0x68, 0x8D, 0x90, 0x03, 0x60])
    monitor.load(UOUT, [0x80, 0x03])
    monitor.poke(OUTFLG, ord("U"))
    assert monitor.call("OUTALL", a=ord("K"), x=0x12, y=0x34) == "returned"
    assert monitor.memory(0x0390, 2) == [ord("K"), 0x55]
    assert monitor.peek(0x0392) & FLAG_C
    assert (monitor.cpu.x, monitor.cpu.y) == (0x12, 0x34)


def test_the_user_input_device_is_entered_with_c_set(monitor):
    # $0380: STA $0391 / PHP / PLA / STA $0392 / LDA #$4B / RTS
    monitor.load(0x0380, [0x8D, 0x91, 0x03, 0x08, 0x68, 0x8D, 0x92, 0x03, 0xA9, 0x4B, 0x60])
    monitor.load(UIN, [0x80, 0x03])
    monitor.poke(INFLG, ord("U"))
    assert monitor.call("INALL") == "returned"
    assert (monitor.cpu.a, monitor.peek(0x0391), monitor.peek(0x0392) & FLAG_C) == (0x4B, 0x55, FLAG_C)


def test_inall_from_the_terminal_reads_with_echo_and_rubout(monitor):
    monitor.call("INALL", keys="A", y=0)
    assert (monitor.cpu.a, monitor.stream) == (ord("A"), "A")


def test_a_real_irq_goes_to_irqv4_with_a_restored(monitor):
    # $0380: STA $0390 / RTI; the frame returns to the sentinel
    monitor.load(0x0380, [0x8D, 0x90, 0x03, 0x40])
    monitor.load(IRQV4, [0x80, 0x03])
    cpu = monitor.cpu
    cpu.sp = 0xFF
    for b in (SENTINEL >> 8, SENTINEL & 0xFF, 0x20):    # PC, then P with B clear
        monitor.poke(0x100 + cpu.sp, b)
        cpu.sp -= 1
    cpu.a, cpu.pc = 0x5A, label("IRQ")
    assert monitor.run() == "returned"
    assert (monitor.peek(0x0390), monitor.peek(SAVA)) == (0x5A, 0x5A)


def test_crlf_and_crck_on_tty_send_cr_lf_and_a_null(monitor):
    sent = []
    monitor.m.add_fetch_hook(label("OUTTTY"), lambda pc: sent.append(monitor.cpu.a) or False)
    board.set_switches(monitor.m, kb=False)
    monitor.call("CRLF")
    monitor.call("CRCK")
    assert sent == [0x0D, 0x0A, 0xFF] * 2
    monitor.poke(OUTFLG, ord("P"))
    sent.clear()
    monitor.call("CRLF")
    assert sent == []                                   # CR to the printer only, no LF


def test_rchek_on_tty_with_the_line_idle_returns(monitor):
    board.set_switches(monitor.m, kb=False)
    assert monitor.call("RCHEK", limit=100_000) == "returned"
