"""The robot: six controller boards wired to the user 6522 VIA as Table IV-1 says.

    PA0-PA7  -> data lines, length bits 0-7, to all six registers
    PB6-PB7  -> data lines, length bits 8-9 (Table V-1)
    PB0-PB2  -> 74LS138 select C B A; Y0-Y5 through inverters to the register clocks
    PB4      <- AND of the six A=B outputs ("movement complete")
    PB3, PB5    not connected

A register loads at the instant the demultiplexer selects it (its clock rises),
with whatever the data lines carry at that instant; selecting 6 or 7 loads
nothing. So `POKE 40960, 64+K` loads register K with PB6 = 1, and the program's
final `POKE 40960, 0` re-selects controller 0 and loads it with what is still on
PA (and PB6/PB7 = 0). Undriven VIA pins (DDR bit 0) float high, as TTL inputs do.

Time: each board is caught up lazily (at every VIA port change, at every PB4
read, and at one scheduled event per moving leg: the cycle it reaches its target
or its stop). Nothing runs per instruction.

Power-up state (the thesis gives none): every leg fully retracted at 15.5 in,
counters 0 and registers cleared to 0 (the 74LS273's clear), so nothing moves.
Configurable with --legs-init, --counters-init, --registers-init.
Motor speed: DEFAULT_PPS screw turns (= encoder pulses) per second, --pps.
"""
from __future__ import annotations

from dataclasses import dataclass

from aim65.devices.via6522 import REGISTER_NAMES
from peripherals import ls138
from peripherals.andgate import and_all
from peripherals.board import ControllerBoard
from peripherals.inverter import invert
from peripherals.leg import MIN_LENGTH_IN, length_counts

CLOCK_HZ = 1_000_000
DEFAULT_PPS = 4.0
DEFAULT_LENGTH_IN = MIN_LENGTH_IN
LEGS = 6
PB4 = 0x10
SELECT_MASK = 0x07


def cycles_per_turn(pps: float) -> int:
    if not pps > 0:
        raise ValueError("--pps must be positive")
    return max(1, round(CLOCK_HZ / pps))



def data_lines(pa: int, pb: int) -> int:
    """The 10-bit value on the register inputs: PA0-7 = bits 0-7, PB6-7 = bits 8-9."""
    return (pa & 0xFF) | ((pb >> 6) & 3) << 8


