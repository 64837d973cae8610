"""The host keyboard as the AIM's: which host key types which AIM key.

One map for both interactive front ends (the panel and the line front end).
The AIM's keyboard types capitals only; with the caps lock on (the default) a
lowercase letter types its capital. With it off, a lowercase letter goes to the
firmware as its code (the keyboard routine returns it, as the raw BASIC key
scripts do), for programs that want lowercase in their strings.

    host key                AIM key
    a-z (caps lock on)      A-Z
    Enter                   RETURN
    Backspace, Delete       DEL
    Esc                     ESC
    [  ]  ^   F1 F2 F3      F1 F2 F3 (the AIM's codes for them are [ ] ^)
    \\                       PRINT
    `  (backquote)          LF (line feed of the printer's paper)
    @                       SHIFT-LF
    Ctrl-\\                  CTRL-PRINT (the printer on or off)
    Ctrl-A ... Ctrl-Z       CTRL-A ... CTRL-Z (but Ctrl-C: the front end's quit)

Characters the AIM cannot type (`_ { | } ~`, and other keys such as the arrows)
are not typed: the front end says so. The front end's own keys (reset, the
RUN/STEP switch, the caps lock, quit) are `CONTROLS`.
"""
from __future__ import annotations

from dataclasses import dataclass

from aim65.devices import keyboard as kb
from aim65.keynotation import STAND_IN, Key

CTRL_C = "\x03"

# the front end's own keys: host key name -> action
CONTROLS = {"f5": "reset", "f6": "step switch", "f7": "caps lock", "ctrl+c": "quit"}

# host key names (as the panel's library names them) -> the character they type at the AIM
NAMED = {"enter": "\r", "return": "\r", "backspace": "\x7f", "delete": "\x7f", "escape": "\x1b",
         "tab": None, "f1": "[", "f2": "]", "f3": "^", "ctrl+backslash": "\x1c", "ctrl+h": "\x7f",
         "ctrl+m": "\r", "ctrl+j": "\r", "ctrl+i": None, "ctrl+left_square_bracket": "\x1b"}

# what a legend shows: (host key, AIM key)
LEGEND = (("[", "F1"), ("]", "F2"), ("^", "F3"), ("\\", "PRINT"), ("`", "LF"),
          ("Ctrl-\\", "CTRL-PRINT"), ("Esc", "ESC"), ("Bksp", "DEL"))


KEY_NAMES = {"up": "Up arrow", "down": "Down arrow", "left": "Left arrow", "right": "Right arrow",
             "home": "Home", "end": "End", "insert": "Insert", "pageup": "Page Up", "pagedown": "Page Down",
             "shift+tab": "Shift-Tab", "tab": "Tab", "ctrl+i": "Tab", "unknown": "such"}


def key_name(name: str) -> str:
    """How a notice names a host key."""
    if name in KEY_NAMES:
        return KEY_NAMES[name]
    parts = [p.capitalize() if len(p) > 1 else p.upper() for p in name.replace("_", " ").split("+")]
    return "-".join(parts)


def describe(ch: str) -> str:
    """How a notice names a host character."""
    if ch == " ":
        return "SPACE"
    if ord(ch) < 0x20:
        return f"Ctrl-{chr(ord(ch) + 0x40)}"
    if ord(ch) == 0x7F:
        return "DEL"
    return repr(ch) if ch in "'\"" else f"'{ch}'"


@dataclass
class Typed:
    """What one host key gives: AIM keys to type, a front-end action, or a notice."""

    keys: tuple = ()
    action: str | None = None
    notice: str | None = None


