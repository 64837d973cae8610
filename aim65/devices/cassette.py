"""The AIM 65's two cassette decks at the pins of the system VIA (reference B5).

Wiring: PB4 / PB5 close the motor relay of tape 1 / tape 2 (1 = closed); PB7 is the
data line, written by T1 free-running with its PB7 output (ACR bits 7-6 = 11) while
CA2 is held low (record), read as an input otherwise.

This is the *ideal deck* the reference's transcripts were recorded with:

- One tape per unit. A tape moves while its relay line is 1, except while the
  machine waits for a key (the user's time is not tape time: the machine calls
  `pause` and `resume` around its key waits). A tape's position is its own motion
  time in CPU cycles (1 us at the AIM's 1 MHz) from the start of the tape.
- Recording: while T1 drives PB7 and CA2 is low, every PB7 change is recorded at
  the current position of each moving tape, erasing everything after it.
- Playing: otherwise PB7 reads the recorded level at the position of the moving
  tape (tape 1 first if both move), 1 before the first recorded change; with no
  tape moving PB7 floats to 1.
- `rewind` puts the tapes back to position 0.
- End of tape: when the ROM's bit reader waits on a tape that has run
  `END_OF_TAPE_CYCLES` past its last recorded change, the deck asks the scheduler
  to stop with `END_OF_TAPE` ("end of tape"). "The reader waits" is, by default,
  a run of `POLL_RUN` reads of port B each within `POLL_GAP` cycles of the last
  (the reader polling PB7 for an edge that never comes; the monitor's other reads
  of port B, TTYTST's, are far apart); a machine that knows the ROM can pass its
  own `reader_waiting()` predicate instead (e.g. "PC is in the bit reader").

A recording (`Tape.transitions`) is a list of (position, level) pairs: from that
position on the tape reads that level. That is all a WAV writer needs (a square
wave, level 1 before the first change) and all a WAV reader must produce
(threshold the samples, one pair per crossing, positions in cycles at CPU_HZ).

The deck owns the system VIA's port-B input source (only PB7 is driven from it);
the teletype drives PB3/PB6 with `set_input`.

A unit may instead hold a WAV file, with one of a recorder's two buttons down
(`play_wav`, `record_wav`; `tape_audio` does the sound):

- PLAY: the file's sound, decoded to edges, is the tape. Nothing is recorded on it.
- RECORD: the tape starts blank; what the AIM writes on it is written to the file
  (in the AIM's tones, with half a second of silence before it) at the end of each
  tape command (DU13: T1 off PB7 and both relays closed), and on `close`. The
  deck reads nothing back while its RECORD button is down (PB7 reads 1).
- Either button is pressed when the AIM first uses the unit: PLAY when the AIM
  listens (CA2 high, the play setting) with that unit's relay closed, RECORD when
  it writes with the relay closed; the tape stays at its start until then (the
  user starts the recorder when the monitor's dialogue has asked for the tape, so
  the time the monitor spent booting is not tape time). From then on the tape
  moves as the relay says, as an ideal deck's does.
"""
from __future__ import annotations

from bisect import bisect_left, bisect_right
from typing import Callable, Iterable

from aim65.devices import tape_audio
from aim65.devices.via6522 import PCR_CA2_OUTPUT

CPU_HZ = 1_000_000
END_OF_TAPE_CYCLES = 3_000_000
END_OF_TAPE = "end of tape"
POLL_GAP = 40
POLL_RUN = 256

RELAY_BITS = (0x10, 0x20)       # PB4: tape 1, PB5: tape 2
RELAYS = 0x30
PB7 = 0x80
ACR_T1_PB7_FREE_RUN = 0xC0
PLAY, RECORD = "play", "record"
WAV_LEAD_US = 500_000          # silence before a recording in its WAV file


class Tape:
    """One cassette's recording: PB7 levels by tape position (cycles from the start)."""

    def __init__(self, transitions: Iterable[tuple[int, int]] = ()) -> None:
        self._positions: list[int] = []
        self._levels: list[int] = []
        for position, level in transitions:
            self.record(position, level)

    @property
    def transitions(self) -> list[tuple[int, int]]:
        """The recorded changes as (position, level), in position order."""
        return list(zip(self._positions, self._levels))

    @property
    def last_change(self) -> int:
        """The position of the last recorded change (0 on a blank tape)."""
        return self._positions[-1] if self._positions else 0

    @property
    def blank(self) -> bool:
        return not self._positions

    def level_at(self, position: int) -> int:
        """The level the tape plays at position: that of the last change at or before it, else 1."""
        i = bisect_right(self._positions, position)
        return self._levels[i - 1] if i else 1

    def erase_from(self, position: int) -> None:
        """Erase every change at or after position."""
        i = bisect_left(self._positions, position)
        del self._positions[i:]
        del self._levels[i:]

    def erase_between(self, start: int, end: int) -> None:
        """Remove the changes in start..end-1: the level at start holds through (a dropout)."""
        i, j = bisect_left(self._positions, start), bisect_left(self._positions, end)
        level_after = self.level_at(end)
        del self._positions[i:j]
        del self._levels[i:j]
        if self.level_at(end) != level_after:
            self._positions.insert(i, end)
            self._levels.insert(i, level_after)

    def record(self, position: int, level: int) -> None:
        """Record a change to level at position; what followed it is erased."""
        level = 1 if level else 0
        self.erase_from(position)
        if self.level_at(position) != level:
            self._positions.append(position)
            self._levels.append(level)

    def clear(self) -> None:
        self.erase_from(0)


