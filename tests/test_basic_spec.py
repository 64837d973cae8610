"""QA of our BASIC against its specification, through the whole machine.

Every case types keys into BASIC from its cold start (`run_case`) and compares the whole
transcript with text derived by hand from ../shared/reference/aim65-basic.md and
aim65-basic-math.md (the math file wins where they differ). The conformance transcripts
are only a sample; these cases use other values and programs for the same rules.

Transcript format (as in the conformance folder): CR is a newline, a PSLS rubout is '\\b'.
A case is a list of steps (typed line, what follows its echo) or (typed, echo, output).
Genuine BASIC bugs are listed in basic/src/KNOWN_BUGS.md and marked xfail(strict).

AIM65_QA_BASIC_SRC=<dir> runs the cases on a BASIC assembled from another source folder.
Typing costs about 9 ms of CPU per key (the monitor's debounce), so the cases are grouped and
kept short: the file needs about 25 s of CPU time.
"""
from __future__ import annotations

import difflib
import os
from pathlib import Path

import pytest

from basic.session import run_case

if os.environ.get("AIM65_QA_BASIC_SRC"):
    import basic.build as _build
    from aim65.firmware.assemble import assemble

    _rom = assemble(Path(os.environ["AIM65_QA_BASIC_SRC"]), "basic.oph", _build.ORIGIN, _build.SIZE, "basic")
    _build.basic_rom = lambda: _rom

MAX_CYCLES = 60_000_000


def bug(title: str):
    return pytest.mark.xfail(strict=True, reason=f"KNOWN_BUGS.md: {title}")


def header(mem: str = "", width: str = "", free: int = 3566) -> str:
    return f"\nMEMORY SIZE? {mem}\nWIDTH? {width}\n\n {free} BYTES FREE\n\n  AIM 65 BASIC V1.1\n\n"


def run(keys: str, ram_kib: int = 4) -> str:
    transcript, reason = run_case(keys, ram_kib=ram_kib, max_cycles=MAX_CYCLES)
    assert reason == "keywait", transcript[-300:]
    return transcript


def same(got: str, want: str) -> None:
    if got != want:
        diff = difflib.unified_diff([repr(x) for x in want.split("\n")], [repr(x) for x in got.split("\n")],
                                    "expected", "ours", lineterm="", n=2)
        pytest.fail("transcript differs:\n" + "\n".join(diff), pytrace=False)


def check(steps, mem: str = "", width: str = "", free: int = 3566, ram_kib: int = 4) -> None:
    keys = f"{mem}\n{width}\n"
    want = header(mem, width, free)
    for step in steps:
        typed, out = step[0], step[-1]
        if len(step) == 2 and typed.startswith("PRINT ") and "PRINT" not in typed[5:]:
            typed = "?" + typed[6:]   # the same statement (section 8 rule 6), 5 keys fewer to type
        if len(step) == 3:
            echo = step[1]
        else:
            assert len(typed) <= 71, f"typed line over 71 characters: {typed!r}"
            echo = typed + "\n"
        keys += typed + "\n"
        want += echo + out
    same(run(keys, ram_kib), want)


def D(text: str) -> str:
    """Output of a PRINT that ends its line, then the prompt's CR LF."""
    return text + "\n\n"


def S(text: str) -> str:
    """Output that does not end its line (trailing ; or LIST), then the prompt's CR LF."""
    return text + "\n"


def E(code: str, line: int | None = None) -> str:
    if line is None:
        return f"\n?{code} ERROR\n"
    return f"\n?{code} ERROR IN  {line}\n"


def nums(*values) -> str:
    """PRINT v;v;... of small values that fit a line: ' 1  2 -3 '."""
    return "".join((f" {v} " if not str(v).startswith("-") else f"{v} ") for v in values)


W255 = {"width": "255"}   # memory dumps on one logical line

# ---- 2. cold start dialogue ----------------------------------------------------------------


def test_memory_size_and_width_answers():
    check([("PRINT FRE(0);PEEK(18);PEEK(19)", D(nums(2468, 16, 10)))], mem="3000", width="16", free=2470)


def test_width_255_and_rejected_answers():
    keys = "\n15\n256\n255\nPRINT PEEK(18);PEEK(19)\n"
    want = ("\nMEMORY SIZE? \nWIDTH? 15\nWIDTH? 256\nWIDTH? 255\n"
            "\n 3566 BYTES FREE\n\n  AIM 65 BASIC V1.1\n\n"
            "PRINT PEEK(18);PEEK(19)\n" + D(nums(255, 250)))
    same(run(keys), want)


def test_memory_probe_8k_and_memsize_given():
    check([("PRINT FRE(0)", D(nums(7660)))], free=7662, ram_kib=8)
    check([("PRINT FRE(0)", D(nums(1000 - 532)))], mem="1000", free=470)


def test_fre_is_signed_with_40k():
    check([("PRINT FRE(0);FRE(\"\")", D("-25108 -25108 "))], free=40430, ram_kib=40)


def test_width_25_comma_limit_20():
    check([("PRINT \"A\",\"B\",\"C\",\"D\"", D("A         B         C\nD")),
           ("PRINT PEEK(18);PEEK(19)", D(nums(25, 20)))], width="25")


def test_width_40_zones():
    check([("PRINT 1,2,3,4,5", D("".join(f" {n} " + " " * 7 for n in range(1, 5)) + "\n 5 ")),
           ("PRINT \"ABCDEFGHIJKLMNOPQRSTUVWXYZABCDEFGHIJKLMN\";1",
            D("ABCDEFGHIJKLMNOPQRSTUVWXYZABCDEFGHIJKLMN\n 1 "))],
          width="40")

# ---- 3. prompt, direct mode ----------------------------------------------------------------


def test_empty_line_and_direct_stop_end():
    check([("", ""),
           ("STOP", "\n BREAK\n"),
           ("END", "\n"),
           ("PRINT 2:END:PRINT 3", D(" 2 "))])

# ---- 5. program storage, 7/8 tokens ------------------------------------------------------

TOKENS = {w: 0x80 + i for i, w in enumerate(
    "END FOR NEXT DATA INPUT DIM READ LET GOTO RUN IF RESTORE GOSUB RETURN REM STOP ON NULL WAIT LOAD SAVE "
    "DEF POKE PRINT CONT LIST CLEAR GET NEW TAB( TO FN SPC( THEN NOT STEP + - * / ^ AND OR > = < SGN INT ABS "
    "USR FRE POS SQR RND LOG EXP COS SIN TAN ATN PEEK LEN STR$ VAL ASC CHR$ LEFT$ RIGHT$ MID$ GO".split())}


def crunched(*parts) -> list[int]:
    out: list[int] = []
    for p in parts:
        out += [TOKENS[p]] if p in TOKENS else list(p.encode())
    return out


def program_image(lines) -> list[list[int]]:
    """Bytes of each stored line (link, number, text, 0) for lines starting at TXTTAB=$0212."""
    addr, out = 0x212, []
    for num, body in lines:
        nxt = addr + 4 + len(body) + 1
        out.append([nxt & 255, nxt >> 8, num & 255, num >> 8] + body + [0])
        addr = nxt
    return out


