"""The 6532 RIOT (RAM, I/O, timer): 128 bytes of RAM, two ports, interval timer, PA7 edge detect.

Spec: ../shared/reference/aim65-hardware.md section 4 and the 6532 data sheet.
On the AIM the RAM is at $A400-$A47F and the I/O at $A480-$A49F. The 128 bytes of
RAM are plain memory on the bus (code runs from them: the monitor builds small
routines there), so this model is the I/O part only: `read`/`write` take the
register offset the bus gives (0-$1F) and decode bits 0-4:

  I/O, A2 = 0: A1A0 = 0 DRA, 1 DDRA, 2 DRB, 3 DDRB (read and write)
  I/O, A2 = 1, write, A4 = 1: start the timer with N at /1 /8 /64 /1024 (A1A0);
                              A3 = 1 enables the timer IRQ ($A494-$A497, $A49C-$A49F)
  I/O, A2 = 1, write, A4 = 0: PA7 edge control: A0 = 1 rising / 0 falling, A1 = IRQ enable
  I/O, A2 = 1, read,  A0 = 0: the timer count; clears the timer flag; A3 sets the IRQ enable
  I/O, A2 = 1, read,  A0 = 1: flags: bit 7 timer, bit 6 PA7 edge; clears the PA7 flag

Timer (lazy, like the VIA's): a write of N at cycle w makes the counter read N from
w+1 and decrement every `divider` cycles; it reads 0 from w+1+N*divider, and one cycle
later it times out: the flag is set, the counter reads $FF and from then on
decrements once per cycle (wrapping through $FF). Reading or writing the timer
clears the flag (the count then goes on at 1 per cycle).

Ports have the VIA's pin API: `add_port_listener(port, cb(levels, driven, cycle))`,
`set_input_source(port, fn(cycle) -> (mask, levels))` asked at every read of that
port's data register, `set_input(port, mask, levels)` (eager; PA7 edges need it),
`output_levels(port)`. PA7 edges are detected on the pin, so a DRA/DDRA write that moves
an output PA7 counts too (input sources are only asked at reads: they make no edges).
Port A reads pin levels, port B reads the latch on output bits;
outside drivers are wired-AND with the outputs; undriven inputs read 1. The keyboard
model reads `output_levels("A")` from its port-B input source, so it sees every DRB read.
"""
from __future__ import annotations

from aim65.core.scheduler import NEVER
from aim65.devices.ports import PortPins, merge_drivers



DRA, DDRA, DRB, DDRB = 0, 1, 2, 3
DIVIDERS = (1, 8, 64, 1024)
FLAG_TIMER, FLAG_PA7 = 0x80, 0x40


