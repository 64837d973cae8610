"""Key scripts: the `.keys` notation of the monitor transcripts, and raw BASIC key files.

Monitor notation (conformance-monitor README): every character is one key
(newline = RETURN), `{NAME}` names a key (`{RETURN}` `{SPACE}` `{ESC}` `{DEL}`
`{F1}`-`{F3}` `{LF}` `{PRINT}` `{CTRL-PRINT}`), `{CTRL-x}` / `{SHIFT-x}` hold a
modifier with key x, `{STEP}` `{RUN}` `{RESET}` `{REWIND}` are events, and
`{POLL n}` makes the next key go down at the n-th keyboard look that does not
wait. A raw key file (the BASIC transcripts) types every byte as it is: a
character the keyboard cannot make (lowercase, `|`) goes down as a stand-in
key while the keyboard routine is made to return the character itself.
"""
from __future__ import annotations

from dataclasses import dataclass

from aim65.devices import keyboard as kb

NAMED_KEYS = {"RETURN": kb.RETURN, "SPACE": kb.SPACE, "ESC": kb.ESC, "DEL": kb.DEL, "F1": kb.F1,
              "F2": kb.F2, "F3": kb.F3, "LF": kb.LF, "PRINT": kb.PRINT}
EVENTS = ("STEP", "RUN", "RESET", "REWIND")
STAND_IN = kb.SPACE


class KeyNotationError(ValueError):
    pass


@dataclass(frozen=True)
class Key:
    """Keys to put down together, how the display section writes them, and for a
    character the matrix cannot make the code the keyboard routine must return."""

    key: str
    shift: bool = False
    ctrl: bool = False
    label: str = ""
    code: int | None = None
    poll: int = 0
    at_get: bool = False           # also goes down at a GET (the raw BASIC scripts)

    @property
    def chord(self) -> tuple[str, bool, bool]:
        return self.key, self.shift, self.ctrl


@dataclass(frozen=True)
class Event:
    """A switch move, RESET or REWIND."""

    name: str

    @property
    def label(self) -> str:
        return "{" + self.name + "}"


def _label(ch: str) -> str:
    return {"\n": "{RETURN}", " ": "{SPACE}"}.get(ch, ch)


def _char_key(ch: str, label: str | None = None) -> Key:
    chord = kb.chord_for(ch)
    if chord is None:
        raise KeyNotationError(f"no key types {ch!r}")
    key, shift, ctrl = chord
    return Key(key, shift, ctrl, label or _label(ch))


def _named(name: str) -> Key:
    """A key name, a character, CTRL-x or SHIFT-x (without braces)."""
    label = "{" + name + "}"
    if name.startswith("CTRL-") and len(name) > 5:
        inner = _named(name[5:])
        return Key(inner.key, False, True, label)
    if name.startswith("SHIFT-") and len(name) > 6:
        inner = _named(name[6:])
        return Key(inner.key, True, False, label)
    if name in NAMED_KEYS:
        return Key(NAMED_KEYS[name], label=label)
    if len(name) == 1 and name in kb.MATRIX:
        return Key(name, label=label)
    raise KeyNotationError(f"unknown key {label}")


def parse_monitor_keys(text: str) -> list:
    """The events of a `.keys` file in the monitor notation."""
    items: list = []
    poll = 0
    i = 0
    while i < len(text):
        ch = text[i]
        if ch == "{":
            end = text.find("}", i)
            if end < 0:
                raise KeyNotationError(f"unclosed {{ at character {i}")
            name = text[i + 1:end]
            i = end + 1
            if name in EVENTS:
                items.append(Event(name))
                continue
            if name == "POLL" or name.startswith("POLL "):
                count = name[5:].strip() or "1"
                if not count.isdigit() or int(count) < 1:
                    raise KeyNotationError(f"bad count in {{{name}}}")
                poll = int(count)
                continue
            key = _named(name)
        else:
            i += 1
            key = _char_key(ch)
        if poll:
            key = Key(key.key, key.shift, key.ctrl, key.label, key.code, poll)
            poll = 0
        items.append(key)
    if poll:
        raise KeyNotationError("{POLL} at the end, with no key after it")
    return items


def parse_raw_keys(text: str) -> list:
    """Every character one key press (newline = RETURN), as the BASIC transcripts type; a
    program's GET takes the next key as a key wait would."""
    items = []
    for ch in text:
        chord = kb.chord_for(ch)
        if chord is not None:
            items.append(Key(*chord, label=_label(ch), at_get=True))
        elif ord(ch) < 0x100:
            items.append(Key(STAND_IN, label=_label(ch), code=ord(ch), at_get=True))
    return items


def raw_text_keys(text: str) -> list:
    """Text typed by a person at a terminal: as raw keys (newline = RETURN)."""
    return parse_raw_keys(text)