class Robot:
    def __init__(self, via, scheduler, pps: float = DEFAULT_PPS, lengths_in=None,
                 counters=None, registers=None, trace=None) -> None:
        self.via = via
        self.scheduler = scheduler
        self.pps = pps
        self.trace = trace
        self._pa = via.output_levels("A")[0]
        self._pb = via.output_levels("B")[0]
        self.boards: list = []
        self._tokens: list = [None] * LEGS
        # observers (the debugger): fn(kind, detail, cycle) for "load" and "pb4" events
        self._listeners: list = []
        self._pb4_seen: bool | None = None
        # PB4 can only change at a board's next event: until then a read needs no catch-up.
        self._pb4 = 0
        self._pb4_until = -1
        self.power_up(lengths_in, counters, registers)
        via.add_port_listener("A", self._port_a_changed)
        via.add_port_listener("B", self._port_b_changed)
        via.set_input_source("B", self._port_b_inputs)
        if trace is not None:
            via.add_write_listener(self._via_written)

    def power_up(self, lengths_in=None, counters=None, registers=None) -> None:
        """Every board in its power-up state at the current cycle: the legs at lengths_in
        (default all retracted), the counters at their holes (default INT(32 L) - 496),
        the registers at the counters (default: nothing moves). The register clocks are
        at the levels the demultiplexer drives now."""
        lengths_in = list(lengths_in) if lengths_in is not None else [DEFAULT_LENGTH_IN] * LEGS
        counters = list(counters) if counters is not None else [length_counts(x) for x in lengths_in]
        registers = list(registers) if registers is not None else list(counters)
        for name, values in (("lengths", lengths_in), ("counters", counters), ("registers", registers)):
            if len(values) != LEGS:
                raise ValueError(f"{name}: need {LEGS} values, got {len(values)}")
        now = self.scheduler.now
        units = cycles_per_turn(self.pps)
        clocks = self._clock_levels()
        for k in range(LEGS):
            self.scheduler.cancel(self._tokens[k])
            self._tokens[k] = None
        self.boards = [ControllerBoard(k, lengths_in[k], counters[k], registers[k], units, now, self._log,
                                       clock_level=clocks[k])
                       for k in range(LEGS)]
        self._pb4_until = -1
        for k in range(LEGS):
            self._reschedule(k)
        if self._listeners:
            self._pb4_seen = self.movement_complete_at(now)

    # -- pins ------------------------------------------------------------------
    @property
    def select(self) -> int:
        return self._pb & SELECT_MASK

    @property
    def data(self) -> int:
        return data_lines(self._pa, self._pb)

    def _port_a_changed(self, levels: int, driven: int, cycle: int) -> None:
        self._pa = levels
        self._set_clocks(cycle)

    def _port_b_changed(self, levels: int, driven: int, cycle: int) -> None:
        self._pb = levels
        self._set_clocks(cycle)

    def _clock_levels(self) -> list[int]:
        """Demultiplexer -> inverters: the six register clock levels."""
        y = ls138.outputs(self.select)
        return [invert((y >> k) & 1) for k in range(LEGS)]

    def _set_clocks(self, cycle: int) -> None:
        data = self.data
        for k, (board, level) in enumerate(zip(self.boards, self._clock_levels())):
            if board.clock_register(level, data, cycle):
                self._reschedule(k)
                if self._listeners:
                    self._notify("load", {"leg": k, "value": board.register.value}, cycle)
                    self._check_pb4(cycle)

    def _port_b_inputs(self, cycle: int) -> tuple[int, int]:
        if cycle >= self._pb4_until:
            self._pb4 = PB4 if self.movement_complete_at(cycle) else 0
            upcoming = [c for c in (b.next_event_cycle() for b in self.boards) if c is not None]
            self._pb4_until = min(upcoming, default=float("inf"))
        return PB4, self._pb4

    # -- time ------------------------------------------------------------------
    def catch_up(self, cycle: int | None = None) -> None:
        cycle = self.scheduler.now if cycle is None else cycle
        for board in self.boards:
            board.catch_up(cycle)

    def movement_complete_at(self, cycle: int) -> bool:
        self.catch_up(cycle)
        return bool(and_all(board.a_eq_b for board in self.boards))

    def _reschedule(self, k: int) -> None:
        self._pb4_until = -1
        self.scheduler.cancel(self._tokens[k])
        self._tokens[k] = None
        when = self.boards[k].next_event_cycle()
        if when is not None:
            self._tokens[k] = self.scheduler.schedule(when, lambda cycle, k=k: self._leg_event(k, cycle))

    def _leg_event(self, k: int, cycle: int) -> None:
        self._tokens[k] = None
        self.boards[k].catch_up(cycle)
        self._reschedule(k)
        if self._listeners:
            self._check_pb4(cycle)

    # -- observers ---------------------------------------------------------------
    def add_listener(self, callback) -> None:
        """callback(kind, detail, cycle): kind "load" (detail leg, value) when a register
        latches, "pb4" (detail level) when the movement-complete line changes."""
        self._listeners.append(callback)
        self._pb4_seen = self.movement_complete_at(self.scheduler.now)

    def _notify(self, kind: str, detail: dict, cycle: int) -> None:
        for callback in self._listeners:
            callback(kind, detail, cycle)

    def _check_pb4(self, cycle: int) -> None:
        level = self.movement_complete_at(cycle)
        if level != self._pb4_seen:
            self._pb4_seen = level
            self._notify("pb4", {"level": int(level)}, cycle)

    # -- visible state -----------------------------------------------------------
    def report(self) -> dict:
        self.catch_up()
        return {
            "registers": [b.register.value for b in self.boards],
            "counters": [b.counter.value for b in self.boards],
            "motors": [b.motor for b in self.boards],
            "lengths_in": [b.leg.length_in for b in self.boards],
            "movement_complete": bool(and_all(b.a_eq_b for b in self.boards)),
        }

    # -- event log ---------------------------------------------------------------
    def _log(self, cycle: int, text: str) -> None:
        if self.trace is not None:
            self.trace.write(f"{cycle:>12} {cycle / CLOCK_HZ:11.6f}s  {text}\n")

    def _via_written(self, register: int, value: int, cycle: int) -> None:
        self.catch_up(cycle)
        self._log(cycle, f"VIA {REGISTER_NAMES[register]} <- {value} (${value:02X})")

    def close(self) -> None:
        if self.trace is not None:
            self.trace.flush()


# -- attaching to a machine ---------------------------------------------------------------------

@dataclass(frozen=True)
class RobotOptions:
    """How to build the robot on a machine's user VIA (a peripheral factory for MachineConfig)."""

    pps: float = DEFAULT_PPS
    lengths_in: tuple | None = None
    counters: tuple | None = None
    registers: tuple | None = None
    trace_path: str | None = None
    name: str = "robot"

    def __call__(self, machine) -> Robot:
        # line-buffered, so the log survives a crash of the run
        trace = open(self.trace_path, "w", encoding="utf-8", buffering=1) if self.trace_path else None
        return Robot(machine.user_via, machine.scheduler, pps=self.pps, lengths_in=self.lengths_in,
                     counters=self.counters, registers=self.registers, trace=trace)
