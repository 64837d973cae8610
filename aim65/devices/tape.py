"""Tape files for the host port: `NAME.tap` in a folder, plain bytes.

The monitor opens a file by name for reading or writing through the host port;
a BASIC SAVE is readable text, and reading past the end gives $1A (the end mark
BASIC's LOAD stops at).
"""
from __future__ import annotations

from pathlib import Path

END_OF_FILE = 0x1A


class TapeDeck:
    def __init__(self, folder: str | Path = ".") -> None:
        self.folder = Path(folder)
        self._reading: bytes | None = None
        self._pos = 0
        self._writing: bytearray | None = None
        self._write_path: Path | None = None

    def path_for(self, name: str) -> Path:
        name = name.strip() or "NONAME"
        return self.folder / f"{name}.tap"

    def open_read(self, name: str) -> bool:
        self.close()
        path = self.path_for(name)
        try:
            self._reading = path.read_bytes()
        except OSError:
            return False
        self._pos = 0
        return True

    def open_write(self, name: str) -> bool:
        self.close()
        self._writing = bytearray()
        self._write_path = self.path_for(name)
        return True

    def read_byte(self) -> int:
        data = self._reading
        if data is None or self._pos >= len(data):
            return END_OF_FILE
        b = data[self._pos]
        self._pos += 1
        return b

    def write_byte(self, value: int) -> None:
        if self._writing is not None:
            self._writing.append(value & 0xFF)

    def close(self) -> None:
        if self._writing is not None and self._write_path is not None:
            self.folder.mkdir(parents=True, exist_ok=True)
            self._write_path.write_bytes(bytes(self._writing))
        self._writing = None
        self._write_path = None
        self._reading = None
        self._pos = 0