class RIOT6532(PortPins):
    def __init__(self, scheduler, irq=None, name: str = "RIOT") -> None:
        self.scheduler = scheduler
        self.irq = irq
        self.name = name
        self._init_ports()
        # timer: counter reads _t_n0 at _t_t0, then decrements every _t_div cycles
        self._t_t0 = 0
        self._t_n0 = 0xFF
        self._t_div = 1024
        self._t_timeout = NEVER     # time-out not yet applied
        self._t_flag_cycle = None   # cycle of the last time-out (counter at 1/cycle since)
        self._event = None
        self._irq_level = False
        self.dra = self.ddra = self.drb = self.ddrb = 0
        self.flags = 0
        self.timer_irq_enabled = False
        self.pa7_irq_enabled = False
        self.pa7_rising = False
        self.reset()

    def reset(self) -> None:
        """RES: ports to inputs with zero latches, both interrupts disabled (timer keeps counting)."""
        now = self.scheduler.now
        self.dra = self.ddra = self.drb = self.ddrb = 0
        self.timer_irq_enabled = False
        self.pa7_irq_enabled = False
        self.pa7_rising = False
        self.flags &= ~FLAG_PA7
        self._after_change(now)

    # ------------------------------------------------------------------ pins API
    # (PortPins; write listeners get the register offset 0-31 of the I/O page)

    def _drive(self, port: str, mask: int, levels: int, release: bool = False) -> None:
        """Outside drivers changed (set_input, release_input): a PA7 active edge sets its flag."""
        now = self.scheduler.now
        old = self._pins(port, None)
        self._ext[port] = merge_drivers(self._ext[port], mask, levels, release)
        new = self._pins(port, None)
        if port == "A" and self._pa7_edge(old & 0x80, new & 0x80):
            self._after_change(now)

    def _pa7_edge(self, before: int, after: int) -> bool:
        """Set the PA7 flag if the pin moved in the selected direction (output or input)."""
        if before != after and bool(after) == self.pa7_rising:
            self.flags |= FLAG_PA7
            return True
        return False

    def output_levels(self, port: str) -> tuple[int, int]:
        """(levels, driven): driven = DDR, levels = latch on driven bits, 1 elsewhere."""
        if port == "A":
            driven, latch = self.ddra, self.dra
        else:
            driven, latch = self.ddrb, self.drb
        return (latch & driven) | (~driven & 0xFF), driven

    def timer_value(self, cycle: int | None = None) -> int:
        c = self.scheduler.now if cycle is None else cycle
        since = self._t_flag_cycle if self._t_flag_cycle is not None else self._t_timeout
        if c >= since:                       # timed out: 1 per cycle from $FF
            return (0xFF - (c - since)) & 0xFF
        if c < self._t_t0:
            return self._t_n0
        return (self._t_n0 - (c - self._t_t0) // self._t_div) & 0xFF

    def state(self) -> dict:
        now = self.scheduler.now
        self._catch_up(now)
        return {
            "name": self.name, "cycle": now,
            "DRA": self.dra, "DDRA": self.ddra, "DRB": self.drb, "DDRB": self.ddrb,
            "PA": self._pins("A", None), "PB": self._pins("B", None),
            "timer": self.timer_value(now), "divider": self._t_div,
            "flags": self.flags, "timer_irq_enabled": self.timer_irq_enabled,
            "pa7_irq_enabled": self.pa7_irq_enabled, "pa7_rising": self.pa7_rising,
            "IRQ": self._irq_level,
        }

    # ------------------------------------------------------------------ bus

    def read(self, addr: int) -> int:
        reg = addr & 0x1F
        now = self.scheduler.now
        self._catch_up(now)
        if not reg & 0x04:
            reg &= 3
            if reg == DRA:
                return self._pins("A", now)
            if reg == DDRA:
                return self.ddra
            if reg == DRB:
                inputs = self._pins("B", now)
                return (self.drb & self.ddrb) | (inputs & ~self.ddrb & 0xFF)
            return self.ddrb
        if reg & 0x01:
            value = self.flags
            if self.flags & FLAG_PA7:
                self.flags &= ~FLAG_PA7
                self._after_change(now)
            return value
        value = self.timer_value(now)
        self.timer_irq_enabled = bool(reg & 0x08)
        self.flags &= ~FLAG_TIMER
        self._after_change(now)
        return value

    def peek(self, addr: int) -> int:
        """What a read would return, without side effects (no flag clearing, no input sources)."""
        reg = addr & 0x1F
        self._catch_up(self.scheduler.now)
        if not reg & 0x04:
            reg &= 3
            if reg == DRA:
                return self._pins("A", None)
            if reg == DRB:
                return (self.drb & self.ddrb) | (self._pins("B", None) & ~self.ddrb & 0xFF)
            return self.ddra if reg == DDRA else self.ddrb
        return self.flags if reg & 0x01 else self.timer_value()

    def write(self, addr: int, value: int) -> None:
        value &= 0xFF
        reg = addr & 0x1F
        now = self.scheduler.now
        self._catch_up(now)
        if not reg & 0x04:
            r = reg & 3
            pa7_before = self._pins("A", None) & 0x80
            if r == DRA:
                self.dra = value
            elif r == DDRA:
                self.ddra = value
            elif r == DRB:
                self.drb = value
            else:
                self.ddrb = value
            self._pa7_edge(pa7_before, self._pins("A", None) & 0x80)
        elif reg & 0x10:
            self._t_div = DIVIDERS[reg & 3]
            self._t_t0 = now + 1
            self._t_n0 = value
            self._t_timeout = now + 1 + value * self._t_div + 1
            self._t_flag_cycle = None
            self.flags &= ~FLAG_TIMER
            self.timer_irq_enabled = bool(reg & 0x08)
        else:
            self.pa7_rising = bool(reg & 0x01)
            self.pa7_irq_enabled = bool(reg & 0x02)
        self._after_change(now)
        for callback in self._write_listeners:
            callback(reg, value, now)

    # ------------------------------------------------------------------ internals

    def _catch_up(self, now: int) -> None:
        if now >= self._t_timeout:
            self._t_flag_cycle = self._t_timeout
            self._t_timeout = NEVER
            self.flags |= FLAG_TIMER
            self._after_change(now)

    def _after_change(self, now: int) -> None:
        level = bool((self.flags & FLAG_TIMER and self.timer_irq_enabled)
                     or (self.flags & FLAG_PA7 and self.pa7_irq_enabled))
        if level != self._irq_level:
            self._irq_level = level
            if self.irq is not None:
                self.irq.set(self.name, level)
        if self._watched:
            self._notify_ports(now)
        want = self._t_timeout if self.timer_irq_enabled else NEVER
        current = self._event
        if current is not None and current[0] == want:
            return
        if current is not None:
            self.scheduler.cancel(current[1])
            self._event = None
        if want != NEVER:
            self._event = (want, self.scheduler.schedule(want, self._on_event))

    def _on_event(self, cycle: int) -> None:
        self._event = None
        self._catch_up(max(cycle, self.scheduler.now))
        self._after_change(self.scheduler.now)