ALL_TOKEN_LINES = [
    (10, "ENDFORNEXTINPUTDIMREADLETGOTORUNIFRESTOREGOSUBRETURNSTOPON",
     "END FOR NEXT INPUT DIM READ LET GOTO RUN IF RESTORE GOSUB RETURN STOP ON"),
    (20, "NULLWAITLOADSAVEDEFPOKEPRINTCONTLISTCLEARGETNEW",
     "NULL WAIT LOAD SAVE DEF POKE PRINT CONT LIST CLEAR GET NEW"),
    (25, "TAB(TOFNSPC(THENNOTSTEP", "TAB( TO FN SPC( THEN NOT STEP"),
    (30, "+-*/^ANDOR>=<SGNINTABSUSRFREPOSSQRRNDLOGEXPCOSSINTANATN",
     "+ - * / ^ AND OR > = < SGN INT ABS USR FRE POS SQR RND LOG EXP COS SIN TAN ATN"),
    (40, "PEEKLENSTR$VALASCCHR$LEFT$RIGHT$MID$GO?",
     "PEEK LEN STR$ VAL ASC CHR$ LEFT$ RIGHT$ MID$ GO PRINT"),
    (50, "TOTAL DONE:DATA TO,\"TO\":REM FOR", None),
    (60, "X=1E-5:Y=\"PRINT\"", None),
]


def test_every_token_in_program_bytes():
    bodies = {
        50: crunched("TO", "TAL D", "ON", "E:", "DATA", " TO,\"TO\":", "REM", " FOR"),
        60: crunched("X", "=", "1E", "-", "5:Y", "=", "\"PRINT\""),
    }
    lines = []
    for num, text, toks in ALL_TOKEN_LINES:
        lines.append((num, bodies[num] if toks is None else [TOKENS[t] for t in toks.split()]))
    image = program_image(lines)
    dump = [("100 P=530:FOR L=1 TO 7:N=PEEK(P)+256*PEEK(P+1)", ""),
            ("110 FOR A=P TO N-1:PRINT PEEK(A);:NEXT:PRINT:P=N:NEXT", "")]
    want = "".join("".join(f" {b} " for b in line) + "\n" for line in image)
    listed = "".join(f"\n {n} {(t.replace('?', 'PRINT'))}" for n, t, _ in ALL_TOKEN_LINES)
    check([(f"{n} {t}", "") for n, t, _ in ALL_TOKEN_LINES] + dump
          + [("RUN 100", S(want)), ("LIST -60", D(listed))], **W255)


def test_line_storage_order_replace_delete_and_vartab():
    image = program_image([(5, crunched("PRINT", " 1")), (7, crunched("GO", " ", "TO", " 5")),
                           (9, crunched("REM"))])
    flat = [b for line in image for b in line] + [0, 0]
    vartab = 0x212 + len(flat)
    check([("9 REM", ""), ("7 PRINT 7", ""), ("5 PRINT 1", ""), ("7  GO TO 5", ""), ("8", ""), ("99", ""),
           (f"FOR I=530 TO {vartab - 1}:PRINT PEEK(I);:NEXT", S("".join(f" {b} " for b in flat))),
           ("PRINT PEEK(117)+256*PEEK(118)", D(nums(vartab)))], **W255)


def test_line_numbers_0_and_63999_and_64000():
    check([("0 PRINT \"Z\"", ""), ("63999 PRINT \"T\"", ""), ("64000 REM", E("SN")), ("65535 REM", E("SN")),
           ("6400 REM", ""), ("LIST", S("\n 0 PRINT \"Z\"\n 6400 REM\n 63999 PRINT \"T\"")),
           ("RUN", D("Z\nT")), ("63999 X=1/0", ""), ("RUN", "Z\n" + E("/0", 63999)),
           ("0 X=1/0", ""), ("RUN", E("/0", 0))])


def test_entering_a_line_clears_variables_and_cont():
    check([("10 STOP", ""), ("20 PRINT \"AFTER\"", ""), ("A=5", "\n"), ("RUN", "\n BREAK IN  10\n"),
           ("PRINT A", D(nums(0))), ("CONT", D("AFTER")),
           ("RUN", "\n BREAK IN  10\n"), ("30 REM", ""), ("CONT", E("CN")), ("B=7:30", E("SN")),
           ("B=7", "\n"), ("30", ""), ("PRINT B", D(nums(0)))])

# ---- 6. variables, arrays, strings in memory ---------------------------------------------


def test_variable_storage_formats():
    # VARTAB = $0214 with no program. Names: real A, real AB (ABC), string C$, integer D%
    check([("A=10:ABC=-.5:C$=\"HI\":D%=-2:E%=300", "\n"),
           ("P=PEEK(117)+256*PEEK(118):FOR I=0 TO 34:PRINT PEEK(P+I);:NEXT",
            S(nums(65, 0, 132, 32, 0, 0, 0, 65, 66, 128, 128, 0, 0, 0, 67, 128, 2, 254, 15, 0, 0,
                   196, 128, 255, 254, 0, 0, 0, 197, 128, 1, 44, 0, 0, 0))),
           ("PRINT PEEK(117);PEEK(118);PEEK(119);PEEK(120)", D(nums(20, 2, 20 + 7 * 7, 2)))], **W255)


def test_string_literal_in_program_points_into_program():
    # 10 A$="HELLO": link, number, then A $ = " at $0216..$0219, H at $021A; VARTAB = $0223
    check([("10 A$=\"HELLO\"", ""), ("RUN", "\n"),
           ("PRINT PEEK(117);PEEK(118)", D(nums(35, 2))),
           ("FOR I=547 TO 551:PRINT PEEK(I);:NEXT", S(nums(65, 128, 5, 26, 2)))], **W255)


def test_fn_variable_storage():
    # 10 DEF FNA(X)=X*2: the body starts at $021E, VARTAB = $0224; the FN entry (C1 00) first,
    # then X; its 5th value byte is the body's first character
    check([("10 DEF FNA(X)=X*2", ""), ("RUN", "\n"),
           ("P=PEEK(117)+256*PEEK(118):FOR I=0 TO 8:PRINT PEEK(P+I);:NEXT",
            S(nums(193, 0, 30, 2, 45, 2, 88, 88, 0))),
           ("PRINT PEEK(P+4)+256*PEEK(P+5)-P", D(nums(9)))], **W255)


def test_array_header_and_layout():
    # DIM A(2,3): name, size 9+60=69, 2 dims, last dimension (4) stored first, hi/lo
    check([("P=0:I=0:DIM A(2,3):A(1,0)=1:A(0,1)=.5", "\n"),
           ("P=PEEK(119)+256*PEEK(120):FOR I=0 TO 8:PRINT PEEK(P+I);:NEXT",
            S(nums(65, 0, 69, 0, 2, 0, 4, 0, 3))),
           ("PRINT PEEK(P+9);PEEK(P+14);PEEK(P+24)", D(nums(0, 129, 128))),
           ("PRINT PEEK(121)+256*PEEK(122)-P", D(nums(69)))], **W255)


