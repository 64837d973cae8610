"""The thermal printer mechanism on the system VIA, driven by a test ROM that prints as B4 says."""
import random

import pytest
from PIL import Image
from printer_rigs import (FONT, RESULT, RESULT_DONE, RESULT_DOWN, codes_job, feed_job, glyph_columns,
                          printer_machine, raw_job, text_job)

from aim65.devices.printer_font import UNRECOGNISED, Font, FontFinder, glyph_char, printed_char
from aim65.devices.printer_head import START_DELAY_US, STROBE_US
from aim65.devices.printer_paper import DOT_ROWS, Paper, PaperLine
from aim65.core.scheduler import NEVER

RUN_LIMIT = 20_000_000
TIMER_RUN = 1 + 255 * 1024 + 1          # a RIOT /1024 run of $FF, write to flag (riot6532.py)


def run(jobs, **options):
    machine, head = printer_machine(jobs, **options)
    assert machine.run(RUN_LIMIT) == "keywait"
    return machine, head


def motor_changes(machine):
    """Record every CB2 change of the system VIA as (cycle, level)."""
    changes = []
    machine.system_via.add_control_listener(
        lambda line, level, cycle: changes.append((cycle, level)) if line == "CB2" else None)
    return changes


def test_a_line_of_text_prints_with_the_font_and_reads_back():
    machine, head = run([text_job("PRINT AT 1.7 MS: OK")])
    assert machine.peek(RESULT) == RESULT_DONE
    assert len(head.lines) == 1
    line = head.lines[0]
    for i, char in enumerate("PRINT AT 1.7 MS: OK".ljust(20)):
        assert line.cell(i) == glyph_columns(char)
    assert not any(line.dot(x, r) for x in range(100) for r in (7, 8))     # the gap rows
    assert head.text() == "PRINT AT 1.7 MS: OK\n"


def test_the_line_takes_the_start_delay_and_90_strobes():
    machine, head = printer_machine([text_job("TIMING")])
    changes = motor_changes(machine)
    finished = []
    head.add_line_listener(lambda line, text: finished.append((machine.cycles, text)))
    assert machine.run(RUN_LIMIT) == "keywait"
    (on, low), (off, high) = changes
    assert (low, high) == (0, 1)
    # the ROM stops the motor after the 90th dot's 1.7 ms: within the 90th position
    last_edge = on + START_DELAY_US + STROBE_US + 89 * STROBE_US
    assert last_edge + 1700 < off < last_edge + STROBE_US
    assert finished == [(off, "TIMING")]               # the line is finished when the motor stops


def test_every_glyph_of_the_font():
    codes = list(range(64))
    lines = [codes[i:i + 20] + [0x20] * (20 - len(codes[i:i + 20])) for i in range(0, 64, 20)]
    machine, head = run([codes_job(c) for c in lines])
    assert head.text() == "".join("".join(glyph_char(c) for c in line).rstrip() + "\n" for line in lines)
    for line, paper_line in zip(lines, head.lines):
        for i, code in enumerate(line):
            assert paper_line.cell(i) == FONT[5 * code:5 * code + 5]


def test_codes_print_as_the_glyph_of_bits_0_to_5():
    codes = [0x01, 0x41, 0x81, 0xC1, 0x61, 0x21, 0x7F, 0x3F, 0x00, 0x40, 0x1B, 0x5B,
             0x60, 0x20, 0xE0, 0x2E, 0x6E, 0x0E, 0x4E, 0x9A]
    machine, head = run([codes_job(codes)])
    assert "".join(printed_char(c) for c in codes) == "AAAA!!??@@[[   ..NNZ"
    assert head.text() == "AAAA!!??@@[[   ..NNZ\n"


def expected_dot(k, element):
    """B4 in its own words: where element (0 = PB1 .. 9 = PA0) prints at dot k."""
    row, step = divmod(k, 10)
    left, right = 2 * element, 2 * element + 1
    if row % 2 == 0:                       # right to left: columns 5..1 of the right one, then of the left
        char = right if step < 5 else left
        column = 5 - step % 5
    else:                                  # left to right: columns 1..5 of the left one, then of the right
        char = left if step < 5 else right
        column = 1 + step % 5
    return char * 5 + column - 1, row


def element_pattern(element):
    """(port A, port B) with only `element` on."""
    bit = 1 << (9 - element)
    return bit & 0xFF, bit >> 8


def test_dot_order_of_both_pass_directions():
    rng = random.Random(65)
    chosen = [rng.randrange(10) for _ in range(90)]
    machine, head = run([raw_job([element_pattern(e) for e in chosen])])
    assert sorted(head.lines[0].dots()) == sorted(expected_dot(k, e) for k, e in enumerate(chosen))


