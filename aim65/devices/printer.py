"""The printer as the host port sees it: 20-column lines on a paper tape.

Characters arrive one at a time (bit 7 ignored); $0D prints the line, and a 21st
character prints the full line first and starts the next one, as the thermal
printer wraps. Lines go to `lines` and, if given, to a file as they are printed.
"""
from __future__ import annotations

WIDTH = 20
CR = 0x0D


class Printer:
    def __init__(self, path=None) -> None:
        self.lines: list[str] = []
        self._line: list[str] = []
        self._file = None
        self.listeners: list = []          # callback(line, text) for each line printed
        if path:
            self.open(path)

    def open(self, path) -> None:
        """Write every line to the file at path as it is printed."""
        self._file = open(path, "w", encoding="latin-1")

    @property
    def pending(self) -> str:
        """The characters in the print head's line, not yet printed."""
        return "".join(self._line)

    def put(self, value: int) -> None:
        value &= 0x7F
        if value == CR:
            self._feed()
            return
        if len(self._line) >= WIDTH:
            self._feed()
        self._line.append(chr(value) if value >= 0x20 else " ")

    def _feed(self) -> None:
        line = "".join(self._line)
        self._line = []
        self.lines.append(line)
        for listener in self.listeners:
            listener(None, line)
        if self._file is not None:
            self._file.write(line + "\n")
            self._file.flush()

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None
