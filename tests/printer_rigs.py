"""A test ROM that prints the way the monitor reference (B4) says the firmware does, and its font.

The ROM runs a list of jobs from RAM at JOBS, then writes RESULT and waits for a key
(at the monitor's key-wait entry GETKY, $EC43: the run stops with "keywait").
A job is a kind byte and its data:
  KIND_TEXT: 20 character codes, printed with the test font (glyph of bits 0-5);
  KIND_FEED: nothing (a paper feed: the line cycle with no pattern);
  KIND_RAW:  90 pairs (port A, port B bits 0-1), the elements to fire at each dot;
  KIND_END:  the end of the list.
RESULT: RESULT_DONE after the last job, RESULT_DOWN when the start signal did not come
within two runs of the RIOT /1024 timer (the PRINTER DOWN case).

Each line (B4): PCR $C1 (motor on, CB1 falling, CA1 rising); wait for IFR bit 4 with the
RIOT timer at /1024 x $FF, twice at most; then 90 times: ORA := 0, wait for IFR bit 1,
invert PCR bit 0, count the dot, OR the PB0-PB1 pattern into port B and put the port A
one out, start T2 with 1700, compute the next dot's pattern, wait for T2, elements off;
then PCR $E1 (motor off).
"""
from __future__ import annotations

from rigs import assemble_monitor

from aim65.devices.printer_font import COLUMNS, glyph_char
from aim65.devices.printer_head import PrinterHead
from aim65.config import MachineConfig
from aim65.machine import Machine

JOBS = 0x0300
RESULT = 0x00F0
KIND_END, KIND_TEXT, KIND_FEED, KIND_RAW = 0, 1, 2, 3
RESULT_DONE, RESULT_DOWN = 0x01, 0xFF

# The test font, drawn row by row (top row first, '#' = a dot), for the characters of
# glyphs $00-$3F: '@'..'_' then ' '..'?'.
GLYPH_ROWS = {
    "@": ".###. #...# #.### #.#.# #.### #.... .###.",
    "A": ".###. #...# #...# ##### #...# #...# #...#",
    "B": "####. #...# #...# ####. #...# #...# ####.",
    "C": ".###. #...# #.... #.... #.... #...# .###.",
    "D": "###.. #..#. #...# #...# #...# #..#. ###..",
    "E": "##### #.... #.... ####. #.... #.... #####",
    "F": "##### #.... #.... ####. #.... #.... #....",
    "G": ".###. #...# #.... #.### #...# #...# .####",
    "H": "#...# #...# #...# ##### #...# #...# #...#",
    "I": ".###. ..#.. ..#.. ..#.. ..#.. ..#.. .###.",
    "J": "..### ...#. ...#. ...#. ...#. #..#. .##..",
    "K": "#...# #..#. #.#.. ##... #.#.. #..#. #...#",
    "L": "#.... #.... #.... #.... #.... #.... #####",
    "M": "#...# ##.## #.#.# #.#.# #...# #...# #...#",
    "N": "#...# #...# ##..# #.#.# #..## #...# #...#",
    "O": ".###. #...# #...# #...# #...# #...# .###.",
    "P": "####. #...# #...# ####. #.... #.... #....",
    "Q": ".###. #...# #...# #...# #.#.# #..#. .##.#",
    "R": "####. #...# #...# ####. #.#.. #..#. #...#",
    "S": ".#### #.... #.... .###. ....# ....# ####.",
    "T": "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#..",
    "U": "#...# #...# #...# #...# #...# #...# .###.",
    "V": "#...# #...# #...# #...# #...# .#.#. ..#..",
    "W": "#...# #...# #...# #.#.# #.#.# #.#.# .#.#.",
    "X": "#...# #...# .#.#. ..#.. .#.#. #...# #...#",
    "Y": "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#..",
    "Z": "##### ....# ...#. ..#.. .#... #.... #####",
    "[": ".###. .#... .#... .#... .#... .#... .###.",
    "\\": "..... #.... .#... ..#.. ...#. ....# .....",
    "]": ".###. ...#. ...#. ...#. ...#. ...#. .###.",
    "^": "..#.. .#.#. #...# ..... ..... ..... .....",
    "_": "..... ..... ..... ..... ..... ..... #####",
    " ": "..... ..... ..... ..... ..... ..... .....",
    "!": "..#.. ..#.. ..#.. ..#.. ..#.. ..... ..#..",
    '"': ".#.#. .#.#. .#.#. ..... ..... ..... .....",
    "#": ".#.#. .#.#. ##### .#.#. ##### .#.#. .#.#.",
    "$": "..#.. .#### #.#.. .###. ..#.# ####. ..#..",
    "%": "##... ##..# ...#. ..#.. .#... #..## ...##",
    "&": ".##.. #..#. #.#.. .#... #.#.# #..#. .##.#",
    "'": "..#.. ..#.. .#... ..... ..... ..... .....",
    "(": "...#. ..#.. .#... .#... .#... ..#.. ...#.",
    ")": ".#... ..#.. ...#. ...#. ...#. ..#.. .#...",
    "*": "..... ..#.. #.#.# .###. #.#.# ..#.. .....",
    "+": "..... ..#.. ..#.. ##### ..#.. ..#.. .....",
    ",": "..... ..... ..... ..... .##.. ..#.. .#...",
    "-": "..... ..... ..... ##### ..... ..... .....",
    ".": "..... ..... ..... ..... ..... .##.. .##..",
    "/": "..... ....# ...#. ..#.. .#... #.... .....",
    "0": ".###. #...# #..## #.#.# ##..# #...# .###.",
    "1": "..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###.",
    "2": ".###. #...# ....# ...#. ..#.. .#... #####",
    "3": "##### ...#. ..#.. ...#. ....# #...# .###.",
    "4": "...#. ..##. .#.#. #..#. ##### ...#. ...#.",
    "5": "##### #.... ####. ....# ....# #...# .###.",
    "6": "..##. .#... #.... ####. #...# #...# .###.",
    "7": "##### ....# ...#. ..#.. .#... .#... .#...",
    "8": ".###. #...# #...# .###. #...# #...# .###.",
    "9": ".###. #...# #...# .#### ....# ...#. .##..",
    ":": "..... .##.. .##.. ..... .##.. .##.. .....",
    ";": "..... .##.. .##.. ..... .##.. ..#.. .#...",
    "<": "...#. ..#.. .#... #.... .#... ..#.. ...#.",
    "=": "..... ..... ##### ..... ##### ..... .....",
    ">": ".#... ..#.. ...#. ....# ...#. ..#.. .#...",
    "?": ".###. #...# ....# ...#. ..#.. ..... ..#..",
}