def test_array_sizes_by_type_and_auto_dim():
    check([("P=0:I=0:DIM B%(4),C$(1,1)", "\n"),
           ("P=PEEK(119)+256*PEEK(120):FOR I=0 TO 4:PRINT PEEK(P+I);:NEXT", S(nums(194, 128, 17, 0, 1))),
           ("P=P+17:FOR I=0 TO 4:PRINT PEEK(P+I);:NEXT", S(nums(67, 128, 21, 0, 2))),
           ("Q%(3)=1:R(1,1)=1:P=P+21:PRINT PEEK(P+2);PEEK(P+3);PEEK(P+5);PEEK(P+6)", D(nums(29, 0, 0, 11))),
           ("P=P+29:PRINT PEEK(P+2);PEEK(P+3);PEEK(P+4)", D(nums(102, 2, 2))),
           ("B%(2)=-3:P=PEEK(119)+256*PEEK(120)+7:PRINT PEEK(P+4);PEEK(P+5)", D(nums(255, 253)))], **W255)


def test_fre_after_dim_and_variables():
    check([("PRINT FRE(0)", D(nums(3564))), ("DIM Z(500):PRINT FRE(0)", D(nums(3564 - 2512))),
           ("CLEAR:A=1:PRINT FRE(0)", D(nums(3557))), ("CLEAR:A$=\"HI\":PRINT FRE(0)", D(nums(3555)))])


def test_array_errors():
    check([("DIM A(5):DIM A(5)", E("DD")), ("CLEAR:X(1)=1:DIM X(3)", E("DD")),
           ("DIM C(2,2):C(2,2)=5:PRINT C(2,2)", D(nums(5))), ("PRINT C(3,0)", E("BS")),
           ("PRINT C(1)", E("BS")),
           ("PRINT C(-1,0)", E("FC")), ("PRINT C(32768,0)", E("FC")), ("DIM D(-1)", E("FC")),
           ("DIM E(0):E(0)=4:PRINT E(0)", D(nums(4))), ("E(1)=1", E("BS")),
           ("N=3:DIM F(N*2):F(6)=1:PRINT F(6)", D(nums(1))), ("F(7)=1", E("BS")),
           ("G(10)=2:PRINT G(10);G(0)", D(nums(2, 0))), ("H(1)=1:PRINT H(1,1)", E("BS")),
           ("K(2,10)=3:PRINT K(2,10);K(10,10)", D(nums(3, 0))), ("K(11,0)=1", E("BS")),
           ("DIM Z(1000)", E("OM")), ("PRINT C(1.9,2.9)", D(nums(0)))])


def test_variable_names_two_chars_and_undefined():
    check([("ABC=1:ABD=2:PRINT ABC;AB", D(nums(2, 2))), ("PRINT QQ;QQ$;\"|\";QQ%", D(" 0 | 0 ")),
           ("A1=3:A2=4:PRINT A1+A2", D(nums(7))), ("A$=\"S\":A=1:A%=2:PRINT A$;A;A%", D("S 1  2 "))])

# ---- 9/11. PRINT and number formatting ----------------------------------------------------


def test_fout_fixed_and_scientific_thresholds():
    check([("PRINT 1E8;123.456;-123.456", D(" 100000000  123.456 \n-123.456 ")),
           ("PRINT .05;.005;.0125;1/8", D(" .05  5E-03  .0125 \n .125 ")),
           ("PRINT 2E-20;1.5E30;-1E-5", D(" 2E-20  1.5E+30 \n-1E-05 ")),
           ("PRINT 1E38;255/256", D(" 1E+38  .99609375 ")),
           ("PRINT 3/1024;99999999.95", D(" 2.9296875E-03 \n 100000000 ")),
           ("PRINT 999999999.5;999999999+.25", D(" 1E+09  999999999 ")),
           ("PRINT -0;-1*0;0*-1", D(nums(0, 0, 0))),
           ("PRINT 1.70141183E38", D(" 1.70141183E+38 ")),
           ("PRINT 3E-39;.0123456789", D(" 3.00000001E-39 \n .0123456789 "))])


def test_str_dollar_formats():
    check([("PRINT STR$(0);\"|\";STR$(.5);\"|\";STR$(-.25)", D(" 0| .5|-.25")),
           ("PRINT LEN(STR$(123));LEN(STR$(-1E-20))", D(nums(4, 6))),
           ("PRINT VAL(STR$(1/3))", D(" .333333333 "))])


def test_fin_exponents_and_val():
    check([("PRINT 1E-100;1E005;1E+2", D(" 0  100000  100 ")),
           ("PRINT 0E100", E("OV")), ("PRINT 1E39", E("OV")), ("PRINT 1.70141184E38", E("OV")),
           ("PRINT 2.25.75;2.5E-3", D(" 2.25  .75  2.5E-03 ")),
           ("PRINT VAL(\"  -12.5E1X\");VAL(\"1E\");VAL(\"+5\")", D("-125  1  5 ")),
           ("PRINT VAL(\".\");VAL(\"3 4\");VAL(\"1E-100\")", D(nums(0, 34, 0))),
           ("PRINT VAL(\"1.2.3\");VAL(\"ABC\");VAL(\"-\")", D(" 1.2  0  0 ")),
           ("PRINT VAL(\"0E100\")", E("OV")), ("PRINT VAL(\"1E99\")", E("OV"))])


def test_print_pre_break_and_width_wrap():
    check([("PRINT \"1234567890123456\";1", D("1234567890123456 1 ")),
           ("PRINT \"12345678901234567\";1", D("12345678901234567 1 ")),
           ("PRINT \"123456789012345678\";1", D("123456789012345678\n 1 ")),
           ("PRINT \"12345678901234567890\";POS(0)", D("12345678901234567890\n 20 ")),
           ("PRINT \"12345678901234567890123\";POS(0)", D("12345678901234567890123 3 ")),
           ("PRINT TAB(25);POS(0)", D(" " * 25 + " 5 ")),
           ("PRINT SPC(22);\"X\";POS(0)", D(" " * 22 + "X 3 ")),
           ("PRINT \"123456789012345678901234\";TAB(10);\"X\";POS(0)",
            D("123456789012345678901234" + " " * 6 + "X 11 ")),
           ("PRINT \"12345678901234567890\",1", D("12345678901234567890\n 1 ")),
           ("PRINT SPC(19);\"AB\";POS(0)", D(" " * 19 + "AB 1 "))])


def test_print_commas_tab_spc():
    check([("PRINT \"ABCDEFGHIJ\",1", D("ABCDEFGHIJ\n 1 ")),
           ("PRINT \"ABCDEFGHI\",1", D("ABCDEFGHI  1 ")),
           ("PRINT 1,", S(" 1 " + " " * 7)), ("PRINT ,\"X\"", D("          X")),
           ("PRINT \"ABC\";POS(0)", D("ABC 3 ")),
           ("PRINT \"ABCDEF\";TAB(3);\"X\"", D("ABCDEFX")),
           ("PRINT TAB(0);SPC(0);\"Y\"", D("Y")),
           ("PRINT SPC(256)", E("FC")), ("PRINT TAB(-1)", E("FC")), ("PRINT TAB(3", E("SN")),
           ("PRINT \"A\";:PRINT \"B\",:PRINT \"C\"", D("AB" + " " * 8 + "C")),
           ("? 1;2", D(nums(1, 2))), ("PRINT !\"P\"", D("P")),
           ("PRINT 1!2", D(nums(1, 2)))])


def test_print_adjacent_items():
    check([("A=4:PRINT \"X\"A\"Y\"", D("X 4 Y")), ("PRINT 1 2", D(" 12 ")), ("PRINT A;-A", D(" 4 -4 "))])

# ---- 10. expressions -----------------------------------------------------------------------


