"""A machine run live for a person: what both interactive front ends (the panel and the
line front end) share.

`LiveMachine` boots the machine, takes the host's keys (`hostkeys.py`: the key
map, the caps lock, the front end's own keys), and runs the machine in slices
(`step()`), telling the front end how long it may wait for the next key: not at
all while a program runs, until a key comes when the firmware waits for one
with nothing to happen meanwhile, a tick of real time when something is due (a
leg still moving, a line being printed) so emulated time goes on at about real
speed.

The run stops, with a notice, at `--max-cycles` (counted from power-up, as in
the scripted front end) and when the CPU fetches an instruction where there is
no memory (the monitor's N jumps to the $D000 socket: empty, the AIM would run
into garbage): the front end then waits for RESET or quit.
"""
from __future__ import annotations

import time

from aim65.core.scheduler import NEVER
from aim65.frontend.hostkeys import HostKeys, Typed
from aim65.frontend.scripted import BootError, boot
from aim65.typist import HumanTypist

SLICE_CYCLES = 20_000
IDLE_TICK_S = 0.01
IDLE_TICK_CYCLES = 10_000          # 10 ms at 1 MHz


class LiveMachine:
    def __init__(self, machine, enter_basic: bool = False, max_cycles: int | None = None,
                 after_dialogue=None, caps_lock: bool = True, run=None,
                 limit_name: str = "--max-cycles {n} (emulated cycles from power-up)") -> None:
        """max_cycles: the machine's cycle count at which the run stops (None: never).
        run(cycles) -> stop reason: how a slice runs (default machine.run; the debugger passes
        its own, which stops at breakpoints)."""
        self.machine = machine
        self.run_slice = run or machine.run
        self.limit_name = limit_name
        self.enter_basic = enter_basic
        self.max_cycles = max_cycles
        # BASIC's cold start answered (both RETURNs taken): after_dialogue(machine) -> a notice
        # (the command line's --load places the program then)
        self.after_dialogue = after_dialogue
        self.keys = HostKeys(caps_lock)
        self.typist = HumanTypist(machine)
        machine.use_typist(self.typist)
        machine.set_stop_on_open_bus(True)
        self.notice_listeners: list = []      # callback(text, lasting): lasting = an event of the run
        self.stopped: str | None = None       # why the machine does not run (until RESET)
        self.status = 0                       # the exit status the session ends with
        self.returns_typed = 0
        self._at_keywait = False

    # -- notices ----------------------------------------------------------------

    def notice(self, text: str, lasting: bool = False) -> None:
        for listener in self.notice_listeners:
            listener(text, lasting)

    @property
    def waiting(self) -> bool:
        """The firmware waits for a key and none is typed."""
        return self._at_keywait and not self.typist.queue and self.typist.down is None

    @property
    def caps_lock(self) -> bool:
        return self.keys.caps_lock

    # -- starting -----------------------------------------------------------------

    def boot(self) -> None:
        """Power up to the monitor's prompt (and key 5 for BASIC). Raises BootError."""
        reason = boot(self.machine, self.enter_basic, self.max_cycles)
        if reason == "limit":
            self._stop_at_limit()
        else:
            self._at_keywait = not self.enter_basic

    # -- keys ---------------------------------------------------------------------

    def press(self, typed: Typed) -> str | None:
        """Apply what a host key gives; returns "quit" when the person quits."""
        if typed.notice:
            self.notice(typed.notice)
        if typed.action == "quit":
            return "quit"
        if typed.action == "reset":
            self.reset()
        elif typed.action == "step switch":
            self.machine.step_switch = not self.machine.step_switch
            self.notice(f"the RUN/STEP switch on {'STEP' if self.machine.step_switch else 'RUN'}")
        elif typed.action == "caps lock":
            self.keys.caps_lock = not self.keys.caps_lock
            self.notice("caps lock " + ("on: lowercase typed as capitals" if self.keys.caps_lock
                                        else "off: lowercase typed as lowercase codes"))
        if typed.keys:
            if self.stopped:
                self.notice(f"the machine is stopped ({self.stopped}): F5 resets it")
                return None
            self.typist.add(typed.keys)
            self.returns_typed += sum(1 for key in typed.keys if key.key == "RETURN")
        return None

    def type_text(self, text: str) -> None:
        """Text typed by the front end itself (as if typed by the person, through the key map)."""
        for typed in self.keys.text(text):
            self.press(typed)

    def reset(self) -> None:
        """The RESET key: the machine's reset line; keys not yet typed are dropped."""
        self.typist.clear()
        if self.typist.down is not None:
            self.typist.release()
        self.machine.reset()
        self.stopped = None
        self._at_keywait = False
        self.notice("RESET", lasting=True)

    # -- running ------------------------------------------------------------------

    def step(self) -> float | None:
        """Run one slice. Returns how long the front end may wait for a key before the next
        step: 0 (go on at once), seconds, or None (until a key comes)."""
        if self.stopped:
            return None
        machine = self.machine
        if self.waiting:
            if machine.scheduler.next_event() == NEVER:
                return None
            start = time.monotonic()
            self.typist.stop_at_keywait = False
            try:
                self._run(IDLE_TICK_CYCLES)
            finally:
                self.typist.stop_at_keywait = True
            return max(0.0, IDLE_TICK_S - (time.monotonic() - start))
        self._at_keywait = False
        reason = self._run(SLICE_CYCLES)
        if reason == "keywait":
            self._at_keywait = True
            # the dialogue is over only once BASIC has taken both RETURNs
            if self.after_dialogue is not None and self.returns_typed >= 2:
                action, self.after_dialogue = self.after_dialogue, None
                self.notice(action(machine), lasting=True)
        return 0.0

    def _run(self, cycles: int) -> str:
        machine = self.machine
        if self.max_cycles is not None:
            cycles = min(cycles, self.max_cycles - machine.cycles)
            if cycles <= 0:
                self._stop_at_limit()
                return "limit"
        reason = self.run_slice(cycles)
        if reason in ("keywait", "limit", None):
            if reason == "limit" and self.max_cycles is not None and machine.cycles >= self.max_cycles:
                self._stop_at_limit()
            return reason
        if reason.startswith("no memory at"):
            # the scripted front end's end; here the AIM would run into the empty socket's garbage
            where = reason.rsplit(" ", 1)[-1]
            self._stop(f"no memory at ${where}",
                       f"the CPU fetched an instruction at ${where}, where there is no memory "
                       f"(an empty socket): the machine is stopped; F5 = RESET")
        else:
            self._stop(reason, f"stopped: {reason} at PC=${machine.cpu.pc:04X}; F5 = RESET")
        return reason

    def _stop_at_limit(self) -> None:
        self._stop("cycle limit", f"stopped by {self.limit_name.format(n=self.max_cycles)} "
                                  f"at PC=${self.machine.cpu.pc:04X}")

    def _stop(self, why: str, text: str) -> None:
        self.stopped = why
        self.status = 1
        self.notice(text, lasting=True)


__all__ = ["BootError", "LiveMachine"]