@pytest.mark.parametrize("k, element, char, column, row", [
    (0, 0, 1, 5, 0),      # pass 0 starts at the right end of each pair: PB1 is over character 1
    (4, 0, 1, 1, 0),
    (5, 0, 0, 5, 0),
    (9, 9, 18, 1, 0),     # PA0's last dot of pass 0: the left column of character 18
    (10, 0, 0, 1, 1),     # pass 1 runs left to right
    (19, 9, 19, 5, 1),
    (24, 2, 5, 1, 2),     # PA7 prints characters 4 and 5
    (25, 2, 4, 5, 2),
    (66, 8, 16, 4, 6),    # PA1: characters 16 and 17
])
def test_single_dots_land_where_b4_says(k, element, char, column, row):
    patterns = [(0, 0)] * 90
    patterns[k] = element_pattern(element)
    machine, head = run([raw_job(patterns)])
    assert head.lines[0].dots() == [(char * 5 + column - 1, row)]


def test_all_elements_at_once_print_a_full_row():
    patterns = [(0, 0)] * 90
    patterns[30] = (0xFF, 0x03)           # pass 3, step 0: the left column of every left character
    patterns[40] = (0xFF, 0x03)           # pass 4, step 0: the right column of every right character
    machine, head = run([raw_job(patterns)])
    expected = [(10 * e, 3) for e in range(10)] + [(10 * e + 9, 4) for e in range(10)]
    assert head.lines[0].dots() == sorted(expected)


@pytest.mark.parametrize("strobe_us", [1850, 2100, 2500])
def test_strobe_periods_the_rom_follows(strobe_us):
    machine, head = run([text_job("0123456789 ABCDEFGHI"), text_job("STROBE OK")], strobe_us=strobe_us)
    assert head.text() == "0123456789 ABCDEFGHI\nSTROBE OK\n"


@pytest.mark.parametrize("strobe_us", [1800, 1750, 1600])
def test_a_strobe_too_fast_for_the_rom_loses_dots(strobe_us):
    # B4: each dot fires 1.7 ms and the next edge is waited for only after that
    machine, head = run([text_job("0123456789 ABCDEFGHI"), text_job("STROBE OK")], strobe_us=strobe_us)
    assert machine.peek(RESULT) == RESULT_DONE      # the mechanism runs on: the ROM finishes
    first = head.paper.line_text(head.lines[0])
    assert first != "0123456789 ABCDEFGHI"
    assert first.count(UNRECOGNISED) >= 10
    assert "STROBE OK" not in head.text()


def test_printer_switched_off_gives_the_rom_time_out():
    machine, head = printer_machine([text_job("NEVER PRINTED")], powered=False)
    changes = motor_changes(machine)
    assert machine.run(RUN_LIMIT) == "keywait"
    assert machine.peek(RESULT) == RESULT_DOWN
    assert head.lines == [] and head.text() == ""
    (on, low), (off, high) = changes
    assert (low, high) == (0, 1)
    assert 2 * TIMER_RUN < off - on < 2 * TIMER_RUN + 100          # two timer runs: about 522 ms


@pytest.mark.parametrize("delay_us, result", [(500_000, RESULT_DONE), (530_000, RESULT_DOWN)])
def test_start_delay_the_rom_tolerates(delay_us, result):
    machine, head = run([text_job("LATE START")], start_delay_us=delay_us)
    assert machine.peek(RESULT) == result
    assert head.text() == ("LATE START\n" if result == RESULT_DONE else "")


def test_switching_the_printer_on_again():
    machine, head = printer_machine([text_job("FIRST")])
    head.powered = False
    assert machine.run(RUN_LIMIT) == "keywait" and machine.peek(RESULT) == RESULT_DOWN
    head.powered = True
    machine.reset()
    assert machine.run(RUN_LIMIT) == "keywait" and machine.peek(RESULT) == RESULT_DONE
    assert head.text() == "FIRST\n"


def test_paper_feed_is_a_line_cycle_without_dots():
    machine, head = printer_machine([text_job("ABOVE"), feed_job(), feed_job(), text_job("BELOW")])
    changes = motor_changes(machine)
    assert machine.run(RUN_LIMIT) == "keywait"
    assert head.text() == "ABOVE\n\n\nBELOW\n"
    assert head.lines[1].blank and head.lines[2].blank
    on, off = changes[2][0], changes[3][0]                      # the first feed
    assert changes[2][1] == 0 and START_DELAY_US + 90 * STROBE_US < off - on < START_DELAY_US + 91 * STROBE_US