def test_operators_and_precedence():
    check([("PRINT 2+3*4;(2+3)*4;-3*-3", D(nums(14, 20, 9))),
           ("PRINT 10-4-3;64/4/2;+5", D(nums(3, 8, 5))),
           ("PRINT 3=3 AND 4=4;1=1 OR 0;NOT 3", D("-1 -1 -4 ")),
           ("PRINT 2<=2;3=>4;5><5;1>=0", D("-1  0  0 -1 ")),
           ("PRINT 1==1", E("SN")),
           ("PRINT 12 AND 10;12 OR 3;-32767 AND -1", D(" 8  15 -32767 ")),
           ("PRINT -32768 AND -1", E("FC")), ("PRINT 32768 OR 0", E("FC")),
           ("PRINT NOT 32767;NOT -32767", D("-32768  32766 ")), ("PRINT NOT -32768", E("FC")),
           ("PRINT ((((((((((((((((((((2+3))))))))))))))))))))*2", D(nums(10))),
           ("PRINT \"A\"+1", E("TM")), ("PRINT 1+\"A\"", E("TM")), ("PRINT \"A\"<1", E("TM")),
           ("PRINT (1", E("SN"))])


def test_string_comparisons():
    check([("PRINT \"ABC\"<\"ABD\";\"AB\"<\"ABC\";\"\"<\"A\";\"B\">\"AZZ\"", D("-1 -1 -1 -1 ")),
           ("PRINT \"A\"=\"A \";\"a\">\"Z\";\"A\"<>\"B\";\"\"=\"\"", D(" 0 -1 -1 -1 ")),
           ("A$=\"X\":B$=\"X\":PRINT A$=B$;A$>B$", D("-1  0 "))])

# ---- 11. statements --------------------------------------------------------------------------


def test_for_next_steps_and_exit_values():
    check([("FOR I=10 TO 1 STEP -3:PRINT I;:NEXT:PRINT I", D(" 10  7  4  1 -2 ")),
           ("FOR I=1 TO 10 STEP 4:NEXT:PRINT I", D(nums(13))),
           ("FOR I=1 TO 2 STEP .5:PRINT I;:NEXT I:PRINT I", D(" 1  1.5  2  2.5 ")),
           ("FOR I=1 TO 1 STEP 0:PRINT I;:NEXT:PRINT I", D(nums(1, 1))),
           ("FOR I=1 TO 2 STEP 0:PRINT I;:J=J+1:IF J<3 THEN NEXT", S(nums(1, 1, 1))),
           ("FOR I=-1 TO -3:PRINT I;:NEXT:PRINT I", D("-1  0 ")),
           ("FOR I=1 TO 3:FOR J=1 TO 3:PRINT I;J;:NEXT I", S(nums(1, 1, 2, 1, 3, 1))),
           ("FOR I=1 TO 3:FOR J=1 TO 2:FOR I=5 TO 6:PRINT I;J;:NEXT I:NEXT J", " 5  1  6  1 " + E("NF")),
           ("FOR I=1 TO 2:NEXT J", E("NF")), ("FOR I(0)=1 TO 2", E("SN")), ("FOR I%=1 TO 2", E("SN")),
           ("FOR I=1 TO 2:CLEAR:NEXT", E("NF")),
           ("FOR I=1 TO \"A\"", E("TM")), ("FOR I=1 TO 2 STEP 1:NEXT I,J", E("NF"))])


def test_nine_for_levels_work():
    check([("10 FOR A=1 TO 1:FOR B=1 TO 1:FOR C=1 TO 1:FOR D=1 TO 1:FOR E=1 TO 1", ""),
           ("20 FOR F=1 TO 1:FOR G=1 TO 1:FOR H=1 TO 1:FOR I=1 TO 2", ""),
           ("30 PRINT I;:NEXT I,H,G,F,E,D,C,B,A:PRINT A", ""),
           ("RUN", D(nums(1, 2, 2))), ("25 FOR J=1 TO 1", ""), ("RUN", E("OM", 25))])


def test_gosub_limit_counts_24():
    check([("10 N=N+1:GOSUB 10", ""), ("RUN", E("OM", 10)), ("PRINT N", D(nums(25)))])


def test_gosub_return_with_for_frames():
    check([("10 FOR I=1 TO 2", ""), ("20 GOSUB 100:PRINT \"R\";", ""), ("30 NEXT I", ""),
           ("40 PRINT \"DONE\";I:END", ""),
           ("100 FOR J=1 TO 3:PRINT J;:IF J=2 THEN RETURN", ""), ("110 NEXT J", ""),
           ("RUN", D(" 1  2 R 1  2 RDONE\n 3 ")),
           ("200 PRINT \"S\";:RETURN", ""), ("GOSUB 200:PRINT \"BACK\"", D("SBACK")),
           ("ON 2 GOSUB 100,200,300:PRINT \"AFTER\"", D("SAFTER")), ("RETURN", E("RG")),
           ("GOSUB 999", E("US")), ("300 RETURN:PRINT \"NO\"", ""), ("GOSUB 300:PRINT \"YES\"", D("YES"))])


def test_on_goto_gosub_values():
    check([("10 ON X GOTO 100,200,300:PRINT \"FELL\";X:END", ""), ("100 PRINT \"L100\":END", ""),
           ("200 PRINT \"L200\":END", ""), ("300 PRINT \"L300\":END", ""),
           ("X=1:GOTO 10", D("L100")), ("X=2.7:GOTO 10", D("L200")), ("X=3:GOTO 10", D("L300")),
           ("X=4:GOTO 10", D("FELL 4 ")), ("X=255:GOTO 10", D("FELL 255 ")),
           ("X=256:GOTO 10", E("FC", 10)), ("X=-1:GOTO 10", E("FC", 10)), ("X=0:GOTO 10", D("FELL 0 ")),
           ("ON 1 PRINT", E("SN")), ("ON 2 GOTO 100,999", E("US")), ("ON 1 GOTO 100,999", D("L100"))])


def test_if_then_forms():
    check([("10 IF A THEN 40", ""), ("20 IF B GOTO 50", ""), ("30 IF C THEN GOTO 60", ""),
           ("35 IF D THEN GO TO 70", ""), ("36 PRINT \"NONE\":END", ""),
           ("40 PRINT \"A\":END", ""), ("50 PRINT \"B\":END", ""), ("60 PRINT \"C\":END", ""),
           ("70 PRINT \"D\":END", ""),
           ("RUN", D("NONE")), ("A=.1:GOTO 10", D("A")), ("CLEAR:B=-1:GOTO 10", D("B")),
           ("CLEAR:C=1E-30:GOTO 10", D("C")),
           ("CLEAR:D=1:GOTO 10", D("D")),
           ("IF 1 THEN PRINT \"X\":IF 0 THEN PRINT \"Y\":PRINT \"Z\"", D("X")),
           ("IF 1 THEN:PRINT \"E\"", D("E")), ("IF \"A\"<\"B\" THEN PRINT \"S\"", D("S")),
           ("IF 1 THEN 999", E("US")), ("IF 0 THEN 999", "\n"), ("IF 1 PRINT", E("SN"))])