class CassetteDecks:
    """Tape units 1 and 2 on the system VIA (via6522.VIA6522) and the machine's scheduler.

    `tapes[0]` / `tapes[1]` are the cassettes in units 1 / 2; put a `Tape` there to
    load one. `pause(cycle)` / `resume(cycle)` bracket the machine's key waits.
    """

    def __init__(self, via, scheduler, reader_waiting: Callable[[], bool] | None = None,
                 end_of_tape_cycles: int = END_OF_TAPE_CYCLES) -> None:
        self.via = via
        self.scheduler = scheduler
        self.tapes = [Tape(), Tape()]
        self.end_of_tape_cycles = end_of_tape_cycles
        self.reader_waiting = reader_waiting
        self._paused_since: int | None = None
        self._paused_total = 0
        # per unit: position at the anchor, tape clock at the anchor, moving
        self._anchor_position = [0, 0]
        self._anchor_clock = [0, 0]
        self._moving = [False, False]
        self._pb7_out = 1
        self._last_read = None
        self._poll_run = 0
        # per unit: None (the ideal deck: always ready), PLAY or RECORD; the WAV file;
        # whether the button has been pressed yet; a recording not yet written out
        self.buttons: list[str | None] = [None, None]
        self.wav_paths: list[str | None] = [None, None]
        self.wav_options = {"rate": tape_audio.DEFAULT_RATE, "bits": tape_audio.DEFAULT_BITS}
        self._pressed = [True, True]
        self._unsaved = [False, False]
        now = scheduler.now
        levels, _ = via.output_levels("B")
        self._relays = levels
        self._set_motion(levels, now)
        self._pb7_out = (levels >> 7) & 1
        via.add_port_listener("B", self._port_changed)
        via.set_input_source("B", self._pb7_input)

    # ------------------------------------------------------------------ time and motion

    def _clock(self, cycle: int) -> int:
        """Tape time: CPU cycles less those spent waiting for keys."""
        paused = self._paused_total
        if self._paused_since is not None:
            paused += max(0, cycle - self._paused_since)
        return cycle - paused

    def position(self, unit: int, cycle: int | None = None) -> int:
        """Where tape `unit` (0 = tape 1, 1 = tape 2) is at cycle (default now)."""
        cycle = self.scheduler.now if cycle is None else cycle
        pos = self._anchor_position[unit]
        if self._moving[unit]:
            pos += self._clock(cycle) - self._anchor_clock[unit]
        return pos

    def moving(self, unit: int) -> bool:
        """Whether tape `unit`'s relay is closed (it moves whenever the machine is not waiting for a key)."""
        return self._moving[unit]

    def _set_motion(self, levels: int, cycle: int) -> None:
        self._relays = levels
        for unit, bit in enumerate(RELAY_BITS):
            moving = bool(levels & bit) and self._pressed[unit]
            if moving != self._moving[unit]:
                self._anchor_position[unit] = self.position(unit, cycle)
                self._anchor_clock[unit] = self._clock(cycle)
                self._moving[unit] = moving

    def pause(self, cycle: int | None = None) -> None:
        """The machine starts waiting for a key: tape time stops."""
        if self._paused_since is None:
            self._paused_since = self.scheduler.now if cycle is None else cycle

    def resume(self, cycle: int | None = None) -> None:
        """The wait for a key is over: tape time runs again."""
        if self._paused_since is not None:
            cycle = self.scheduler.now if cycle is None else cycle
            self._paused_total += max(0, cycle - self._paused_since)
            self._paused_since = None

    def rewind(self, unit: int | None = None) -> None:
        """Put tape `unit` (default both) back to position 0."""
        now = self.scheduler.now
        for u in (0, 1) if unit is None else (unit,):
            self._anchor_position[u] = 0
            self._anchor_clock[u] = self._clock(now)

    # ------------------------------------------------------------------ WAV files

    def play_wav(self, unit: int, path) -> None:
        """Put the sound of a WAV file in unit (0 = tape 1) with PLAY down (tape_audio.WavError
        if it cannot be read)."""
        edges = tape_audio.wav_transitions(path)
        self.tapes[unit] = Tape((round(t), level) for t, level in edges)
        self._use_button(unit, PLAY, path)

    def record_wav(self, unit: int, path, rate: int | None = None, bits: int | None = None) -> None:
        """A blank tape in unit with RECORD down; what is recorded goes to the WAV file at path."""
        self.tapes[unit] = Tape()
        if rate:
            self.wav_options["rate"] = rate
        if bits:
            self.wav_options["bits"] = bits
        self._use_button(unit, RECORD, path)

    def _use_button(self, unit: int, button: str, path) -> None:
        now = self.scheduler.now
        self._anchor_position[unit] = 0
        self._anchor_clock[unit] = self._clock(now)
        self._moving[unit] = False
        self.buttons[unit], self.wav_paths[unit] = button, str(path)
        self._pressed[unit] = False
        self._unsaved[unit] = False

    def _press(self, unit: int, cycle: int) -> None:
        """The user starts the recorder: the tape moves from its start from now on."""
        self._pressed[unit] = True
        self._anchor_position[unit] = 0
        self._anchor_clock[unit] = self._clock(cycle)
        self._moving[unit] = False
        self._set_motion(self._relays, cycle)

    def save(self, unit: int | None = None) -> None:
        """Write the recordings not yet written to their WAV files."""
        for u in (0, 1) if unit is None else (unit,):
            if self.buttons[u] == RECORD and self._unsaved[u]:
                self._unsaved[u] = False
                tape_audio.write_tape_wav(self.wav_paths[u], self.tapes[u].transitions,
                                          lead_us=WAV_LEAD_US, **self.wav_options)

    def close(self) -> None:
        self.save()

    # ------------------------------------------------------------------ recording

    @property
    def recording(self) -> bool:
        """T1 drives PB7 (ACR bits 7-6 = 11) and CA2 is held low."""
        via = self.via
        return (via.acr & ACR_T1_PB7_FREE_RUN) == ACR_T1_PB7_FREE_RUN and via.control_level("CA2") == 0

    def _port_changed(self, levels: int, driven: int, cycle: int) -> None:
        pb7 = (levels >> 7) & 1
        recording = self.recording
        if pb7 != self._pb7_out:
            self._pb7_out = pb7
            if recording:
                for unit in (0, 1):
                    if self.buttons[unit] == RECORD and not self._pressed[unit] and levels & RELAY_BITS[unit]:
                        self._press(unit, cycle)
                    if self._moving[unit] and self.buttons[unit] != PLAY:
                        self.tapes[unit].record(self.position(unit, cycle), pb7)
                        self._unsaved[unit] = True
        self._set_motion(levels, cycle)
        if not recording and levels & RELAYS == RELAYS:
            self.save()             # DU13 ends every tape command: both relays on, T1 off PB7

    # ------------------------------------------------------------------ playing

    def playing_unit(self) -> int | None:
        """The unit PB7 is read from: the first moving tape, or None."""
        if self._moving[0]:
            return 0
        if self._moving[1]:
            return 1
        return None

    @property
    def listening(self) -> bool:
        """CA2 is an output held high: the AIM's play setting (an input CA2 floats high too)."""
        return bool(self.via.pcr & PCR_CA2_OUTPUT) and self.via.control_level("CA2") == 1

    def _pb7_input(self, cycle: int) -> tuple[int, int]:
        if not all(self._pressed) and self.listening:
            for unit in (0, 1):
                if self.buttons[unit] == PLAY and not self._pressed[unit] and self._relays & RELAY_BITS[unit]:
                    self._press(unit, cycle)
        unit = self.playing_unit()
        if unit is None or self.via.acr & 0x80:
            self._last_read = cycle
            return 0, 0xFF
        if self.buttons[unit] == RECORD:
            return PB7, PB7
        tape = self.tapes[unit]
        pos = self.position(unit, cycle)
        self._check_end(tape, pos, cycle)
        return PB7, tape.level_at(pos) << 7

    def _check_end(self, tape: Tape, pos: int, cycle: int) -> None:
        last = self._last_read
        self._last_read = cycle
        if self.reader_waiting is None:
            self._poll_run = self._poll_run + 1 if last is not None and cycle - last <= POLL_GAP else 0
            waiting = self._poll_run >= POLL_RUN
        else:
            waiting = self.reader_waiting()
        if waiting and pos - tape.last_change > self.end_of_tape_cycles:
            self.scheduler.request_stop(END_OF_TAPE)
