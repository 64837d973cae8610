"""The 20-character display: five DL1416 chips on the PIA's ports (hardware section 5).

Port A: PA0-1 digit address (inverted), PA2-6 active-low chip enables (PA2 =
positions 0-3 ... PA6 = positions 16-19), PA7 /W. Port B: PB0-6 the character,
PB7 = 1 for a character, 0 for a cursor-control write (bit 0 = cursor on).
A chip takes the data while its enable and /W are both low.
"""
from __future__ import annotations

WIDTH = 20
WRITE_LOW = 0x80


class Display:
    def __init__(self) -> None:
        self.codes = [0x20] * WIDTH       # what each position's chip holds (7 bits)
        self.cursors = [False] * WIDTH
        self._port_a = 0xFF
        self._port_b = 0xFF
        self.writes = 0

    @property
    def text(self) -> str:
        """The 20 characters shown now (codes outside $20-$7E as blanks)."""
        return "".join(chr(c) if 0x20 <= c < 0x7F else " " for c in self.codes)

    @property
    def transcript_text(self) -> str:
        """The 20 positions as the monitor transcripts write them: codes outside
        $20-$7E as {XX}."""
        return "".join(chr(c) if 0x20 <= c < 0x7F else f"{{{c:02X}}}" for c in self.codes)

    @property
    def cursor(self) -> int | None:
        """The first position with the hardware cursor on, or None."""
        for i, on in enumerate(self.cursors):
            if on:
                return i
        return None

    def attach(self, pia) -> None:
        pia.add_port_listener("A", lambda levels, driven, cycle: self.set_port_a(levels))
        pia.add_port_listener("B", lambda levels, driven, cycle: self.set_port_b(levels))

    def set_port_b(self, value: int) -> None:
        self._port_b = value & 0xFF
        self._strobe()

    def set_port_a(self, value: int) -> None:
        self._port_a = value & 0xFF
        self._strobe()

    def _strobe(self) -> None:
        a = self._port_a
        if a & WRITE_LOW:
            return
        enables = ~(a >> 2) & 0x1F
        if not enables:
            return
        digit = ~a & 0x03
        data = self._port_b
        for chip in range(5):
            if enables & (1 << chip):
                pos = chip * 4 + digit
                if data & 0x80:
                    self.codes[pos] = data & 0x7F
                else:
                    self.cursors[pos] = bool(data & 0x01)
                self.writes += 1
