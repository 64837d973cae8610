"""One controller board wired as Figure 4-5, with its motor channel, encoder and leg.

    demux Yk --inverter--> CLK of the register pair (74LS273 x2)  <-- data lines
    register (A) and counter (B) --> comparator chain (74LS85 x4) --> A>B, A=B, A<B
    A>B, A=B, A<B --> motor channel (forward / stop / backward) --> screw jack
    screw turns --> encoder + 74LS221 --> counter CLK (74LS191 x4)
    D/U = inverter(A>B) (A>B counts up), /CTEN = A=B (no counting once equal)
    A=B --> the six-input AND --> PB4

Time is lazy. The board knows its state at `self.cycle`; catch_up(cycle) replays
every encoder pulse up to that cycle (each one clocks the counter and re-evaluates
the comparator and motor), and next_event_cycle() says when the next thing that
changes a pin will happen (the motor stopping at its target, or stalling at a
stop), so the robot can schedule exactly one event per moving leg.
"""
from __future__ import annotations

from peripherals.encoder import ShaftEncoder
from peripherals.inverter import invert
from peripherals.leg import Leg
from peripherals.ls191 import CounterChain
from peripherals.ls273 import RegisterPair
from peripherals.ls85 import compare16
from peripherals.motor import DIRECTION, STOP, motor_mode


def _no_log(cycle: int, text: str) -> None:
    pass


class ControllerBoard:
    def __init__(self, index: int, length_in: float, counter: int, register: int,
                 units_per_turn: int, cycle: int = 0, log=_no_log, clock_level: int = 0) -> None:
        self.index = index
        self.log = log
        self.register = RegisterPair(register, clock_level)
        self.counter = CounterChain(counter)
        self.leg = Leg(length_in, units_per_turn)
        self.encoder = ShaftEncoder(units_per_turn)
        self.units_per_turn = units_per_turn
        self.cycle = cycle
        self.stalled = False
        self.motor = STOP
        self._evaluate(cycle)

    # -- outputs ---------------------------------------------------------------
    def comparator(self) -> tuple[int, int, int]:
        return compare16(self.register.value, self.counter.value)

    @property
    def a_eq_b(self) -> int:
        return self.comparator()[1]

    # -- inputs ----------------------------------------------------------------
    def clock_register(self, level: int, data: int, cycle: int) -> bool:
        """Drive the register clock (the inverted demultiplexer output).

        Returns True if this was the rising edge that loaded `data`.
        """
        self.catch_up(cycle)
        loaded = self.register.clock(level, data)
        if loaded:
            self.log(cycle, f"REG {self.index} <- {self.register.value} (counter {self.counter.value})")
            self._evaluate(cycle)
        return loaded

    def catch_up(self, cycle: int) -> None:
        """Bring leg, encoder and counter up to `cycle`."""
        if cycle < self.cycle:
            return
        leg = self.leg
        while self.motor != STOP:
            direction = DIRECTION[self.motor]
            position = leg.position
            hole = self.encoder.next_pulse(position, direction)
            stop = leg.stop_position(direction)
            if (hole - stop) * direction > 0:
                # The next hole lies past the mechanical stop: no more pulses.
                if not self.stalled:
                    reach = self.cycle + abs(stop - position)
                    if reach <= cycle:
                        leg.position = stop
                        self.stalled = True
                        self.log(reach, f"LEG {self.index} stalled at its stop, {leg.length_in:.3f} in, "
                                        f"motor {self.motor} (counter {self.counter.value}, "
                                        f"register {self.register.value})")
                    else:
                        leg.position = position + direction * (cycle - self.cycle)
                break
            at = self.cycle + abs(hole - position)
            if at > cycle:
                leg.position = position + direction * (cycle - self.cycle)
                break
            leg.position = hole
            self.cycle = at
            gt, eq, _ = self.comparator()
            self.counter.pulse(down=invert(gt), enable_n=eq)
            self._evaluate(at)
        self.cycle = cycle

    def next_event_cycle(self) -> int | None:
        """Cycle of the next pin change (target reached) or stall, None if idle."""
        if self.motor == STOP:
            return None
        direction = DIRECTION[self.motor]
        pulses_needed = abs(self.register.value - self.counter.value)
        position = self.leg.position
        first = abs(self.encoder.next_pulse(position, direction) - position)
        to_target = first + (pulses_needed - 1) * self.units_per_turn
        to_stop = abs(self.leg.stop_position(direction) - position)
        if to_target <= to_stop:
            return self.cycle + to_target
        return None if self.stalled else self.cycle + to_stop

    # -- internals ---------------------------------------------------------------
    def _evaluate(self, cycle: int) -> None:
        mode = motor_mode(*self.comparator())
        if mode == self.motor:
            return
        before, self.motor = self.motor, mode
        self.stalled = False
        if mode == STOP:
            self.log(cycle, f"LEG {self.index} stop at {self.leg.length_in:.3f} in "
                            f"(counter {self.counter.value} = register)")
        else:
            verb = "start" if before == STOP else "reverse"
            self.log(cycle, f"LEG {self.index} {verb} {mode} from {self.leg.length_in:.3f} in "
                            f"(counter {self.counter.value} -> register {self.register.value})")
