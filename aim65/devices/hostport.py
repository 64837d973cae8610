"""The emulator-only host port at $A7F0-$A7FF (docs/machine.md): terminal, printer, tape.

Our monitor writes every terminal character to TERMOUT, printer characters to
PRINTER, and drives tape files through TAPEDATA/TAPECTL/TAPENAME. KEYCHAR
($A7F5, read) gives the character of a held key the matrix cannot make
(lowercase, `|` ...; keyboard.extended_code), 0 otherwise. The terminal
stream is kept raw (`terminal_bytes`) and in the conformance format
(`transcript`: CR as newline, rubout as backspace, bit 7 cleared).
"""
from __future__ import annotations

from aim65.devices.printer import Printer
from aim65.devices.tape import TapeDeck

BASE = 0xA7F0
TERMOUT, PRINTER, TAPEDATA, TAPECTL, TAPENAME, KEYCHAR = range(6)
TAPE_CLOSE, TAPE_READ, TAPE_WRITE = 0, 1, 2
OPEN_FAILED = 0x01


class HostPort:
    def __init__(self, printer: Printer | None = None, tape: TapeDeck | None = None, keyboard=None) -> None:
        self.printer = printer or Printer()
        self.keyboard = keyboard
        self.tape = tape or TapeDeck()
        self.terminal_bytes = bytearray()
        self._name: list[str] = []
        self._status = 0
        self.terminal_listeners: list = []     # callback(byte) for live front ends

    @property
    def transcript(self) -> str:
        return self.terminal_bytes.translate(_TO_TRANSCRIPT, b"\x0a\x8a").decode("latin-1")

    def clear_transcript(self) -> None:
        self.terminal_bytes = bytearray()

    def read(self, addr: int) -> int:
        reg = addr & 0x0F
        if reg == TAPEDATA:
            return self.tape.read_byte()
        if reg == TAPECTL:
            return self._status
        return 0          # KEYCHAR: keys the matrix cannot make are typed at GETKY now

    def peek(self, addr: int) -> int:
        return self._status if addr & 0x0F == TAPECTL else 0

    def write(self, addr: int, value: int) -> None:
        reg = addr & 0x0F
        if reg == TERMOUT:
            self.terminal_bytes.append(value)
            for listener in self.terminal_listeners:
                listener(value)
        elif reg == PRINTER:
            self.printer.put(value)
        elif reg == TAPEDATA:
            self.tape.write_byte(value)
        elif reg == TAPENAME:
            self._name.append(chr(value & 0x7F))
        elif reg == TAPECTL:
            name = "".join(self._name)
            self._name = []
            ok = True
            if value == TAPE_READ:
                ok = self.tape.open_read(name)
            elif value == TAPE_WRITE:
                ok = self.tape.open_write(name)
            else:
                self.tape.close()
            self._status = 0 if ok else OPEN_FAILED


def _transcript_table() -> bytes:
    table = bytearray(b & 0x7F for b in range(256))
    table[0x0D] = table[0x8D] = 0x0A
    return bytes(table)


_TO_TRANSCRIPT = _transcript_table()
