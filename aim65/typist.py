"""Typists: who presses the AIM's keys, and when.

The keyboard is a matrix of switches (`aim65/devices/keyboard.py`); any
firmware scans it in its own way. A typist decides when a key goes down and
comes up again.

`ScriptTypist` types a key script exactly and reproducibly, as the conformance
transcripts were recorded (conformance-monitor README). It watches the
monitor's documented entry points, which our monitor and a genuine one both
have: entering GETKY (`$EC43`) is a key wait; entering RCHEK (`$E907`), BASIC's
break check (PA7 driven low alone and the rows read by code outside the
monitor) and GET (ROONEK entered from outside the monitor) are looks that do
not wait.
- A plain key, a switch move, RESET or REWIND takes effect at a key wait. A key
  goes down only after the firmware has once seen the keyboard empty since the
  last key came up; if it has not yet, the key goes down at the next scan that
  finds the matrix empty. The SPACE that pauses a running command is followed
  the same way: the key that resumes it goes down after the pause has seen the
  keyboard empty.
- A `{POLL n}` key goes down at the n-th look after the previous key came up
  (or at a key wait, if that comes first). A raw script's key (BASIC's) also goes
  down at a GET, which asks for the next key as a key wait does.
- A key stays down until the keyboard routine has decoded it (GETKY returns) or
  for HOLD_LIMIT cycles if nothing decodes it; the key that resumes a paused
  command stays down until the next look (that look waits for its release, so it
  is not counted). A character the matrix cannot make
  goes down as a stand-in key, and GETKY's result is replaced by the character.
- At every key event the display is noted (`lines`, the transcript's third
  section). With no key left at a key wait the run stops ("keywait").

`HumanTypist` types what a person types at a terminal, as a person does: keys
go down in the order typed, each when the firmware is next ready to look for a
new key (DEBKEY, the 5 ms debounce before each scan of GETKY, of RCHEK and of a
GET, after the last key's release has been seen), or when a program reads the
matrix itself (code below the monitor ROM, such as BASIC's break check), as a
person holds a key until the machine takes it; then it is held for a human time
and released for a human time. So F1 typed while a BASIC program runs goes down
at the program's next break check, however long a PRINT to the printer keeps it
from looking, and keys typed ahead wait for the next key wait, in order.
"""
from __future__ import annotations

from collections import deque

from aim65.firmware.entries import DEBKEY, ENTRY_POINTS, GETKY, MONITOR_ROM_START, RCHEK, ROONEK
from aim65.keynotation import Event, Key

GETTTY = ENTRY_POINTS["GETTTY"]
HOLD_LIMIT = 50_000          # 50 ms: a key nothing decodes comes up again
RESUME_HOLD_LIMIT = 5_000_000   # the key resuming a pause waits for the next look (5 s at most)
BREAK_COLUMNS = 0x7F         # BASIC's break check drives PA7 low alone
HUMAN_HOLD = 40_000          # a person holds a key 40 ms ...
HUMAN_GAP = 30_000           # ... and leaves 30 ms before the next


def _return_address(machine) -> tuple[int, int]:
    """(address the current subroutine returns to, SP after its RTS), read at its entry."""
    sp = machine.cpu.sp
    ram = machine.bus.ram
    lo, hi = ram[0x100 + ((sp + 1) & 0xFF)], ram[0x100 + ((sp + 2) & 0xFF)]
    return ((lo | hi << 8) + 1) & 0xFFFF, (sp + 2) & 0xFF