def glyph_columns(char: str) -> bytes:
    """The 5 column bytes of a glyph of the test font (bit 0 = top row)."""
    rows = GLYPH_ROWS[char].split()
    return bytes(sum(1 << r for r, row in enumerate(rows) if row[c] == "#") for c in range(COLUMNS))


FONT = b"".join(glyph_columns(glyph_char(i)) for i in range(64))

FONT_SOURCE = "\n".join(".byte " + ",".join(f"${b:02X}" for b in FONT[i:i + 16])
                        for i in range(0, len(FONT), 16))

PRINTER_ROM = """
.alias ORB    $A800
.alias ORA    $A801
.alias DDRB   $A802
.alias DDRA   $A803
.alias T2CL   $A808
.alias T2CH   $A809
.alias PCR    $A80C
.alias IFR    $A80D
.alias IER    $A80E
.alias RINT   $A485
.alias DI1024 $A497

.alias JOBS   $%(jobs)04X
.alias RESULT $%(result)02X
.alias JP     $10           ; the current job
.alias FP     $12           ; a character's glyph
.alias DOT    $14           ; dots fired in this line
.alias PATA   $15           ; the next dot's elements: port A
.alias PATB   $16           ;   and PB0-PB1
.alias KIND   $17
.alias TRIES  $18
.alias BITS   $19           ; the row's bit in a glyph column (0 in the gap rows)
.alias COL    $1A           ; the glyph column of the next dot
.alias SIDE   $1B           ; 0: the left character of each pair, 1: the right one
.alias TMP    $1C
.alias TMPH   $1D
.alias CHLO   $0200         ; each character's glyph address
.alias CHHI   $0220

    ldx #$ff
    txs
    cld
    lda #$7f
    sta IER
    lda #$ff
    sta IFR
    lda #$e1
    sta PCR
    lda #$ff
    sta DDRA
    lda #$37
    sta DDRB
    lda #$00
    sta ORA
    lda #$34
    sta ORB
    lda #<JOBS
    sta JP
    lda #>JOBS
    sta JP+1
next_job:
    ldy #0
    lda (JP),y
    beq all_done
    sta KIND
    jsr print_line
    bcs down
    ldx KIND
    lda JP
    clc
    adc job_length,x
    sta JP
    bcc next_job
    inc JP+1
    jmp next_job
all_done:
    lda #%(done)d
    sta RESULT
    jmp idle
down:
    lda #%(down)d
    sta RESULT
idle:                       ; wait for a key: the run ends here
    jmp GETKY

job_length:
    .byte 1, 21, 1, 181

; print_line: one line cycle for the job at JP.  out: C = 1 printer down
print_line:
    lda KIND
    cmp #%(text)d
    bne pl_pattern
    jsr char_addresses
pl_pattern:
    lda #0
    sta DOT
    jsr pattern
    lda #$c1                ; motor on, CB1 falling, CA1 rising
    sta PCR
    lda #2
    sta TRIES
start_run:
    lda #$ff
    sta DI1024
wait_start:
    lda IFR
    and #$10
    bne dot_loop
    lda RINT
    bpl wait_start
    dec TRIES
    bne start_run
    lda #$e1                ; no start signal: motor off
    sta PCR
    sec
    rts
dot_loop:
    lda #0
    sta ORA                 ; elements off, CA1 flag cleared
wait_edge:
    lda IFR
    and #$02
    beq wait_edge
    lda PCR
    eor #$01                ; the next dot comes with the other edge
    sta PCR
    inc DOT
    lda ORB
    ora PATB
    sta ORB
    lda PATA
    sta ORA
    lda #<1700
    sta T2CL
    lda #>1700
    sta T2CH
    lda DOT
    cmp #90
    beq wait_t2
    jsr pattern
wait_t2:
    lda IFR
    and #$20
    beq wait_t2
    lda #0
    sta ORA
    lda ORB
    and #$fc
    sta ORB
    lda DOT
    cmp #90
    bne dot_loop
    lda #$e1                ; motor off
    sta PCR
    clc
    rts

; char_addresses: CHLO/CHHI := FONT + 5 * (code AND $3F) for the 20 codes at JP+1
char_addresses:
    ldx #0
    ldy #1
ca_next:
    lda #0
    sta TMPH
    lda (JP),y
    and #$3f
    sta TMP
    asl
    asl
    clc
    adc TMP
    bcc ca_add
    inc TMPH
ca_add:
    clc
    adc #<font
    sta CHLO,x
    lda TMPH
    adc #>font
    sta CHHI,x
    iny
    inx
    cpx #20
    bne ca_next
    rts

; pattern: PATA/PATB := the elements of dot number DOT (0-89) of the job
pattern:
    lda #0
    sta PATA
    sta PATB
    lda KIND
    cmp #%(feed)d
    beq pat_done
    bcs pat_raw
    lda DOT                 ; pass = row = DOT / 10, step = DOT mod 10
    ldx #0
pat_div:
    cmp #10
    bcc pat_row
    sbc #10
    inx
    bne pat_div
pat_row:
    tay
    lda row_bit,x
    sta BITS
    txa
    and #1
    tax                     ; X = 1 on odd passes (left to right)
    tya
    ldy #0                  ; Y = which half of the pair: 0 first, 1 second
    cmp #5
    bcc pat_half
    sbc #5
    iny
pat_half:
    cpx #0
    bne pat_odd
    eor #$ff                ; even pass, right to left: columns 5..1, right character first
    clc
    adc #5
    sta COL
    tya
    eor #1
    sta SIDE
    jmp pat_elements
pat_odd:
    sta COL                 ; odd pass, left to right: columns 1..5, left character first
    sty SIDE
pat_elements:
    ldx SIDE                ; element 0 (PB1) first: 10 shifts put it at PB1, element 9 at PA0
pat_element:
    lda CHLO,x
    sta FP
    lda CHHI,x
    sta FP+1
    ldy COL
    lda (FP),y
    and BITS
    cmp #1
    rol PATA
    rol PATB
    inx
    inx
    cpx #20
    bcc pat_element
pat_done:
    rts
pat_raw:
    lda DOT
    asl
    tay
    iny
    lda (JP),y
    sta PATA
    iny
    lda (JP),y
    sta PATB
    rts

row_bit:
    .byte $01, $02, $04, $08, $10, $20, $40, $00, $00

font:
%(font)s
"""