class HostKeys:
    def __init__(self, caps_lock: bool = True) -> None:
        self.caps_lock = caps_lock

    def char(self, ch: str) -> Typed:
        """A character the host terminal sent."""
        if ch == CTRL_C:
            return Typed(action="quit")
        if ch == "\n":
            ch = "\r"
        if ch == "\x08":
            ch = "\x7f"
        if "a" <= ch <= "z":
            if self.caps_lock:
                ch = ch.upper()
            else:
                return Typed(keys=(Key(STAND_IN, label=ch, code=ord(ch), at_get=True),))
        chord = kb.chord_for("\n" if ch == "\r" else ch)
        if chord is None or ch in ("\x00", "\x09", "\x0b", "\x1f"):
            return Typed(notice=f"the AIM has no key for {describe(ch)}: not typed")
        label = {"\r": "{RETURN}", " ": "{SPACE}"}.get(ch, ch)
        return Typed(keys=(Key(*chord, label=label, at_get=True),))

    def text(self, text: str) -> list[Typed]:
        return [self.char(ch) for ch in text]

    def named(self, name: str, character: str | None = None) -> Typed:
        """A key as the panel's library names it ("f1", "enter", "ctrl+a", "a", ...), with the
        character it prints if any."""
        if name in CONTROLS:
            return Typed(action=CONTROLS[name])
        if name in NAMED:
            ch = NAMED[name]
            if ch is None:
                return Typed(notice=f"the AIM has no {key_name(name)} key: not typed")
            return self.char(ch)
        if name.startswith("ctrl+") and len(name) == 6 and name[5].isalpha():
            return self.char(chr(ord(name[5].upper()) - 0x40))
        if character is not None and len(character) == 1 and (character.isprintable() or character == " "):
            return self.char(character)
        return Typed(notice=f"the AIM has no {key_name(name)} key: not typed")


# a terminal's escape sequences for keys (xterm, rxvt, the Linux console): the key names
SS3_KEYS = {"P": "f1", "Q": "f2", "R": "f3", "S": "f4", "A": "up", "B": "down", "C": "right", "D": "left",
            "H": "home", "F": "end"}
CSI_FINAL_KEYS = {"A": "up", "B": "down", "C": "right", "D": "left", "H": "home", "F": "end",
                  "P": "f1", "Q": "f2", "R": "f3", "S": "f4", "Z": "shift+tab"}
CSI_TILDE_KEYS = {"1": "home", "2": "insert", "3": "delete", "4": "end", "5": "pageup", "6": "pagedown",
                  "11": "f1", "12": "f2", "13": "f3", "14": "f4", "15": "f5", "17": "f6", "18": "f7",
                  "19": "f8", "20": "f9", "21": "f10", "23": "f11", "24": "f12"}
LINUX_CONSOLE_KEYS = {"A": "f1", "B": "f2", "C": "f3", "D": "f4", "E": "f5"}


class TerminalInput:
    """Bytes from a terminal in raw mode -> what each key gives (escape sequences decoded).
    An escape sequence split across reads is kept until its end comes."""

    def __init__(self, keys: HostKeys) -> None:
        self.keys = keys
        self._pending = ""

    def feed(self, data: bytes, final: bool = True) -> list[Typed]:
        """The keys in data. final: nothing more is coming at once, so a lone ESC is the Esc key."""
        text = self._pending + data.decode("latin-1")
        self._pending = ""
        out: list[Typed] = []
        i = 0
        while i < len(text):
            ch = text[i]
            if ch != "\x1b":
                out.append(self.keys.char(ch))
                i += 1
                continue
            name, length = self._sequence(text, i)
            if name == "incomplete":
                if not final:
                    self._pending = text[i:]
                    break
                name, length = "escape", 1
            out.append(self.keys.named(name))
            i += length
        return out

    @staticmethod
    def _sequence(text: str, i: int) -> tuple[str, int]:
        """(key name, length) of the escape sequence at text[i] (an ESC)."""
        if i + 1 >= len(text):
            return "incomplete", 1
        kind = text[i + 1]
        if kind == "O":
            if i + 2 >= len(text):
                return "incomplete", 2
            return SS3_KEYS.get(text[i + 2], "unknown"), 3
        if kind != "[":
            return "escape", 1                       # Esc, then the next key on its own
        if i + 2 < len(text) and text[i + 2] == "[":  # the Linux console's F1-F5
            if i + 3 >= len(text):
                return "incomplete", 3
            return LINUX_CONSOLE_KEYS.get(text[i + 3], "unknown"), 4
        j = i + 2
        while j < len(text) and not 0x40 <= ord(text[j]) <= 0x7E:
            j += 1
        if j >= len(text):
            return "incomplete", j - i
        params, final = text[i + 2:j], text[j]
        first = params.split(";")[0]
        if final == "~":
            return CSI_TILDE_KEYS.get(first, "unknown"), j - i + 1
        return CSI_FINAL_KEYS.get(final, "unknown"), j - i + 1
