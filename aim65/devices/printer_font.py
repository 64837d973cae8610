"""The thermal printer's 5x7 font, and finding it in a monitor image to read the paper.

Monitor reference B4: the firmware keeps 64 glyphs of 5 bytes, one byte per dot
column from left to right, bit 0 the top dot, indexed by bits 0-5 of the character
(so a code prints as the glyph of `code & $3F`: indexes $00-$1F are `@`..`_`,
$20-$3F are ` `..`?`). The paper only has dots, so to read it back as text the
font the firmware used is needed: `locate_font` finds the 320-byte table in a ROM
image from the cells actually printed, so any firmware that follows B4 can be read.
"""
from __future__ import annotations

from collections import Counter

GLYPHS = 64
COLUMNS = 5                      # dot columns per glyph, one byte each
ROWS = 7                         # dot rows of a glyph (bits 0-6)
TABLE_BYTES = GLYPHS * COLUMNS
SPACE_INDEX = 0x20
BLANK = bytes(COLUMNS)
UNRECOGNISED = "~"               # a cell that is no glyph of the font (the AIM has no `~` glyph)
MIN_DISTINCT_GLYPHS = 48         # a plausible font table has at least this many different glyphs


def glyph_char(index: int) -> str:
    """The character glyph `index` (bits 0-5 of a code) shows: $00-$1F `@`..`_`, $20-$3F ` `..`?`."""
    index &= 0x3F
    return chr(0x40 + index) if index < 0x20 else chr(index)


def printed_char(code: int) -> str:
    """What the printer prints for a buffer byte: the glyph of its bits 0-5."""
    return glyph_char(code & 0x3F)


class Font:
    """A 320-byte glyph table and the reverse map from a cell's 5 column bytes to its character."""

    def __init__(self, table: bytes, origin: int | None = None) -> None:
        table = bytes(table)
        if len(table) != TABLE_BYTES:
            raise ValueError(f"a font table is {TABLE_BYTES} bytes, not {len(table)}")
        self.table = table
        self.origin = origin                 # where it was found in an image, if it was
        self._chars: dict[bytes, str] = {}
        for index in range(GLYPHS):
            # the first glyph wins if two look the same (the paper cannot tell them apart)
            self._chars.setdefault(self.glyph(index), glyph_char(index))

    def glyph(self, index: int) -> bytes:
        """The 5 column bytes of glyph `index` (bits 0-5 of a code)."""
        start = (index & 0x3F) * COLUMNS
        return self.table[start:start + COLUMNS]

    def char_for(self, cell: bytes) -> str | None:
        """The character whose glyph is exactly this cell, or None."""
        return self._chars.get(bytes(cell))


def _glyph_likeness(image: bytes, base: int) -> tuple[bool, int]:
    """How much the table at base looks like a 5x7 font: (a blank space, glyph-like slots).

    A glyph-like slot is non-blank, has 7-bit columns, and differs from the slots before it."""
    table = image[base:base + TABLE_BYTES]
    glyphs = [table[i:i + COLUMNS] for i in range(0, TABLE_BYTES, COLUMNS)]
    like = {g for g in glyphs if g != BLANK and max(g) < 0x80}
    return glyphs[SPACE_INDEX] == BLANK, len(like)


def _plausible(image: bytes, base: int) -> bool:
    """A blank space, 7-bit columns everywhere, and many different glyphs."""
    space, like = _glyph_likeness(image, base)
    return space and like >= MIN_DISTINCT_GLYPHS and max(image[base:base + TABLE_BYTES]) < 0x80


class FontFinder:
    """Finds the firmware's font in an image from the cells printed with it."""

    def __init__(self, image: bytes) -> None:
        self.image = bytes(image)
        self._plausible: list[int] | None = None

    def plausible_bases(self) -> list[int]:
        """Every offset where a table that looks like a 5x7 font starts (computed once)."""
        if self._plausible is None:
            image, found = self.image, []
            space = SPACE_INDEX * COLUMNS
            for base in range(len(image) - TABLE_BYTES + 1):
                if image[base + space:base + space + COLUMNS] == BLANK and _plausible(image, base):
                    found.append(base)
            self._plausible = found
        return self._plausible

    def locate(self, cells) -> Font | None:
        """The table that contains the most of these cells (5-byte patterns) at glyph positions.

        Each cell found at offset o votes for the bases o - 5*i (i = 0..63). Bases of
        plausible font tables are preferred: only if none of them holds any cell do
        the other bases count; among equal votes, the table most like a font wins.
        None if no cell occurs in the image at all.
        """
        cells = {bytes(c) for c in cells if bytes(c) != BLANK}
        if not cells:
            return None
        image, last = self.image, len(self.image) - TABLE_BYTES
        votes: Counter = Counter()
        for cell in cells:
            bases = set()
            at = image.find(cell)
            while at >= 0:
                bases.update(b for b in range(at, at - TABLE_BYTES, -COLUMNS) if 0 <= b <= last)
                at = image.find(cell, at + 1)
            votes.update(bases)
        plausible = [b for b in self.plausible_bases() if votes[b]]
        pool = plausible or list(votes)
        if not pool:
            return None
        # a table shifted by whole glyphs may hold the same cells: the one most like a font wins
        base = max(pool, key=lambda b: (votes[b], _glyph_likeness(image, b), -b))
        return Font(image[base:base + TABLE_BYTES], origin=base)
