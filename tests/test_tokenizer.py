"""The host-side tokeniser and lister against the spec's worked examples and the transcripts."""
import pytest

from basic.conformance import conformance_dir
from basic.lister import expand, list_line, list_output, list_program, program_lines
from basic.tokenizer import (KEYWORDS, TOKEN, TXTTAB, BasicError, Program, build_program, crunch,
                             edit_line, parse_line, tokenize_line)


def hexbytes(text):
    return bytes.fromhex(text)


# ---------------------------------------------------------------- crunch rules (section 8)


def test_worked_dump_of_section_5():
    image = build_program("10 FORI=1TO9:PRINT I;:NEXT")
    assert image.data == hexbytes("24 02 0A 00 81 49 AC 31 9E 39 3A 97 20 49 3B 3A 82 00 00 00")
    assert image.txttab == TXTTAB == 0x0212
    assert image.vartab == image.arytab == image.strend == 0x0226


def test_data_is_verbatim_up_to_colon():
    assert crunch("DATA TO,\"TO\":REM") == hexbytes("83 20 54 4F 2C 22 54 4F 22 3A 8E")
    assert crunch('DATA "A:TO":TO') == b"\x83" + b' "A:TO":' + b"\x9e"


def test_rem_and_quotes_are_verbatim():
    assert crunch("REM TO PRINT") == b"\x8e" + b" TO PRINT"
    assert crunch('PRINT "TO":TO') == b"\x97" + b' "TO":' + b"\x9e"
    assert crunch('PRINT "OPEN TO') == b"\x97" + b' "OPEN TO'
    assert crunch('?"A"') == b'\x97"A"'


@pytest.mark.parametrize("text,expected", [
    ("TOTAL", "9E 54 41 4C"),
    ("DONE", "44 90 45"),
    ("FORI=1TO9", "81 49 AC 31 9E 39"),
    ("SCORE=5", "53 43 AA 45 AC 35"),
    (">=", "AB AC"),
    ("<>", "AD AB"),
    ("1E-5", "31 45 A5 35"),
    ("GO TO 40", "C5 20 9E 20 34 30"),
    ("GOTO", "88"),
    ("GOSUB", "8C"),
    ("INT(X)", "AF 28 58 29"),
    ("TAN(X)", "BA 28 58 29"),
    ("TAB(3)", "9D 33 29"),
    ("A$=LEFT$(B$,2)", "41 24 AC C2 28 42 24 2C 32 29"),
    ("print 1", "70 72 69 6E 74 20 31"),
    ("P RINT", "50 20 52 AF"),
    ("A!B", "41 21 42"),
])
def test_keyword_matching(text, expected):
    assert crunch(text) == hexbytes(expected)


def test_every_keyword_crunches_to_its_token():
    for index, word in enumerate(KEYWORDS):
        if word == "GO":
            continue                      # "GO" alone: GOTO/GOSUB come first but do not match
        assert crunch(word) == bytes([0x80 + index]), word
    assert crunch("GO") == bytes([TOKEN["GO"]])
    assert TOKEN["GO"] == 0xC5 and TOKEN["MID$"] == 0xC4 and TOKEN["END"] == 0x80


# ---------------------------------------------------------------- line numbers and the editor


def test_line_numbers():
    assert parse_line("0 END") == (0, b"\x80")
    assert parse_line("63999 END") == (63999, b"\x80")
    assert parse_line("  1 0   PRINT") == (10, b"\x97")
    assert parse_line("10PRINT") == (10, b"\x97")
    assert parse_line("PRINT 1") == (None, b"\x97 1")
    assert parse_line("   ") == (None, b"")
    assert parse_line("10") == (10, b"")
    for bad in ("64000 REM", "65535 REM", "99999", "640000"):
        with pytest.raises(BasicError) as exc:
            parse_line(bad)
        assert exc.value.error == "?SN ERROR"


def test_line_editor_rules():
    assert edit_line('PRINT "ABX\x7fC"') == 'PRINT "ABC"'
    assert edit_line('PRINT "CANCEL@') == ""
    assert edit_line("AB@CD") == "CD"
    assert edit_line("A\tB\x07C}~\u00e9") == "AB\x07C"
    assert edit_line("\x7fX") == "X"
    long = 'PRINT "' + "Y" * 80 + '"'
    assert edit_line(long) == long[:71]
    number, text = parse_line("10 " + "A" * 100)
    assert len(text) == 71 - 3


def test_stored_spaces_after_number_dropped_rest_kept():
    assert tokenize_line("  15  PRINT  \"X\" ") == b"\x0f\x00" + b'\x97  "X" ' + b"\x00"


# ---------------------------------------------------------------- whole programs