def test_switching_off_mid_line_keeps_what_was_printed():
    machine, head = printer_machine([text_job("HALF A LINE")])
    assert machine.run(START_DELAY_US + 48 * STROBE_US) == "limit"    # in pass 4
    head.powered = False
    assert machine.system_via.control_level("CB1") == 1 and machine.system_via.control_level("CA1") == 0
    assert len(head.lines) == 1 and not head.printing
    line = head.lines[0]
    assert any(line.dot(x, 3) for x in range(100)) and not any(line.dot(x, 5) for x in range(100))
    assert machine.scheduler.next_event() == NEVER


def test_nothing_is_scheduled_while_the_motor_is_off():
    machine, head = run([text_job("IDLE AFTER")])
    assert not head.printing
    assert machine.scheduler.next_event() == NEVER
    machine.system_via.write(0x1, 0xFF)      # elements on with the motor off: nothing printed
    assert len(head.lines) == 1 and head.text() == "IDLE AFTER\n"


def test_listener_gets_each_line_as_it_is_printed():
    seen = []
    machine, head = printer_machine([text_job("ONE"), feed_job(), text_job("THREE")])
    head.add_line_listener(lambda line, text: seen.append((text, len(head.lines), line is head.lines[-1])))
    assert machine.run(RUN_LIMIT) == "keywait"
    assert seen == [("ONE", 1, True), ("", 2, True), ("THREE", 3, True)]


def test_without_a_font_printed_cells_are_unrecognised():
    machine, head = run([text_job("NO FONT")], font_from_image=False)
    assert head.text() == UNRECOGNISED * 2 + " " + UNRECOGNISED * 4 + "\n"


def test_an_explicit_font_table_reads_the_paper():
    machine, head = run([text_job("GIVEN FONT")], font_from_image=False, font=FONT)
    assert head.text() == "GIVEN FONT\n"


def test_the_font_is_found_in_the_image_where_the_firmware_keeps_it():
    machine, head = run([text_job("FIND IT")])
    assert head.text() == "FIND IT\n"
    font = head.paper.font
    assert font.table == FONT
    assert bytes(machine.peek(0xE000 + font.origin + i) for i in range(320)) == FONT


def test_the_png_shows_the_dots(tmp_path):
    machine, head = run([text_job("PNG: DOTS 5X7"), feed_job(), text_job("#$%&'()*+,-./")])
    path = tmp_path / "tape.png"
    head.png(path)
    image = Image.open(path).convert("L")
    # 4 px per dot: 4 + 20 x 5 + 19 + 4 dots wide, 2 + 3 x 9 + 2 dots high
    assert image.size == Paper.picture_size(3) == (127 * 4, 31 * 4)
    for n, line in enumerate(head.lines):
        for x in range(100):
            for r in range(DOT_ROWS):
                left, top, right, bottom = Paper.dot_box(n, x, r)
                centre = image.getpixel(((left + right) // 2, (top + bottom) // 2))
                assert (centre < 100) if line.dot(x, r) else (centre == 255), (n, x, r)
    assert len(head.lines[0].dots()) > 100
    assert image.getpixel((0, 0)) == 255 and image.getpixel((image.width - 1, image.height - 1)) == 255


# -- the paper and the font on their own ----------------------------------------------------------

def line_of(text, font=FONT):
    line = PaperLine()
    for i, char in enumerate(text):
        code = ord(char) & 0x3F
        for c in range(5):
            for r in range(7):
                if font[5 * code + c] >> r & 1:
                    line.set_dot(5 * i + c, r)
    return line


def test_finder_locates_the_table_among_other_bytes():
    rng = random.Random(6502)
    image = bytearray(rng.randrange(256) for _ in range(8192))
    image[0x1234:0x1234 + 320] = FONT
    image[0x0100:0x0100 + 40] = FONT[5 * 0x21:5 * 0x21 + 40]     # a stray copy of some glyphs
    paper = Paper(image=bytes(image))
    paper.add(line_of("BASIC V1.1 (C) 1978"))
    assert paper.text() == "BASIC V1.1 (C) 1978\n"
    assert paper.font.origin == 0x1234


def test_finder_votes_without_a_plausible_table():
    font = bytearray(FONT)
    font[5 * 0x20:5 * 0x21] = b"\x7f" * 5                         # a non-blank space: not plausible
    image = bytes(1000) + bytes(font) + bytes(1000)
    assert FontFinder(image).plausible_bases() == []
    found = FontFinder(image).locate([FONT[5 * 1:5 * 2], FONT[5 * 2:5 * 3], FONT[5 * 0x31:5 * 0x32]])
    assert found.origin == 1000


def test_a_cell_that_matches_no_glyph_is_unrecognised():
    paper = Paper(font=Font(FONT))
    line = line_of("A B")
    line.set_dot(14, 0)                                          # B with an extra dot
    line.set_dot(20, 8)                                          # a dot in the gap rows
    paper.add(line)
    assert paper.text() == "A " + UNRECOGNISED + " " + UNRECOGNISED + "\n"
