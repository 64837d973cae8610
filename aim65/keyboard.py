"""The AIM-65 keyboard: an 8x8 matrix read through the RIOT, and the typing model.

The RIOT's port A drives the columns (active low), port B reads the rows: a key
at (PA n, PB m) pulls PB m low while PA n is low (hardware section 4).

Typing model (docs/machine.md): text to type waits in a queue. A read of the
rows with every column strobed (DRA2 = $00) and no key down is an *idle poll*:
the monitor is waiting for a key. At an idle poll the next queued key goes down,
with CTRL/SHIFT as its character needs, and stays down for `hold_cycles`, longer
than the monitor's 5 ms debounce. The first read after the release reports no
key without pressing one, so the monitor's rollover logic sees every release;
the following key goes down at a later idle poll. An idle poll with an empty
queue asks the scheduler to stop with "keywait", and the front end decides what
comes next (end of script, or sleep until the user types). `press_now` puts a
key down at once (F1 = break, which BASIC checks between statements without
waiting).

Characters the AIM's keyboard has no key for (lowercase, `|`, ...) are typed as
a stand-in key (the capital, or SPACE) while the host port's KEYCHAR register
($A7F5) gives the character itself; our monitor's key decoding uses it.
"""
from __future__ import annotations

from collections import deque

HOLD_CYCLES = 7000
ALL_COLUMNS = 0x00

# key name -> (column PA n, row PB m), hardware section 4
SPACE, RETURN, CTRL, LSHIFT, RSHIFT = "SPACE", "RETURN", "CTRL", "LSHIFT", "RSHIFT"
LF, PRINT, DEL, ESC, F1, F2, F3 = "LF", "PRINT", "DEL", "ESC", "F1", "F2", "F3"

_ROWS = [
    [SPACE, None, None, RETURN, CTRL, LSHIFT, RSHIFT, None],
    [None, LF, PRINT, None, None, None, DEL, None],
    [".", "L", "P", "-", ":", "0", ";", "/"],
    ["M", "J", "I", "O", "9", "8", "K", ","],
    ["B", "G", "Y", "U", "7", "6", "H", "N"],
    ["C", "D", "R", "T", "5", "4", "F", "V"],
    ["Z", "A", "W", "E", "3", "2", "S", "X"],
    [None, None, ESC, "Q", "1", F3, F2, F1],
]

MATRIX: dict[str, tuple[int, int]] = {
    name: (col, row) for row, names in enumerate(_ROWS) for col, name in enumerate(names) if name
}

# the code the monitor's table gives each key
KEY_CODE = {name: ord(name) for name in MATRIX if len(name) == 1}
KEY_CODE.update({SPACE: 0x20, RETURN: 0x0D, DEL: 0x7F, ESC: 0x1B, F1: 0x5B, F2: 0x5D, F3: 0x5E,
                 PRINT: 0x5C, LF: 0x60})


def _shifted(code: int) -> int:
    """The monitor's SHIFT rule for non-letters (hardware section 4)."""
    if code == 0x60:
        return 0x40
    if code & 0x0F == 0:
        return code
    if code & 0x0F >= 0x0C:
        return code | 0x10
    return code & ~0x10


def _build_chords() -> dict[int, tuple[str, bool, bool]]:
    """character code -> (key, shift, ctrl): the simplest chord that types it."""
    chords: dict[int, tuple[str, bool, bool]] = {}
    for key, code in KEY_CODE.items():
        chords.setdefault(code, (key, False, False))
    for key, code in KEY_CODE.items():
        if not ("A" <= key <= "Z" and len(key) == 1):
            chords.setdefault(_shifted(code), (key, True, False))
    for key, code in KEY_CODE.items():
        chords.setdefault(code & 0x3F, (key, False, True))
    return chords


CHORDS = _build_chords()