def test_goto_forms_and_go():
    check([("10 PRINT \"TEN\"", ""), ("20 GO TO 40", ""), ("30 PRINT \"NO\"", ""), ("40 PRINT \"FORTY\"", ""),
           ("RUN", D("TEN\nFORTY")), ("GO TO 40", D("FORTY")), ("GOTO 30", D("NO\nFORTY")),
           ("GO SUB 10", E("SN")), ("GOTO 35", E("US")), ("GO 10", E("SN")), ("RUN 40", D("FORTY")),
           ("RUN 25", E("US"))])


def test_end_stop_cont_in_program():
    check([("10 PRINT \"A\":END:PRINT \"B\"", ""), ("20 PRINT \"C\":STOP:PRINT \"D\"", ""),
           ("RUN", D("A")), ("CONT", "B\nC\n\n BREAK IN  20\n"), ("CONT", D("D")),
           ("RUN", D("A")), ("PRINT 1/0", E("/0")), ("CONT", E("CN"))])


def test_run_clear_new():
    check([("10 A=A+1:READ B:PRINT A;B", ""), ("20 DATA 7,8", ""), ("RUN", D(nums(1, 7))),
           ("A=5:CLEAR:PRINT A", D(nums(0))), ("CLEAR 5", E("SN")),
           ("READ X:CLEAR:READ Y:PRINT X;Y", D(nums(0, 7))),
           ("30 CLEAR:PRINT A", ""), ("RUN", D(nums(1, 7) + "\n 0 ")),
           ("A=9:NEW", "\n"), ("PRINT A", D(nums(0))), ("LIST", "\n"), ("RUN", "\n"),
           ("PRINT FRE(0)", D(nums(3564)))])


def test_null_wait_poke_peek():
    check([("NULL 0", E("FC")), ("NULL 1", E("FC")),
           ("POKE 1000,1:WAIT 1000,1:PRINT \"W1\"", D("W1")), ("WAIT 1000,2,2:PRINT \"W2\"", D("W2")),
           ("WAIT 70000,1", E("FC")), ("WAIT 1000,256", E("FC")),
           ("POKE 1000,1.9:PRINT PEEK(1000)", D(nums(1))), ("POKE 1001.7,5:PRINT PEEK(1001)", D(nums(5))),
           ("POKE -1,0", E("FC")), ("POKE 65536,0", E("FC")), ("POKE 1000,-.5", E("FC")),
           ("PRINT PEEK(65536)", E("FC")),
           ("PRINT PEEK(0);PEEK(3);PEEK(187);PEEK(45056);PEEK(45059)", D(nums(76, 76, 76, 76, 76))),
           ("PRINT PEEK(115);PEEK(116)", D(nums(18, 2))), ("PRINT PEEK(529)", D(nums(0)))])


def test_usr_and_atn_vectors():
    # $03E8: INC $A9 (doubles FAC), RTS
    check([("POKE 1000,230:POKE 1001,169:POKE 1002,96", "\n"),
           ("POKE 4,232:POKE 5,3:PRINT USR(5);USR(-3)", D(" 10 -6 ")),
           ("POKE 188,232:POKE 189,3:PRINT ATN(2.5)", D(nums(5)))])


def test_get_reads_a_pending_key():
    lines = "10 GET A$:IF A$=\"\" THEN 10\n20 PRINT A$;ASC(A$)\nRUN\n"
    same(run("\n\n" + lines + "Q"), header() + lines + "Q 81 \n\n")
    assert run("\n\n10 GET A:PRINT A\nRUN\n7") == header() + "10 GET A:PRINT A\nRUN\n 7 \n\n"


def test_def_fn():
    check([("10 DEF FNS(X)=X*X", ""), ("20 DEF FNT(Y)=Y+X", ""), ("30 X=10:Y=3:PRINT FNS(4);FNT(1);X;Y", ""),
           ("40 DEF FNS(Z)=Z+100:PRINT FNS(1)", ""), ("50 PRINT FNU(1)", ""),
           ("RUN", nums(16, 11, 10, 3) + "\n 101 \n" + E("UF", 50)),
           ("DEF FNQ(A)=1", E("ID")), ("PRINT FNS(2)", D(nums(102))), ("PRINT FNS(\"A\")", E("TM"))])

# ---- 11. INPUT, READ/DATA -------------------------------------------------------------------


def test_input_redo_extra_and_double_question():
    check([("10 INPUT \"N\";A,B", ""), ("20 PRINT A;B", ""), ("30 INPUT C$", ""),
           ("40 PRINT \"[\";C$;\"]\"", ""),
           ("RUN", "N? "), ("1,X", "?REDO FROM START\nN? "), ("12 34", "?? "), ("", " 1234  0 \n? "),
           ("  HI  ,5", "?EXTRA IGNORED\n[HI  ]\n\n"),
           ("RUN", "N? "), ("+5,-1.5E2", nums(5, -150) + "\n? "), ("\"Q,R:S\"", D("[Q,R:S]")),
           ("RUN", "N? "), ("\"A\",1", "?REDO FROM START\nN? "), ("12A,3", "?REDO FROM START\nN? "),
           (" 7, .", nums(7, 0) + "\n? "), ("X Y Z", D("[X Y Z]"))])


def test_input_empty_reply_stops_and_cont_reprompts():
    check([("10 INPUT \"V\";A$,B", ""), ("20 PRINT A$;B", ""), ("RUN", "V? "), ("", "\n"),
           ("PRINT \"D\"", D("D")), ("CONT", "V? "), ("OK", "?? "), ("3", D("OK 3 ")),
           ("INPUT X", E("ID")), ("10 INPUT \"P\",A", ""), ("RUN", E("SN", 10))])


def test_read_data_forms():
    check([("10 READ A$,B$,C,D,E,F$", ""), ("20 PRINT \"[\";A$;\"][\";B$;\"]\";C;D;E;F$", ""),
           ("30 PRINT \"X\":DATA  A B,  C  ,-1.5E2", ""), ("40 DATA .25 ,+3,12", ""),
           ("50 READ G(1):PRINT G(1)", ""), ("60 DATA 9:PRINT \"END\"", ""),
           ("RUN", "[A B][C  ]-150  .25 \n 3 12\nX\n 9 \nEND\n\n"),
           ("RESTORE:READ Q$:PRINT Q$", D("A B")), ("READ A,B", E("SN", 30)),
           ("70 RESTORE:FOR K=1 TO 7:READ Z$:NEXT:READ Z$", ""), ("RUN 70", E("OD", 70)),
           ("READ Z", E("OD"))])


def test_read_syntax_error_reports_data_line():
    check([("10 READ A", ""), ("20 PRINT A", ""), ("30 DATA 5X", ""), ("RUN", E("SN", 30)),
           ("30 DATA \"Q\"", ""), ("RUN", E("SN", 30)), ("30 DATA 5:REM X", ""), ("RUN", D(nums(5))),
           ("30 DATA TO,\"A:B\"", ""), ("10 READ A$,B$:PRINT A$;B$", ""), ("RUN", D("TOA:B\n 0 "))])

# ---- strings ---------------------------------------------------------------------------------


