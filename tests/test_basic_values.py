"""Values in our BASIC: evaluator, variables, arrays, strings, PRINT/INPUT/READ, DEF FN.

Each test types BASIC lines into our ROM on the trap harness (a bare py65 with the
monitor entry points trapped) and checks what BASIC prints, often PEEKing at the
memory layouts aim65-basic.md section 6 prescribes.
"""
import pytest

from basic.build import basic_rom
from basic.trapharness import run_keys

HEADER_LINES = 7      # the cold-start dialogue before the first typed line


def run(lines: str, width: str = "40", max_cycles: int = 30_000_000) -> list[str]:
    """Type lines after a cold start (all memory, the given WIDTH); the output after the banner."""
    out = run_keys(basic_rom().image, "\n" + width + "\n" + lines + "\n", max_cycles=max_cycles)
    return out.split("\n")[HEADER_LINES:]


def answers(lines: str, width: str = "40") -> list[str]:
    """The output of direct PRINT commands: every line that is not an echo of a typed line."""
    typed = set(lines.split("\n"))
    return [ln for ln in run(lines, width) if ln and ln not in typed]


def test_precedence_and_grouping():
    assert answers("PRINT 2+3*4;(2+3)*4;2^3^2;-2^2;10-4-3;2*-3") == [" 14  20  64 -4  3 -6 "]


def test_relations_any_order_of_symbols():
    assert answers("PRINT 1<=1;1=<1;2>=3;2=>1;1<>1;1><2") == ["-1 -1  0 -1  0 -1 "]


def test_repeated_relation_is_a_syntax_error():
    assert answers("PRINT 1==1") == ["?SN ERROR"]


def test_not_and_or_work_on_16_bit_integers():
    assert answers("PRINT NOT 1=2;12 AND 10;12 OR 3;NOT 5") == ["-1  8  15 -6 "]


def test_twenty_nested_parentheses():
    assert answers("PRINT " + "(" * 20 + "7" + ")" * 20) == [" 7 "]


def test_type_mismatch():
    assert answers('PRINT "A"*2\nA$=1\nA=""') == ["?TM ERROR"] * 3


def test_simple_variable_entry_layout():
    # VARTAB = $0214 after "A%=258:B$=..." in direct mode: A% first (name C1|$80, $80)
    lines = 'A%=258:B=1\nPRINT PEEK(117)+256*PEEK(118);PEEK(119)-PEEK(117)\n' \
            'V=PEEK(117)+256*PEEK(118):PRINT PEEK(V);PEEK(V+1);PEEK(V+2);PEEK(V+3)'
    got = answers(lines)
    assert got[0] == " 532  14 "            # two variables of 7 bytes (V does not exist yet)
    assert got[1] == " 193  128  1  2 "     # 'A'|$80, $80, hi, lo


def test_undefined_variable_reads_zero_without_being_created():
    got = answers('PRINT X;Y$;"|"\nPRINT PEEK(119)-PEEK(117)')
    assert got == [" 0 |", " 0 "]


def test_auto_dimensioned_array_header():
    lines = 'A=0:I=0:Z(3)=1\nA=PEEK(119)+256*PEEK(120)\nFOR I=0 TO 6:PRINT PEEK(A+I);:NEXT'
    # name 'Z',0; size 5+2+11*5 = 62; 1 dimension; count 11 stored hi, lo
    assert answers(lines)[-1] == " 90  0  62  0  1  0  11 "


def test_dim_stores_counts_last_dimension_first():
    lines = 'A=0:I=0:DIM B%(2,4)\nA=PEEK(119)+256*PEEK(120)\nFOR I=0 TO 8:PRINT PEEK(A+I);:NEXT'
    # size 5 + 2*2 + 3*5*2 = 39; counts: 5 (last dimension) first, then 3
    assert answers(lines)[-1] == " 194  128  39  0  2  0  5  0  3 "


def test_array_errors():
    got = answers("DIM A(5)\nDIM A(2)\nPRINT A(6)\nPRINT A(1,1)\nPRINT A(-1)\nZ(10)=1:Z(11)=1")
    assert got == ["?DD ERROR", "?BS ERROR", "?BS ERROR", "?FC ERROR", "?BS ERROR"]