def chord_for(ch: str) -> tuple[str, bool, bool] | None:
    """The (key, shift, ctrl) that types character ch, or None if the keyboard has none.

    A lowercase letter gives its capital's key, another printable character the
    matrix cannot make gives SPACE: see `extended_code`.
    """
    if ch == "\n":
        ch = "\r"
    code = ord(ch)
    if 0x61 <= code <= 0x7A:          # the keyboard has capitals only
        code -= 0x20
    chord = CHORDS.get(code)
    if chord is None and 0x20 <= code <= 0x7E:
        chord = (SPACE, False, False)
    return chord


def extended_code(ch: str) -> int:
    """The code the host port's KEYCHAR register gives while ch's key is held.

    0 for every character the matrix can make (the monitor decodes those), else
    the character itself: lowercase letters, `|`, `_`, braces, `~` and the
    backquote, which conformance scripts type although the AIM's keyboard has
    no keys for them.
    """
    if ch == "\n":
        return 0
    code = ord(ch)
    if code > 0x7F or code in CHORDS:
        return 0
    return code if 0x20 <= code <= 0x7E else 0


class Keyboard:
    def __init__(self, scheduler, hold_cycles: int = HOLD_CYCLES) -> None:
        self.scheduler = scheduler
        self.hold_cycles = hold_cycles
        self.queue: deque = deque()
        self._down: list[tuple[int, int]] = []    # (column, row) of the keys down now
        self._release_at = 0
        self._extended = 0
        self.waiting = False          # the last idle poll found the queue empty
        self.stop_at_keywait = True   # False: let the monitor poll on (time goes on while idle)
        self.idle_polls = 0
        self._columns = lambda: 0xFF  # port A levels, set by attach()

    # -- feeding keys -----------------------------------------------------

    def type(self, text: str) -> None:
        """Queue characters to type (newline = RETURN, '[' = F1, $1B = ESC, $7F = DEL)."""
        for ch in text:
            chord = chord_for(ch)
            if chord is not None:
                self.queue.append(chord + (extended_code(ch),))

    def type_key(self, key: str, shift: bool = False, ctrl: bool = False) -> None:
        """Queue one key by name (e.g. "PRINT", "LF"), with modifiers."""
        self.queue.append((key, shift, ctrl, 0))

    def press_now(self, key: str, shift: bool = False, ctrl: bool = False) -> None:
        """Put a key down at once, not waiting for an idle poll (the break key)."""
        self._press((key, shift, ctrl, 0), self.scheduler.now)

    def _press(self, chord, now: int) -> None:
        key, shift, ctrl, self._extended = chord
        down = [MATRIX[key]]
        if shift:
            down.append(MATRIX[LSHIFT])
        if ctrl:
            down.append(MATRIX[CTRL])
        self._down = down
        self._release_at = now + self.hold_cycles
        self.waiting = False

    @property
    def pressed(self) -> bool:
        return bool(self._down) and self.scheduler.now < self._release_at

    def held_extended_code(self) -> int:
        """KEYCHAR: the extended character of the key held now (see extended_code), or 0."""
        return self._extended if self.pressed else 0

    # -- the matrix, as the RIOT's port B sees it ------------------------

    def attach(self, riot) -> None:
        """Wire the matrix to a RIOT: port A columns out, port B rows in."""
        def columns() -> int:
            levels, driven = riot.output_levels("A")
            return (levels | ~driven) & 0xFF
        self._columns = columns
        riot.set_input_source("B", self.rows)

    def rows(self, cycle: int | None = None) -> tuple[int, int]:
        """(mask, levels) of port B for the columns strobed now; applies the typing model."""
        now = self.scheduler.now if cycle is None else cycle
        columns = self._columns()
        if self._down and now >= self._release_at:
            # this read sees the release; only a later idle poll may press again
            self._down = []
        elif not self._down and columns == ALL_COLUMNS:
            self.idle_polls += 1
            if self.queue:
                self._press(self.queue.popleft(), now)
            else:
                self.waiting = True
                if self.stop_at_keywait:
                    self.scheduler.request_stop("keywait")
        levels = 0xFF
        for col, row in self._down:
            if not columns & (1 << col):
                levels &= ~(1 << row)
        return 0xFF, levels & 0xFF