class _Typist:
    """What both typists share: the hooks, pressing, releasing, the GETKY result."""

    def __init__(self, machine) -> None:
        self.machine = machine
        self.keyboard = machine.keyboard
        self.down: Key | None = None
        self._release_token = None
        self._returns: dict[int, int] = {}         # GETKY return address -> SP after the RTS
        machine.add_fetch_hook(GETKY, self._getky_entry)

    def detach(self) -> None:
        self.machine.remove_fetch_hook(GETKY, self._getky_entry)
        for addr in list(self._returns):
            self.machine.remove_fetch_hook(addr, self._getky_return)
        self._returns.clear()

    @property
    def now(self) -> int:
        return self.machine.scheduler.now

    def _getky_entry(self, pc: int) -> bool:
        ret, sp = _return_address(self.machine)
        for stale in [addr for addr in self._returns if addr != ret]:
            # GETKY is not re-entered while it runs: an older call never returned (ESC)
            self.machine.remove_fetch_hook(stale, self._getky_return)
            del self._returns[stale]
        if ret not in self._returns:
            self.machine.add_fetch_hook(ret, self._getky_return)
        self._returns[ret] = sp
        self.machine.key_wait(True)
        return self.key_wait()

    def _getky_return(self, pc: int) -> bool:
        if self._returns.get(pc) != self.machine.cpu.sp:
            return False
        del self._returns[pc]
        self.machine.remove_fetch_hook(pc, self._getky_return)
        self.machine.key_wait(False)
        if self.down is not None:
            if self.down.code is not None:
                self.machine.cpu.a = self.down.code
            self.decoded()
        return False

    def press(self, key: Key, hold: int) -> None:
        self.keyboard.press(*key.chord)
        self.down = key
        sched = self.machine.scheduler
        sched.cancel(self._release_token)
        self._release_token = sched.schedule(self.now + hold, self._timed_release)

    def release(self) -> None:
        self.machine.scheduler.cancel(self._release_token)
        self._release_token = None
        self.keyboard.release()
        self.down = None

    def _timed_release(self, cycle: int) -> None:
        self._release_token = None
        if self.down is not None:
            self.timed_out()

    # what a typist does at each event
    def key_wait(self) -> bool:
        return False

    def decoded(self) -> None:
        self.release()

    def timed_out(self) -> None:
        self.release()


class ScriptTypist(_Typist):
    """Types a list of `Key`/`Event` items exactly (see the module docstring)."""

    def __init__(self, machine, items, on_event=None) -> None:
        super().__init__(machine)
        self.queue = deque(items)
        self.lines: list[str] = []
        self.on_event = on_event or machine.switch_event
        self._seen_empty = True
        self._pending = False
        self._resume_key = False          # the key down resumes a paused command
        self._looks = 0
        self.waiting_since: int | None = None
        machine.add_fetch_hook(RCHEK, self._rchek_entry)
        machine.add_fetch_hook(ROONEK, self._roonek_entry)
        machine.add_fetch_hook(GETTTY, self._gettty_entry)
        self.keyboard.before_scan.append(self._before_scan)
        self.keyboard.after_scan.append(self._after_scan)

    def detach(self) -> None:
        super().detach()
        self.machine.remove_fetch_hook(RCHEK, self._rchek_entry)
        self.machine.remove_fetch_hook(ROONEK, self._roonek_entry)
        self.machine.remove_fetch_hook(GETTTY, self._gettty_entry)
        self.keyboard.before_scan.remove(self._before_scan)
        self.keyboard.after_scan.remove(self._after_scan)

    def note(self, label: str) -> None:
        """A display line: the 20 positions as the chips hold them, and what happened."""
        self.lines.append(f"|{self.machine.display.transcript_text}| {label}")

    def add(self, items) -> None:
        self.queue.extend(items)

    # -- events from the machine ------------------------------------------

    def key_wait(self) -> bool:
        if self.down is not None:
            return False
        while self.queue and isinstance(self.queue[0], Event):
            event = self.queue.popleft()
            self.note(event.label)
            if event.name == "RESET":
                self._looks = 0
                self.machine.reset()
                return True
            self.on_event(event.name)
        if not self.queue:
            if self.waiting_since is None:
                self.waiting_since = self.now
            self.machine.scheduler.request_stop("keywait")
            return True
        if not self._seen_empty:
            self._pending = True
            return False
        self._press_next()
        return False

    def _gettty_entry(self, pc: int) -> bool:
        """The firmware waits for a character on the TTY line (IN=L, or the TTY setting);
        with no teletype attached nothing can come, and keys cannot reach it: the run ends."""
        if getattr(self.machine, "teletype", None) is not None:
            return False
        self.machine.scheduler.request_stop("keywait" if not self.queue else "waiting for the TTY")
        return True

    def _rchek_entry(self, pc: int) -> bool:
        self._look()
        if self._resume_key and self.down is not None:
            self.release()
        return False

    def _roonek_entry(self, pc: int) -> bool:
        ret, _ = _return_address(self.machine)
        if ret < MONITOR_ROM_START:
            head = self.queue[0] if self.queue else None
            if self.down is None and isinstance(head, Key) and head.at_get and not head.poll:
                self._press_next()
            else:
                self._look()
        return False

    def _before_scan(self, columns: int, cycle: int) -> None:
        if columns == BREAK_COLUMNS and self.machine.cpu.pc < MONITOR_ROM_START:
            self._look()

    def _after_scan(self, columns: int, rows: int, cycle: int) -> None:
        if self.down is None and rows == 0xFF:
            self._seen_empty = True
            if self._pending and self.queue and isinstance(self.queue[0], Key) and not self.queue[0].poll:
                self._press_next(resume=self._pending == "resume")

    def _look(self) -> None:
        if self.down is not None or not self.queue:
            return
        head = self.queue[0]
        if isinstance(head, Key) and head.poll:
            self._looks += 1
            if self._looks >= head.poll:
                self._press_next()

    # -- pressing -----------------------------------------------------------

    def _press_next(self, resume: bool = False) -> None:
        key = self.queue.popleft()
        self.waiting_since = None
        self.note(f"{{POLL {key.poll}}}{key.label} (poll)" if key.poll else key.label)
        self._pending = False
        self._seen_empty = False
        self._looks = 0
        self._resume_key = resume
        self.press(key, HOLD_LIMIT if not resume else RESUME_HOLD_LIMIT)

    def release(self) -> None:
        super().release()
        self._resume_key = False

    def timed_out(self) -> None:
        pause = self.down is not None and self.down.poll and self.down.key == "SPACE"
        self.release()
        if pause:
            self._pending = "resume"
        elif self._returns:
            # GETKY was entered and has not returned: it handled the key itself (LF,
            # PRINT, CTRL-PRINT) and waits for another without entering again
            self._pending = True