def test_array_elements_first_subscript_fastest():
    lines = "A=0:DIM M(2,3):M(1,0)=7:M(0,1)=9\nA=PEEK(119)+256*PEEK(120)+9\nPRINT PEEK(A+5);PEEK(A+15)"
    # M(1,0) is element 1 (bytes 5..9), M(0,1) element 3 (bytes 15..19): exponents of 7 and 9
    assert answers(lines)[-1] == " 131  132 "


def test_integer_variables_round_then_floor():
    assert answers("A%=2.5:B%=-2.5:C%=-0.4:PRINT A%;B%;C%") == [" 2 -3 -1 "]


def test_string_functions():
    lines = 'A$="HELLO WORLD"\nPRINT LEFT$(A$,5);"|";RIGHT$(A$,5);"|";MID$(A$,7,3);"|";MID$(A$,20);"|"\n' \
            'PRINT LEN(A$);ASC(A$);VAL(" 3 4X");STR$(-2.5);CHR$(72)'
    assert answers(lines) == ["HELLO|WORLD|WOR||", " 11  72  34 -2.5H"]


def test_string_compare_bytewise_with_prefix_smaller():
    assert answers('PRINT "AB"<"ABC";"B">"ABC";""<"A";"A"="A "') == ["-1 -1 -1  0 "]


def test_string_too_long():
    assert answers('A$="XXXXXXXXXXXXXXXX":FOR I=1 TO 5:A$=A$+A$:NEXT') == ["?LS ERROR"]


def test_fourth_temporary_string_is_too_complex():
    assert answers('PRINT "A"+("B"+("C"+("D"+"E")))') == ["?ST ERROR"]


def test_garbage_collection_keeps_live_strings():
    prog = "10 DIM A$(20):FOR J=1 TO 40:FOR I=0 TO 20\n20 A$(I)=STR$(I*J)+CHR$(65+I):NEXT I,J\n" \
           "30 FOR I=0 TO 20 STEP 4:PRINT A$(I);:NEXT:PRINT\n40 PRINT FRE(0)>2000\nRUN"
    assert answers(prog) == [" 0A 160E 320I 480M 640Q 800U", "-1 "]


def test_direct_mode_literal_is_copied_to_string_space():
    # LET creates F before FRE runs; then A$'s entry (7) and the 5-byte copy: 12.
    # In a program the literal stays in the program text
    lines = 'F=FRE(0):A$="HELLO":PRINT F-FRE(0)\n10 B$="HELLO":C=FRE(0)\n20 PRINT C-FRE(0)\nRUN'
    got = answers(lines)
    assert got[0] == " 12 "
    assert got[-1] == " 0 "


def test_print_zones_tab_spc_and_trailing_separators():
    got = answers('PRINT 1,2\nPRINT TAB(3);"X";SPC(2);"Y"\nPRINT "A";:PRINT "B",:PRINT "C"')
    assert got == [" 1         2 ", "   X  Y", "AB        C"]


def test_number_pre_break_at_width():
    assert answers("PRINT 1234567;1234567;1234567", width="") == [" 1234567  1234567 ", " 1234567 "]


def test_input_fields_quotes_and_extra():
    prog = '10 INPUT A$,B\n20 PRINT A$;"|";B\nRUN\n"X,Y",5\nRUN\n  P Q ,7,8'
    got = run(prog)
    assert 'X,Y| 5 ' in got
    assert '?EXTRA IGNORED' in got
    assert 'P Q | 7 ' in got


def test_input_redo_restarts_with_prompt():
    got = run('10 INPUT "N";A\n20 PRINT A*2\nRUN\nABC\n21')
    assert [ln for ln in got if ln][-4:] == ["N? ABC", "?REDO FROM START", "N? 21", " 42 "]


def test_read_data_and_restore():
    prog = '10 DATA 1, "A,B" ,X Y\n20 DATA 2E1\n30 READ A,B$,C$,D:PRINT A;B$;C$;D\n' \
           '40 RESTORE:READ E:PRINT E\n50 READ F\nRUN'
    assert answers(prog) == [" 1 A,BX Y 20 ", " 1 ", "?SN ERROR IN  10"]