def test_string_functions_edges():
    check([("A$=\"ABC\":PRINT MID$(A$,2,0);\"|\";MID$(A$,2,10);\"|\";MID$(A$,4,1);\"|\"", D("|BC||")),
           ("PRINT LEFT$(A$,5);\"|\";RIGHT$(A$,0);\"|\";RIGHT$(A$,9);\"|\";MID$(A$,1)", D("ABC||ABC|ABC")),
           ("PRINT MID$(A$,0)", E("FC")), ("PRINT MID$(A$,256)", E("FC")), ("PRINT MID$(A$,1,256)", E("FC")),
           ("PRINT LEFT$(A$,-1)", E("FC")), ("PRINT LEFT$(A$,256)", E("FC")),
           ("PRINT MID$(A$,255);\"|\"", D("|")),
           ("PRINT LEN(\"\");LEN(CHR$(0));ASC(CHR$(200));ASC(\"ABC\")", D(nums(0, 1, 200, 65))),
           ("PRINT ASC(CHR$(255));LEN(A$+A$)", D(nums(255, 6))), ("PRINT CHR$(-1)", E("FC")),
           ("PRINT LEN(5)", E("TM")), ("PRINT LEFT$(5,1)", E("TM")), ("A$=1", E("TM")), ("A=\"X\"", E("TM")),
           ("PRINT RIGHT$(\"HELLO\",3);LEFT$(\"HELLO\",1.9)", D("LLOH"))])


def test_string_length_limit_255():
    check([("A$=\"X\":FOR I=1 TO 7:A$=A$+A$:NEXT:B$=LEFT$(A$,127)", "\n"),
           ("C$=A$+B$:PRINT LEN(C$)", D(nums(255))),
           ("C$=C$+\"Y\"", E("LS")), ("PRINT LEN(C$);RIGHT$(C$,2)", D(" 255 XX")), ("D$=C$+\"\"", "\n"),
           ("PRINT LEN(D$)", D(nums(255)))])


def test_string_temporaries_st():
    check([("PRINT \"A\"+(\"B\"+\"C\")", D("ABC")), ("PRINT \"A\"+(\"B\"+(\"C\"+\"D\"))", E("ST")),
           ("10 PRINT \"A\"+(\"B\"+(\"C\"+\"D\"))", ""), ("RUN", E("ST", 10)),
           ("A$=\"1\":B$=\"2\":C$=\"3\":D$=\"4\":PRINT A$+(B$+(C$+D$))", D("1234"))])


def test_string_garbage_collection_keeps_values():
    check([("10 DIM A$(9):FOR J=1 TO 12:FOR I=0 TO 9:A$(I)=STR$(I)+\"ABCDEFGHIJKLMNO\"", ""),
           ("20 NEXT I,J:PRINT A$(3);LEN(A$(9))", ""), ("RUN", D(" 3ABCDEFGHIJKLMNO\n 17 "))],
          mem="1300", free=770)

# ---- integer variables, math section 7 ------------------------------------------------------


def test_integer_variable_quirks():
    check([("A%=-32767.5:PRINT A%", D("-32768 ")), ("A%=-32768-1/2048:PRINT A%", D(" 32767 ")),
           ("A%=32767.99999999", E("FC")), ("A%=32767.4:PRINT A%", D(" 32767 ")),
           ("A%=-.5:PRINT A%", D("-1 ")), ("A%=1/49*49:PRINT A%", D(" 0 ")), ("A%=1E10", E("FC")),
           ("A%=-32768", E("FC")), ("B%=3:B%=B%/2:PRINT B%", D(" 1 ")),
           ("PRINT 1 AND (1/49*49);NOT -1/3*3;-.5 AND 1", D(nums(0, 1, 1))),
           ("PRINT INT(-.1);INT(99.999);INT(-99.999)", D("-1  99 -100 ")),
           ("C%=-1:P=PEEK(117)+256*PEEK(118):PRINT PEEK(P+16);PEEK(P+17)", D(nums(255, 255)))])

# ---- float arithmetic bit for bit (math file) -----------------------------------------------


def five_bytes(expr: str, want: list[int]):
    return (f"A={expr}:GOSUB 9", S(nums(*want)))


def test_stored_zero_bytes_and_products():
    # A is the first variable: its 5 value bytes are at VARTAB+2..6
    pre = [("9 FOR I=2 TO 6:PRINT PEEK(P+I);:NEXT:RETURN", ""), ("A=0:I=0:P=PEEK(117)+256*PEEK(118)", "\n")]
    check(pre + [five_bytes("0*5", [0, 32, 0, 0, 0]), five_bytes("5*0", [0, 0, 0, 0, 0]),
                 five_bytes("0/5", [0, 32, 0, 0, 0]), five_bytes("0.0", [0, 32, 0, 0, 0]),
                 five_bytes("3-3", [0, 0, 0, 0, 0]), five_bytes("1E-30*1E-30", [0, 34, 66, 95, 248]),
                 five_bytes("INT(.5)", [0, 0, 0, 0, 0]), five_bytes("3*1.00000000047", [130, 64, 0, 0, 1]),
                 five_bytes("1.00000000047*3", [130, 64, 0, 0, 3]),
                 five_bytes("1.0000000005", [129, 0, 0, 0, 2]),
                 five_bytes("10^2", [135, 72, 0, 0, 1]), five_bytes("0^3", [0, 64, 0, 0, 0]),
                 five_bytes("LOG(2)", [128, 49, 114, 23, 248]),
                 five_bytes("COS(0)", [128, 127, 255, 255, 255]),
                 five_bytes("SIN(0)", [0, 73, 15, 218, 162]), five_bytes("EXP(-89)", [0, 0, 102, 93, 34]),
                 five_bytes("1/10", [125, 76, 204, 204, 205]), five_bytes("-32768", [144, 128, 0, 0, 0])],
          **W255)


def test_float_errors_and_edge_results():
    check([("PRINT 1E38/.9", E("OV")), ("PRINT 1.7E38*1", E("OV")), ("PRINT 1E38*1.7", E("OV")),
           ("PRINT 1-4294967295/4294967296", D(nums(0))), ("X=1/49*49:PRINT X=1;X", D(" 0  1 ")),
           ("PRINT .99999999976717=1;0^0;0^-1", D("-1  1  0 ")), ("PRINT 1/0", E("/0")),
           ("PRINT 0/0", E("/0")),
           ("PRINT EXP(88)", D(" 1.65163625E+38 ")), ("PRINT EXP(88.5)", E("OV")),
           ("PRINT EXP(-88);EXP(-200)", D(" 6.05460193E-39  0 ")), ("PRINT LOG(-1)", E("FC")),
           ("PRINT EXP(LOG(2));(-2)^3", D(" 2 -8 ")), ("PRINT (-3)^.5", E("FC")),
           ("PRINT SQR(0);SQR(16)", D(nums(0, 4))), ("PRINT 1E-39*1E10", D(nums(0)))])


def test_rnd_sequence_and_seeds():
    check([("POKE 219,0:PRINT RND(1)", D(" .270011996 ")),
           ("PRINT RND(1);RND(2)", D(" .139756248  .690102028 ")),
           ("FOR I=215 TO 219:PRINT PEEK(I);:NEXT", S(nums(128, 48, 170, 134, 203))),
           ("PRINT RND(0)", D(" .690102028 ")), ("PRINT RND(-1)", D(" 2.99196472E-08 ")),
           ("FOR I=215 TO 219:PRINT PEEK(I);:NEXT", S(nums(104, 0, 129, 0, 0))),
           ("PRINT RND(-2.5);RND(0)", D(" 3.73711373E-08  3.73711373E-08 "))], **W255)

# ---- 12. errors in program mode ---------------------------------------------------------------

