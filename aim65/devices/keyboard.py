"""The AIM-65 keyboard: an 8x8 matrix of switches read through the RIOT.

The RIOT's port A drives the columns (active low), port B reads the rows: a key
at (PA n, PB m) pulls PB m low while PA n is low; several columns driven low
read the AND (hardware reference section 4, monitor reference B2). The matrix
knows only which keys are down; who presses them, and when, is a typist's
business (`aim65/typist.py`).

`chord_for` gives the keys that type a character the way the monitor decodes
them (SHIFT and CTRL rules of B2); characters the keyboard cannot make at all
(lowercase, `|`, `~`, ...) have no chord.
"""
from __future__ import annotations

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
"""key name -> (column PA n, row PB m)"""

KEY_CODE = {name: ord(name) for name in MATRIX if len(name) == 1}
KEY_CODE.update({SPACE: 0x20, RETURN: 0x0D, DEL: 0x7F, ESC: 0x1B, F1: 0x5B, F2: 0x5D, F3: 0x5E,
                 PRINT: 0x5C, LF: 0x60})
"""the code the monitor's key table gives each key"""

MODIFIERS = (CTRL, LSHIFT, RSHIFT)


def shifted(code: int) -> int:
    """The monitor's SHIFT rule (B2): only codes with bit 6 = 0 change; LF gives `@`."""
    if code == 0x60:
        return 0x40
    if code & 0x40 or code & 0x0F == 0:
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
        if key not in (SPACE, RETURN):            # their row is masked while SHIFT is held
            chords.setdefault(shifted(code), (key, True, False))
    for key, code in KEY_CODE.items():
        if key not in (SPACE, RETURN):
            chords.setdefault(code & 0x3F, (key, False, True))
    return chords


CHORDS = _build_chords()


def chord_for(ch: str) -> tuple[str, bool, bool] | None:
    """The (key, shift, ctrl) that types character ch (newline = RETURN), or None."""
    code = 0x0D if ch == "\n" else ord(ch)
    return CHORDS.get(code)


def decode(key: str, shift: bool = False, ctrl: bool = False) -> int:
    """The code the monitor reads for a chord (B2 step 5)."""
    code = KEY_CODE[key]
    if ctrl:
        return code & 0x3F
    if shift:
        return shifted(code)
    return code


class Keyboard:
    """The switches. `press` puts keys down, `release` lets them all go."""

    def __init__(self, scheduler) -> None:
        self.scheduler = scheduler
        self._down: list[tuple[int, int]] = []
        self.chord: tuple[str, bool, bool] | None = None
        self._columns = lambda: 0xFF
        self.before_scan: list = []        # callback(columns, cycle) before every row read
        self.after_scan: list = []         # callback(columns, rows, cycle) after it

    @property
    def pressed(self) -> bool:
        return bool(self._down)

    def press(self, key: str, shift: bool = False, ctrl: bool = False) -> None:
        down = [MATRIX[key]]
        if shift:
            down.append(MATRIX[LSHIFT])
        if ctrl:
            down.append(MATRIX[CTRL])
        self._down = down
        self.chord = (key, shift, ctrl)

    def release(self) -> None:
        self._down = []
        self.chord = None

    def attach(self, riot) -> None:
        """Wire the matrix to a RIOT: port A columns out, port B rows in."""
        def columns() -> int:
            levels, driven = riot.output_levels("A")
            return (levels | ~driven) & 0xFF
        self._columns = columns
        riot.set_input_source("B", self.rows)

    def rows(self, cycle: int | None = None) -> tuple[int, int]:
        """(mask, levels) of port B for the columns driven low now."""
        columns = self._columns()
        now = self.scheduler.now if cycle is None else cycle
        for listener in self.before_scan:
            listener(columns, now)
        levels = 0xFF
        for col, row in self._down:
            if not columns & (1 << col):
                levels &= ~(1 << row)
        for listener in self.after_scan:
            listener(columns, levels, now)
        return 0xFF, levels & 0xFF