def printer_rom() -> bytes:
    """The test ROM's 8 KiB image (assembled once per source, cached)."""
    return assemble_monitor(
        PRINTER_ROM % {"jobs": JOBS, "result": RESULT, "done": RESULT_DONE, "down": RESULT_DOWN,
                       "text": KIND_TEXT, "feed": KIND_FEED, "font": FONT_SOURCE}
        + "\n.advance $EC43\nGETKY:\n    jmp GETKY\n")


def text_job(text: str) -> bytes:
    return bytes([KIND_TEXT]) + text.ljust(20).encode("latin-1")[:20]


def codes_job(codes) -> bytes:
    codes = bytes(codes)
    assert len(codes) == 20
    return bytes([KIND_TEXT]) + codes


def feed_job() -> bytes:
    return bytes([KIND_FEED])


def raw_job(patterns) -> bytes:
    """patterns: 90 (port A, port B) pairs."""
    assert len(patterns) == 90
    return bytes([KIND_RAW]) + b"".join(bytes([a, b]) for a, b in patterns)


def printer_machine(jobs, font_from_image: bool = True, **head_options):
    """A machine running the test ROM with the jobs in RAM and a print head on its system VIA."""
    image = printer_rom()
    # the board's own head switched off: the test's head, with the options under test, prints
    machine = Machine(MachineConfig(printer=False).with_rom('Z23+Z22', image))
    head = PrinterHead(machine.system_via, machine.scheduler,
                       monitor_image=image if font_from_image else None, **head_options)
    data = b"".join(jobs) + bytes([KIND_END])
    for i, b in enumerate(data):
        machine.poke(JOBS + i, b)
    return machine, head