PROGRAM_ERRORS = [
    ("NEXT", "NF"), ("PRINT 1+", "SN"), ("RETURN", "RG"), ("READ A,B", "OD"), ("POKE 1,-1", "FC"),
    ("A=1E38*10", "OV"), ("DIM Z(5000)", "OM"), ("GOTO 5", "US"), ("DIM B(3):B(4)=1", "BS"),
    ("DIM C(2):DIM C(2)", "DD"), ("A=0:B=1/A", "/0"), ("A$=1", "TM"),
    ("A$=\"X\":FOR I=1 TO 8:A$=A$+A$:NEXT", "LS"), ("PRINT FNQ(2)", "UF"), ("X=ATN(1)", "FC"),
    ("NULL 3", "FC"), ("IF 1 THEN FOR", "SN"), ("PRINT MID$(\"A\",0)", "FC"),
]


def test_every_error_in_program_mode():
    steps = [("10 PRINT \"S\";", ""), ("30 DATA 1", "")]
    for stmt, code in PROGRAM_ERRORS:
        steps += [(f"20 {stmt}", ""), ("RUN", "S" + E(code, 20))]
    check(steps)


def test_error_codes_in_direct_mode():
    check([("FOR I=1 TO 2:NEXT J", E("NF")), ("READ Q", E("OD")), ("DIM A(2000)", E("OM")),
           ("PRINT FNA(1)", E("UF")), ("B$=\"X\":PRINT B$+1", E("TM")), ("PRINT 1E38*1E38", E("OV")),
           ("PRINT \"A\";1/0", "A" + E("/0")), ("GOTO 10", E("US")), ("X=1:Y=X(11)", E("BS")),
           ("PRINT 3", D(nums(3)))])

# ---- 13. line editor ---------------------------------------------------------------------------


def test_line_editor_keys():
    x63, x64 = "X" * 63, "X" * 64
    check([(f"PRINT \"{x63}\"", D(x63)),
           (f"PRINT \"{x64}\"", f"PRINT \"{x64}\x07\n", D(x64)),
           ("\x7fPRINT 5", "\nPRINT 5\n", D(nums(5))),
           ("PRINT 12\x7f3", "PRINT 12\b3\n", D(nums(13))),
           ("AB\x7f\x7f\x7fPRINT 7", "AB\b\b\nPRINT 7\n", D(nums(7))),
           ("PRINT 1@PRINT 2", "PRINT 1@\nPRINT 2\n", D(nums(2))),
           ("PRINT\x0f 5\x0f", "PRINT\x0f\n", D(nums(5))),
           ("PRINT\x01 3", D(nums(3))),
           ("PRINT \"A\x07B\";POS(0)", D("A\x07B 2 ")),
           ("PRINT \"A}~B\"", "PRINT \"AB\"\n", D("AB")),
           ("\x0fX=1/0", "", E("/0")), ("PRINT 8", D(nums(8)))])


def test_long_program_line_truncated_at_71():
    line = "10 REM" + "Y" * 70
    check([(line, line[:71] + "\x07" * 5 + "\n", ""), ("LIST", S("\n 10 REM" + "Y" * 65))], **W255)

# ---- LIST ---------------------------------------------------------------------------------------


def test_list_ranges_and_spacing():
    prog = [("10 FORI=1TO9STEP2:NEXT", ""), ("20 IFA<>BTHENPRINT", ""), ("30    X = 1 ", ""),
            ("40 PRINT \"FOR\";:REM  GOTO", ""), ("50 print 1", "")]
    l10, l20, l30 = " 10 FORI=1TO9STEP2:NEXT", " 20 IFA<>BTHENPRINT", " 30 X = 1 "
    l40, l50 = " 40 PRINT \"FOR\";:REM  GOTO", " 50 print 1"
    # a range that stops before the last line: that next line's CR LF comes before the range check
    # (conformance list_forms: LIST 20, LIST -15)
    check(prog + [("LIST 25", "\n\n"), ("LIST 10-10", D("\n" + l10)), ("LIST 0-5", "\n\n"),
                  ("LIST -10", D("\n" + l10)), ("LIST 100-", "\n"), ("LIST 15-35", D(f"\n{l20}\n{l30}")),
                  ("LIST 40-", S(f"\n{l40}\n{l50}")), ("LIST 30", D("\n" + l30)),
                  ("60 LIST 10:PRINT \"NO\"", ""), ("RUN 60", D("\n" + l10)),
                  ("LIST 20-10", "\n\n")], **W255)

# ---- more control flow, INPUT/READ termination, memory limits ------------------------------------


def test_for_and_next_across_gosub_frames():
    # a FOR in a subroutine does not see (or drop) the caller's frame for the same variable; a NEXT
    # there finds no frame above the GOSUB frame
    check([("10 FOR I=1 TO 2:GOSUB 100:NEXT:PRINT \"END\";I:END", ""),
           ("100 FOR I=5 TO 6:PRINT I;:NEXT:RETURN", ""), ("RUN", D(" 5  6 END 8 ")),
           ("100 NEXT", ""), ("RUN", E("NF", 100)),
           ("100 PRINT \"S\":STOP:RETURN", ""), ("RUN", "S\n\n BREAK IN  100\n"),
           ("CONT", "S\n\n BREAK IN  100\n"),
           ("CONT", D("END 3 ")), ("GOSUB 100", "S\n\n BREAK IN  100\n"), ("200 X=1/0", ""),
           ("GOSUB 200", E("/0", 200))])


def test_input_and_data_item_terminators():
    check([("10 INPUT A$:PRINT \"[\";A$;\"]\"", ""), ("RUN", "? "), ("\"AB\"C", "?REDO FROM START\n? "),
           ("\"AB\" ", D("[AB]")), ("RUN", "? "), ("\"ABC", D("[ABC]")), ("RUN", "? "),
           ("PRINT", D("[PRINT]")),
           ("20 READ B$,C$:PRINT \"[\";B$;\"][\";C$;\"]\"", ""), ("30 DATA \"AB\" ,X  ", ""),
           ("RUN 20", D("[AB][X  ]")), ("30 DATA \"AB\"C", ""), ("RUN 20", E("SN", 30)),
           ("40 INPUT A%:PRINT A%", ""), ("RUN 40", "? "), ("-1.5", D("-2 ")), ("RUN 40", "? "),
           ("40000", E("FC", 40)),
           ("50 INPUT A,B,C:PRINT A;B;C:INPUT D$,E$:PRINT \"[\";D$;\"][\";E$;\"]\"", ""), ("RUN 50", "? "),
           ("1,,3", nums(1, 0, 3) + "\n? "), ("  \"X\"  ,A\"B", D("[X][A\"B]"))])


def test_line_number_syntax_and_numbers():
    check([("GOTO 64000", E("SN")), ("GOSUB 65535", E("SN")), ("LIST 64000", E("SN")),
           ("010 PRINT \"TEN\"", ""), ("LIST", S("\n 10 PRINT \"TEN\"")),
           ("PRINT 1.E5;.E5;12345678901234567890", D(" 100000  0 \n 1.23456789E+19 ")),
           ("PRINT A(10.99);A(-.5)", " 0 " + E("FC"))])