def test_restore_follows_a_moved_txttab():
    # the data pointer starts at TXTTAB-1 (aim65-basic.md 11), wherever TXTTAB is
    prog = "POKE 768,0:POKE 115,1:POKE 116,3\nNEW\n10 DATA 7\n20 READ A:RESTORE:READ B:PRINT A;B\nRUN\n" \
           "PRINT PEEK(115);PEEK(116);PEEK(770)"
    assert answers(prog)[-2:] == [" 7  7 ", " 1  3  3 "]


def test_def_fn_keeps_parameter_and_nests():
    prog = "10 DEF FNS(X)=X*X:DEF FNT(X)=FNS(X+1)-X\n20 X=7:PRINT FNT(2);X;FNS(FNS(2))\n30 PRINT FNQ(1)\nRUN"
    assert answers(prog) == [" 7  7  16 ", "?UF ERROR IN  30"]


def test_fre_pos_peek():
    got = answers("PRINT FRE(0);POS(0);PEEK(18);PEEK(19)")
    assert got == [" 3564  6  40  40 "]


@pytest.mark.parametrize("expr, value", [("USR(1)", "?FC ERROR"), ("ATN(1)", "?FC ERROR")])
def test_usr_and_atn_default_to_fc(expr, value):
    assert answers(f"PRINT {expr}") == [value]


def test_get_does_not_wait_and_is_program_only():
    # the trap harness reports no key down: "" and 0
    got = answers('10 GET A$:GET B:PRINT LEN(A$);B\nRUN\nGET C')
    assert got == [" 0  0 ", "?ID ERROR"]


def test_input_needs_semicolon_after_prompt_and_direct_mode_is_illegal():
    got = answers('10 INPUT "X",A\nRUN\nINPUT A\nDEF FNA(X)=1')
    assert got == ["?SN ERROR IN  10", "?ID ERROR", "?ID ERROR"]


# ---- the genuine ROM's item loop and error order (issue 17) -------------------------------

def test_empty_fields_count_in_data_and_replies():
    # a field after a trailing ',' is an empty one (0 or ""), not the next DATA statement
    prog = '10 DATA ,\n20 READ A,A$\n30 DATA -,"A:B\n40 READ B$,C$\n50 PRINT A;"|"A$"|"B$"|"C$\nRUN'
    assert answers(prog) == [' 0 ||-|A:B']
    got = run('10 INPUT X$,S$\n20 PRINT "|"X$"|"S$"|"\nRUN\n,')
    assert [ln for ln in got if ln][-2:] == ["? ,", "|||"]


def test_extra_ignored_is_what_the_reply_has_left():
    # the pointer stays at the ',' after the last field read: ",": one empty field, then more
    got = run('10 INPUT "";D(2)\n20 PRINT D(2)\nRUN\n,')
    assert [ln for ln in got if ln][-3:] == ["? ,", "?EXTRA IGNORED", " 0 "]
    # a ';' after the list is ?SN before the rest of the reply is looked at
    got = run('10 INPUT A;\nRUN\n1,2')
    assert [ln for ln in got if ln][-2:] == ["? 1,2", "?SN ERROR IN  10"]


def test_a_bad_number_keeps_what_was_parsed():
    assert answers('10 DATA 2-\n20 READ A\nRUN\nPRINT A') == ["?SN ERROR IN  10", " 2 "]
    got = run('10 INPUT A\nRUN\n7-\n\nPRINT A')
    assert [ln for ln in got if ln][-4:] == ["?REDO FROM START", "? ", "PRINT A", " 7 "]


def test_fn_makes_its_entry_and_evaluates_the_argument_first():
    assert answers("PRINT FNZ") == ["?SN ERROR"]
    assert answers("10 X=FNB(1/0)\nRUN") == ["?/0 ERROR IN  10"]
    # the entry of the undefined FN is made (7 bytes) before ?UF
    assert answers("10 X=FNB(1)\nRUN\nPRINT PEEK(119)-PEEK(117)") == ["?UF ERROR IN  10", " 14 "]


def test_substring_functions_want_the_comma_before_the_type():
    for fn in ("MID$", "LEFT$", "RIGHT$"):
        assert answers(f"PRINT {fn}(5") == ["?SN ERROR"]
        assert answers(f"PRINT {fn}(5,1)") == ["?TM ERROR"]