def test_program_sorted_replaced_deleted():
    image = build_program(["30 END", "10 PRINT 1", "20 STOP", "10 PRINT 2", "20", "", "5 REM"])
    assert [n for n, _ in image.lines] == [5, 10, 30]
    assert program_lines(image) == [(5, b"\x8e"), (10, b"\x97 2"), (30, b"\x80")]
    # the links chain to the final 00 00
    data = image.data
    addr = TXTTAB
    for _ in range(3):
        off = addr - TXTTAB
        addr = data[off] | data[off + 1] << 8
    assert data[addr - TXTTAB:] == b"\x00\x00"
    assert image.vartab == TXTTAB + len(data) == addr + 2


def test_empty_program_and_pointers():
    image = build_program("", memsiz=0x1000)
    assert image.data == b"\x00\x00"
    assert image.pointers == {"TXTTAB": 0x212, "VARTAB": 0x214, "ARYTAB": 0x214, "STREND": 0x214,
                              "DATPTR": 0x211, "FRETOP": 0x1000, "MEMSIZ": 0x1000}
    zp = image.zero_page()
    assert (zp[0x73], zp[0x74], zp[0x75], zp[0x76]) == (0x12, 0x02, 0x14, 0x02)
    assert image.memory()[0x211] == 0 and image.memory()[0x212] == 0


def test_direct_lines_and_errors_carry_basic_text():
    with pytest.raises(BasicError) as exc:
        build_program("10 END\nPRINT 1\n")
    assert exc.value.error == "direct-mode line"
    assert build_program("10 END\nPRINT 1\n", direct="ignore").lines == [(10, b"\x80")]
    with pytest.raises(BasicError, match=r"\?SN ERROR"):
        build_program("10 END\n64000 END\n")


def test_out_of_memory():
    program = Program(memsiz=0x0220)
    program.enter("1 REM")                               # 6 bytes + 2: fits
    with pytest.raises(BasicError) as exc:
        program.enter("2 REM ABCDEFGH")
    assert exc.value.error == "?OM ERROR"
    assert list(program.lines) == [1]


# ---------------------------------------------------------------- lister


def test_list_format():
    assert list_line(10, crunch("FORI=1TO9:PRINT I;:NEXT")) == " 10 FORI=1TO9:PRINT I;:NEXT"
    assert expand(crunch('?"Q"')) == 'PRINT"Q"'
    assert expand(bytes([0xC6, 0x41])) == "FA"


@pytest.mark.parametrize("line", [
    "10 FORI=1TO9:PRINT I;:NEXT", "20 GO TO 40", '50 DATA TO,"TO":REM X', "40 REM TOTAL DONE",
    "60 IFX=1THEN20", '70 A$=MID$("ABC",2,1)+CHR$(65):B=SQR(2)^2<>2 AND NOT 0 OR -1',
    "80 print lowercase", "90 POKE 40960,K:WAIT 40960,16",
])
def test_round_trip(line):
    image = build_program(line)
    assert list_program(image) == [" " + line]
    assert crunch(expand(image.lines[0][1])) == image.lines[0][1]


def test_list_output_range_sends_crlf_of_next_line():
    image = build_program("10 A=1\n20 B=2\n30 C=3")
    memory = bytearray(0x1000)
    memory[TXTTAB:TXTTAB + len(image.data)] = image.data
    assert list_output(memory) == "\r\n 10 A=1\r\n 20 B=2\r\n 30 C=3"
    assert list_output(memory, first=20, last=20) == "\r\n 20 B=2\r\n"
    assert list_output(memory, first=25) == "\r\n 30 C=3"
    assert list_program(image.data, TXTTAB, base=TXTTAB) == [" 10 A=1", " 20 B=2", " 30 C=3"]


def test_list_forms_transcript():
    """Enter the program lines of list_forms.keys; the final LIST must match the genuine ROM."""
    keys = (conformance_dir() / "list_forms.keys").read_text().split("\n")[2:]
    out = (conformance_dir() / "list_forms.out").read_text()
    program = Program()
    for typed in keys:
        number, _ = parse_line(typed)
        if number is not None:
            program.enter(typed)
    image = program.image()
    final = out[out.rindex("LIST\n") + len("LIST\n"):]
    assert list_output(image.data, TXTTAB, base=TXTTAB).replace("\r\n", "\n") == final.rstrip("\n")


def test_tokenizer_quirks_listing():
    out = (conformance_dir() / "tokenizer_quirks.out").read_text()
    image = build_program("10 IFX=1THEN20\n20 PRINT \"OK\"")
    assert "\n".join(list_program(image)) in out


def test_command_line_dump(tmp_path, capsys):
    from basic.tokenizer import main
    prog = tmp_path / "p.bas"
    prog.write_text("20 END\n10 ?1\n")
    assert main([str(prog)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "$0212    10: 19 02 0A 00 97 31 00"
    assert out[1] == "$0219    20: 1F 02 14 00 80 00"
    assert out[2].startswith("TXTTAB=$0212 VARTAB=$0221")
    prog.write_text("64000 END\n")
    assert main([str(prog)]) == 1


def test_list_through_a_peek_function():
    image = build_program("10 A=1\n20 ?A")
    memory = image.memory()
    assert list_program(memory.__getitem__) == [" 10 A=1", " 20 PRINTA"]