class HumanTypist(_Typist):
    """Types keys a person typed (see the module docstring). `stop_at_keywait`: stop the
    run at a key wait with nothing typed, so the front end can wait for the person."""

    def __init__(self, machine, stop_at_keywait: bool = True) -> None:
        super().__init__(machine)
        self.queue: deque = deque()
        self.stop_at_keywait = stop_at_keywait
        self.waiting = False
        self._free_at = 0                  # the next key may go down from this cycle on
        machine.add_fetch_hook(DEBKEY, self._look)
        self.keyboard.before_scan.append(self._before_scan)

    def detach(self) -> None:
        super().detach()
        self.machine.remove_fetch_hook(DEBKEY, self._look)
        self.keyboard.before_scan.remove(self._before_scan)

    def add(self, items) -> None:
        self.queue.extend(item for item in items if isinstance(item, Key))

    def clear(self) -> None:
        """Forget the keys typed and not yet down (a reset)."""
        self.queue.clear()

    def key_wait(self) -> bool:
        if self.down is not None or self.queue:
            self.waiting = False
            return False                   # GETKY's next scan takes the next key
        self.waiting = True
        if self.stop_at_keywait:
            self.machine.scheduler.request_stop("keywait")
            return True
        return False

    def _look(self, pc: int = 0) -> bool:
        """The firmware is about to look for a new key (DEBKEY, the 5 ms before each scan of
        GETKY, RCHEK and GET): the next key goes down for it."""
        if self.down is None and self.queue and self.now >= self._free_at:
            self.press(self.queue.popleft(), HUMAN_HOLD)
        return False

    def _before_scan(self, columns: int, cycle: int) -> None:
        if self.machine.cpu.pc < MONITOR_ROM_START:
            self._look()                   # a program reads the matrix (BASIC's break check)

    def release(self) -> None:
        super().release()
        self._free_at = self.now + HUMAN_GAP

    def decoded(self) -> None:
        pass                               # a person lets go in their own time