def test_out_of_memory_on_entry_strings_and_recursion():
    line10 = "10 DEF FNA(X)=FNA(X)+1"
    check([(line10, ""), ("20 PRINT FNA(1)", ""), ("RUN", E("OM", 20)),
           ("30 REM XXXXXXXXXXXXXXXXXXXXXXXXXXXXXXXXXXXXXXXX", E("OM")),
           ("A$=\"ABCDEFGHIJKLMNOPQRSTUVWXYZ\"", E("OM")), ("NEW", "\n"), ("PRINT FRE(0)", D(nums(68)))],
          mem="600", free=70)


def test_printer_flag_forced_for_one_statement():
    # PRIFLG is $A411 = 42001; at power-up the printer is on ($80)
    check([("PRINT PEEK(42001)", D(nums(128))),
           ("POKE 42001,0:PRINT !\"X\";PEEK(42001):PRINT PEEK(42001)", D("X 128 \n 0 ")),
           ("PRINT 1;!PEEK(42001);:PRINT PEEK(42001)", D(nums(1, 128, 0))),
           ("10 INPUT !\"Q\";A:PRINT A;PEEK(42001)", ""), ("RUN", "Q? "), ("5", D(nums(5, 0)))])


def test_printer_flag_restored_when_an_error_leaves_print_or_input():
    # aim65-basic.md 16: "Our BASIC should restore PRIFLG on every exit path"
    check([("POKE 42001,0:PRINT !1/0", E("/0")), ("PRINT PEEK(42001);PEEK(16)", D(nums(0, 0))),
           ("10 INPUT !A(11)", ""), ("RUN", "? "), ("5", E("BS", 10)), ("PRINT PEEK(42001)", D(nums(0))),
           ("POKE 42001,128:PRINT 1/0", E("/0")), ("PRINT PEEK(42001)", D(nums(128)))])


def test_width_poke_changes_layout():
    check([("POKE 18,30:PRINT \"123456789012345678901234567\";1", D("123456789012345678901234567 1 ")),
           ("POKE 19,30:PRINT 1,2,3,4", D("".join(f" {n} " + " " * 7 for n in range(1, 4)) + "\n 4 ")),
           ("PRINT \"123456789012345678901234567\";12", D("123456789012345678901234567\n 12 "))])


def test_input_switches_ctrl_o_off():
    keys = "\n\n10 PRINT \"A\":INPUT B:PRINT B\n\x0fRUN\n7\n"
    same(run(keys), header() + "10 PRINT \"A\":INPUT B:PRINT B\n? 7\n 7 \n\n")


def test_statement_must_end_and_non_statement_tokens():
    check([("THEN", E("SN")), ("SGN(1)", E("SN")), ("+1", E("SN")), ("END 5", E("SN")), ("A=1 B", E("SN")),
           ("A=1 2:PRINT A", D(nums(12))), ("STOP 1", E("SN")), ("RESTORE 10", E("SN")), ("X", E("SN"))])


def test_variables_created_only_by_assignment_and_arrays_move_up():
    check([("PRINT QQ;QQ$;PEEK(119)-PEEK(117)", D(" 0  0 ")), ("QQ=1:PRINT PEEK(119)-PEEK(117)", D(nums(7))),
           ("DIM A(2):A(1)=5:A$(1)=\"S\":PRINT PEEK(121)-PEEK(119)", D(nums(22 + 40))),
           ("B=1:C$=\"T\":PRINT A(1);A$(1);C$;PEEK(119)-PEEK(117)", D(" 5 ST 21 ")),
           ("10 PRINT A", ""), ("A=5:RUN 10", D(nums(0)))])


def test_string_space_collections_keep_temporaries_and_arrays():
    a = "ABCDEFGHIJ" * 8
    d0, d5 = a[0:30], a[5:35]
    check([("10 A$=\"ABCDEFGHIJ\":FOR I=1 TO 3:A$=A$+A$:NEXT:B$=\"Z\"", ""),
           ("20 FOR K=1 TO 40:C$=LEFT$(A$+B$,5)+RIGHT$(B$+A$,3)+MID$(A$,K,2):NEXT", ""),
           ("30 PRINT C$;LEN(A$);FRE(0)", ""),
           ("40 DIM D$(5):FOR K=0 TO 5:D$(K)=MID$(A$,K+1,30):NEXT", ""),
           ("50 FOR K=1 TO 10:E$=D$(K/2)+D$(5-K/2):NEXT:PRINT E$:PRINT D$(0);D$(5)", ""),
           ("PRINT FRE(0)", D(nums(648))),
           ("RUN", D(f"ABCDEHIJJA 80  523 \n{d5 + d0}\n{d0 + d5}")),
           ("PRINT FRE(0);LEN(A$);LEN(C$)", D(nums(251, 80, 10)))], mem="1400", width="40", free=870)


def test_rounding_of_operands_and_arguments():
    # math 2.3 and 7: the left operand of AND is rounded when stacked, the right one is not; INT,
    # subscripts, byte arguments and STR$ use the unrounded value
    check([("PRINT (-1/3*3) AND -1;-1 AND (-1/3*3);NOT -1/3*3", D("-1 -2  1 ")),
           ("PRINT INT(1/49*49);INT(-1/3*3);1/49*49;-1/3*3", D(" 0 -2  1 -1 ")),
           ("DIM A(1):A(1)=7:PRINT A(1/49*49);A(1)", D(nums(0, 7))),
           ("PRINT \"A\";SPC(1/49*49);\"B\"", D("AB")),
           ("A=1/47:PRINT STR$(1/47);STR$(A)", D(" .0212765957 .0212765958")),
           # math 6: the unrounded right side of a relation is compared as if rounded
           ("PRINT A=1/47;1/47=A;1/3=1/3;A<1/47;A>1/47", D("-1 -1 -1  0  0 "))])


def test_dialogue_other_answers():
    same(run("12000\n\n"), header("12000", "", 11470))
    keys = "\n0\n1000\n15\n16\nPRINT PEEK(18)\n"
    want = ("\nMEMORY SIZE? \nWIDTH? 0\nWIDTH? 1000\nWIDTH? 15\nWIDTH? 16\n"
            "\n 3566 BYTES FREE\n\n  AIM 65 BASIC V1.1\n\nPRINT PEEK(18)\n" + D(nums(16)))
    same(run(keys), want)


def test_width_non_number_is_asked_again():
    # section 2: a WIDTH reply must be a number 16-255, otherwise WIDTH? is asked again (only a
    # MEMORY SIZE non-number gives ?SN and repeats the cold start)
    keys = "\nX\n30\nPRINT PEEK(18)\n"
    want = ("\nMEMORY SIZE? \nWIDTH? X\nWIDTH? 30\n"
            "\n 3566 BYTES FREE\n\n  AIM 65 BASIC V1.1\n\nPRINT PEEK(18)\n" + D(nums(30)))
    same(run(keys), want)


def test_go_to_only_where_goto_is_a_statement_and_input_continuation_extra():
    check([("10 PRINT \"TEN\":END", ""), ("ON 1 GO TO 10", E("SN")), ("IF 1 GO TO 10", E("SN")),
           ("GO  TO 10", D("TEN")), ("IF 1 THEN GO  TO 10", D("TEN")),
           ("10 INPUT A,B,C:PRINT A;B;C", ""), ("RUN", "? "), ("1", "?? "),
           ("2,3,4", "?EXTRA IGNORED\n" + D(nums(1, 2, 3)))])
