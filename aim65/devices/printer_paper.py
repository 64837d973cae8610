"""The printer's paper: what was printed, as dots, read back as text or drawn as a picture.

A line of paper is 20 characters of 5 dot columns (100 dot columns, left to right)
by 9 dot rows: the 7 rows of the glyphs and 2 blank rows that make the gap to the
next line (monitor reference B4). Each dot column is kept as an int, bit r = the
dot in row r (0 = top).

Reading a line as text (the transcript's printer section): a blank cell is a space,
a cell that is a glyph of the firmware's font is that glyph's character, anything
else (a glyph cut by lost strobes, dots in the gap rows) is `UNRECOGNISED`;
trailing spaces are removed. The font is given, or found in the monitor image from
the cells printed (`printer_font.FontFinder`), and found again if a later cell is
not in it.

The picture: white paper, dark round dots on a grid of `scale` pixels per dot, with
a blank dot column between characters and a margin around the text, as the AIM's
tape shows it.
"""
from __future__ import annotations

from aim65.devices.printer_font import BLANK, COLUMNS, ROWS, UNRECOGNISED, Font, FontFinder

CHARS = 20
DOT_COLUMNS = CHARS * COLUMNS
DOT_ROWS = 9                     # 7 glyph rows and the 2-row gap
GAP_ROWS_MASK = ((1 << DOT_ROWS) - 1) & ~((1 << ROWS) - 1)

# picture geometry, in dots
MARGIN_X = 4
MARGIN_Y = 2
CHAR_GAP = 1                     # blank dot columns between two characters
PAPER_COLOUR = (255, 255, 255)
DOT_COLOUR = (40, 40, 56)
DEFAULT_SCALE = 4                # pixels per dot


class PaperLine:
    """One printed line: 100 dot columns of 9 rows."""

    def __init__(self) -> None:
        self.columns = [0] * DOT_COLUMNS

    def set_dot(self, column: int, row: int) -> None:
        self.columns[column] |= 1 << row

    def dot(self, column: int, row: int) -> bool:
        return bool(self.columns[column] >> row & 1)

    def cell(self, index: int) -> bytes | None:
        """Character cell `index` (0-19) as 5 column bytes, or None if a gap row has a dot."""
        cols = self.columns[index * COLUMNS:(index + 1) * COLUMNS]
        if any(c & GAP_ROWS_MASK for c in cols):
            return None
        return bytes(cols)

    @property
    def blank(self) -> bool:
        return not any(self.columns)

    def dots(self) -> list[tuple[int, int]]:
        """Every dot as (column, row)."""
        return [(x, r) for x, c in enumerate(self.columns) for r in range(DOT_ROWS) if c >> r & 1]


class Paper:
    """The tape: the lines printed, in order, and their reading as text and as a picture."""

    def __init__(self, font: Font | bytes | None = None, image: bytes | None = None) -> None:
        self.lines: list[PaperLine] = []
        self.font = Font(font) if isinstance(font, (bytes, bytearray)) else font
        self._finder = FontFinder(image) if image is not None and font is None else None
        self._seen: set[bytes] = set()       # the distinct glyph-like cells printed so far
        self._tried: set[bytes] = set()      # cells the image was already searched for

    def add(self, line: PaperLine) -> None:
        self.lines.append(line)

    # -- text --------------------------------------------------------------

    def line_text(self, line: PaperLine) -> str:
        """The 20 characters of a line as the recognition reads them, trailing spaces removed."""
        cells = [line.cell(i) for i in range(CHARS)]
        self._learn(c for c in cells if c is not None and c != BLANK)
        out = []
        for cell in cells:
            if cell == BLANK:
                out.append(" ")
            else:
                char = self.font.char_for(cell) if cell is not None and self.font else None
                out.append(char or UNRECOGNISED)
        return "".join(out).rstrip(" ")

    def line_texts(self) -> list[str]:
        return [self.line_text(line) for line in self.lines]

    def text(self) -> str:
        """One text line per line of paper, each ended by a newline."""
        return "".join(t + "\n" for t in self.line_texts())

    def _learn(self, cells) -> None:
        """Note the cells printed; look for the font again if one of them is not in it."""
        new = set(cells) - self._seen
        self._seen |= new
        if self._finder is None:
            return
        unknown = {c for c in new if self.font is None or self.font.char_for(c) is None}
        if not unknown - self._tried:
            return
        self._tried |= unknown
        found = self._finder.locate(self._seen)
        if found is not None and (self.font is None or self._known(found) > self._known(self.font)):
            self.font = found

    def _known(self, font: Font) -> int:
        return sum(font.char_for(c) is not None for c in self._seen)

    # -- picture -----------------------------------------------------------

    @staticmethod
    def picture_size(lines: int, scale: int = DEFAULT_SCALE) -> tuple[int, int]:
        """(width, height) in pixels of the picture of `lines` lines."""
        width = 2 * MARGIN_X + CHARS * COLUMNS + (CHARS - 1) * CHAR_GAP
        return width * scale, (2 * MARGIN_Y + lines * DOT_ROWS) * scale

    @staticmethod
    def dot_box(line: int, column: int, row: int, scale: int = DEFAULT_SCALE) -> tuple[int, int, int, int]:
        """The pixel square (left, top, right, bottom; inclusive) of a dot of line `line`."""
        x = MARGIN_X + column + column // COLUMNS * CHAR_GAP
        y = MARGIN_Y + line * DOT_ROWS + row
        return x * scale, y * scale, (x + 1) * scale - 1, (y + 1) * scale - 1

    def picture(self, scale: int = DEFAULT_SCALE):
        """The tape as a Pillow image."""
        from PIL import Image, ImageDraw

        image = Image.new("RGB", self.picture_size(len(self.lines), scale), PAPER_COLOUR)
        draw = ImageDraw.Draw(image)
        for n, line in enumerate(self.lines):
            for column, row in line.dots():
                draw.ellipse(self.dot_box(n, column, row, scale), fill=DOT_COLOUR)
        return image

    def png(self, path, scale: int = DEFAULT_SCALE) -> None:
        """Write the picture of the tape to a PNG file."""
        self.picture(scale).save(path, format="PNG")
