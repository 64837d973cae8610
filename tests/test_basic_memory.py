"""Memory a program can see, as the genuine ROM leaves it: string space, variables, CONT's
saved position and READ's DATA pointer (issue 17's memory differences).

The expected bytes follow the genuine ROM's rules, worked out by hand for each case:
- a temporary string released (PRINT, LEN, ASC, VAL, a comparison, a function's argument,
  the operands of +) while it is the top temporary and its text is the lowest in string
  space (at FRETOP) gives that space back at once; any other is left to the collector;
- a function's result is allocated before its argument is released, so the argument's
  space is given back only when the result is empty;
- text in pages 0-1 (a direct-mode literal, an INPUT reply) becomes a string as a copy in
  string space; program text is pointed at;
- LET points at program text (through another variable too), takes a temporary over, and
  copies another variable's string in string space;
- the collector packs the live strings at the top of memory in their address order;
- NEWSTT saves TXTPTR for CONT (OLDTEXT, $85) before each statement of a program; END,
  STOP and the break key save it and the line (OLDLIN, $83); CLEAR, RUN, NEW, an edited
  line and an error clear OLDTEXT's high byte; NEW ends the line with TXTPTR at TXTTAB-1.
"""
from __future__ import annotations

from basic.build import basic_rom
from basic.trapharness import TrapHarness


def after(keys: str) -> TrapHarness:
    h = TrapHarness(basic_rom().image, 4, "\n\n" + keys)
    h.run(60_000_000)
    return h


def word(h: TrapHarness, addr: int) -> int:
    return h.mem[addr] | h.mem[addr + 1] << 8


def strings(h: TrapHarness) -> bytes:
    """String space, FRETOP to MEMSIZ."""
    return bytes(h.mem[a] for a in range(word(h, 0x7B), word(h, 0x7F)))


def descriptor(h: TrapHarness, name: str) -> tuple[int, int]:
    """(length, pointer) of the simple string variable `name` (one letter)."""
    addr = word(h, 0x75)
    while addr < word(h, 0x77):
        if h.mem[addr] == ord(name) and h.mem[addr + 1] == 0x80:
            return h.mem[addr + 2], word(h, addr + 3)
        addr += 7
    raise KeyError(name)


def test_a_printed_temporary_gives_its_space_back():
    h = after("10 PRINT CHR$(65);LEN(CHR$(66));ASC(CHR$(67));VAL(STR$(5))\nRUN\n")
    assert word(h, 0x7B) == 0x1000
    h = after("10 IF CHR$(65)<CHR$(66) THEN PRINT\nRUN\n")
    assert word(h, 0x7B) == 0x1000


def test_a_function_result_is_made_before_its_argument_is_released():
    # "A" $0FFF, "B" $0FFE, "AB" $0FFC, then MID$'s "B" $0FFB; PRINT gives only that back
    h = after("PRINT MID$(CHR$(65)+CHR$(66),2)\n")
    assert word(h, 0x7B) == 0x0FFC
    assert strings(h) == b"ABBA"


def test_direct_mode_literals_are_copied_into_string_space():
    # fuzz_29: " .5" $0FFD, ".5" $0FFB (printed: given back), "" at $0FFD, then "AB" at
    # $0FFB before X+"AB" is ?TM
    h = after('PRINTMID$(STR$(.5),2)MID$("",3)"":T=X+"AB\n')
    assert word(h, 0x7B) == 0x0FFB
    assert strings(h) == b"AB .5"


def test_let_copies_only_another_variables_string():
    h = after('A$="XY":B$=A$:C$="":D$=C$\n')
    assert strings(h) == b"XYXY"
    assert descriptor(h, "A") == (2, 0x0FFE)
    assert descriptor(h, "B") == (2, 0x0FFC)
    assert descriptor(h, "C") == (0, 0x0FFC)      # the empty copy of the direct "" at FRETOP
    assert descriptor(h, "D") == (0, 0x0FFC)
    h = after('10 A$="XY":B$=A$\nRUN\n')          # program text is pointed at, even
    assert descriptor(h, "A") == descriptor(h, "B") == (2, 0x021A)   # through a variable
    assert word(h, 0x7B) == 0x1000


def test_the_collector_packs_live_strings_in_address_order():
    # A$ "A" $0FFF becomes garbage; B$ "B" $0FFE, C$ = ""+B$ $0FFD; FRE(0) collects
    h = after('A$=CHR$(65):B$=CHR$(66):A$="":C$=A$+B$:X=FRE(0)\n')
    assert word(h, 0x7B) == 0x0FFE
    assert descriptor(h, "B") == (1, 0x0FFF)
    assert descriptor(h, "C") == (1, 0x0FFE)
    assert descriptor(h, "A") == (0, 0x0FFE)


def test_conts_saved_position():
    # 10 PRINT 1 at $0212: its text $0216-$0218, the 0 ending it at $0219
    h = after("10 PRINT 1\nRUN\n")
    assert (word(h, 0x83), word(h, 0x85)) == (0, 0x0219)
    h = after("10 PRINT 1\nRUN\nNEW\nCONT\n")              # NEW: TXTTAB-1; CONT: nothing
    assert word(h, 0x85) == 0x0211
    assert "".join(h.out).endswith("NEW\n\nCONT\n\n")
    h = after("10 STOP\nRUN\n")
    assert (word(h, 0x83), word(h, 0x85)) == (10, 0x0217)
    h = after("10 STOP\nRUN\n20 X=1\n")                    # an edit: the high byte only
    assert (word(h, 0x83), word(h, 0x85)) == (10, 0x0017)
    h = after("10 X=1:Y=1/0\nRUN\n")                       # saved at the ':' before Y=
    assert (word(h, 0x83), word(h, 0x85)) == (0, 0x0019)
    h = after("10 INPUT A\nRUN\n\n")                       # the statement's start, the line
    assert (word(h, 0x83), word(h, 0x85)) == (10, 0x0211)


def test_read_leaves_the_pointer_at_the_field_end():
    # line 20 "DATA 1,," from $0223: the fields start after $0226 and $0227, 0 at $0228
    h = after("10 READ A,B$,C\n20 DATA 1,,\nRUN\n")
    assert word(h, 0x89) == 0x0228 and word(h, 0x87) == 20
    assert descriptor(h, "B") == (0, 0x0227)
