"""The 6522 VIA (versatile interface adapter): ports, timers, shift register, handshakes.

Spec: ../shared/reference/aim65-hardware.md section 2; API: docs/machine.md "The 6522 VIA".

The chip never runs per instruction. Each timer remembers the cycle it was loaded
and the value it was loaded with; counters and flags are computed from
`scheduler.now` when the CPU touches a register. An event is scheduled only when
something must happen without a read: a time-out whose interrupt is enabled, a PB7
change somebody listens to, a shift-register completion with its interrupt enabled.

Timing model (a register access happens at `scheduler.now`, the cycle at which the
accessing instruction started). For a counter write of N at cycle w:
  - the counter reads N at w+1, N-1 at w+2, ..., 0 at w+N+1, $FFFF at w+N+2;
  - the time-out (IFR6/IFR5 set, PB7 change) is at w+N+2, i.e. N+1.5 cycles after the
    write rounded up to the first whole cycle at which it is visible;
  - T1 free-run: $FFFF for one cycle, then the latch is reloaded: period N+2 cycles.
    A latch written during a period is used from the next reload on.
  - after a one-shot time-out the counter keeps decrementing through $FFFF and
    IFR6/IFR5 is not set again until the next T1C-H/T2C-H write.

Pins:
  - Output pins are the ORx latch bits. A pin driven from outside (set_input or an
    input source) is wired-AND with the latch, so a board can load an output pin;
    undriven input pins read 1.
  - Port A reads pin levels on every bit, port B reads the ORB latch on output bits
    and pin levels on input bits (ACR0/ACR1: the levels latched at the active CA1/CB1
    edge instead).
  - `set_input_source(port, fn)` is asked at every read of the port (and at a latching
    edge); `set_input(port, mask, levels)` drives the pins in mask eagerly, leaving the
    drivers of the other pins as they are (needed for PB6 pulse counting and for
    latching at edges); `release_input(port, mask)` lets pins float back to 1.
  - While ACR7 = 1 PB7 is an output driven by T1, whatever DDRB7 says.
  - Port listeners are called only when (levels, driven) actually changes; write
    listeners see every write. PB6 pulse counting sees only set_input edges (an input
    source is asked at reads, so it cannot produce edges).

Shift register: modes 000 (off; SR is a plain register), 001/101 (in/out under T2:
one bit every 2*(T2 low latch + 2) cycles), 010/110 (in/out under phi2: one bit every
2 cycles), 011/111 (in/out under external CB1: one bit per CB1 rising edge given by
set_control) set IFR2 after 8 bits; 100 (free-running out) never sets IFR2. Shift-in
modes shift in the CB2 input level; shift-out modes rotate SR (bit 7 out, back in at
bit 0), so SR is unchanged after 8 bits. CB1/CB2 are not toggled bit by bit.

API additions beyond docs/machine.md: `peek(addr)` (a read without side effects, for the
debugger), `release_input(port, mask)`, `control_level(line)`, `timer_value(n, cycle=None)`.
"""
from __future__ import annotations

from aim65.core.scheduler import NEVER
from aim65.devices.ports import PortPins, merge_drivers

# Register offsets
ORB, ORA, DDRB, DDRA = 0x0, 0x1, 0x2, 0x3
T1CL, T1CH, T1LL, T1LH = 0x4, 0x5, 0x6, 0x7
T2CL, T2CH, SR, ACR, PCR, IFR, IER, ORA_NH = 0x8, 0x9, 0xA, 0xB, 0xC, 0xD, 0xE, 0xF

REGISTER_NAMES = ("ORB", "ORA", "DDRB", "DDRA", "T1C-L", "T1C-H", "T1L-L", "T1L-H",
                  "T2C-L", "T2C-H", "SR", "ACR", "PCR", "IFR", "IER", "ORA-NH")

# IFR / IER bits
IRQ_CA2, IRQ_CA1, IRQ_SR, IRQ_CB2, IRQ_CB1, IRQ_T2, IRQ_T1 = 0x01, 0x02, 0x04, 0x08, 0x10, 0x20, 0x40

CONTROL_LINES = ("CA1", "CA2", "CB1", "CB2")

# ACR bits (auxiliary control)
ACR_PA_LATCH = 0x01          # port A inputs latched at the active CA1 edge
ACR_PB_LATCH = 0x02          # port B inputs latched at the active CB1 edge
ACR_SR_MODE = 0x1C           # shift register mode, bits 4-2 (0 = off)
ACR_SR_OUT = 0x10            # ... shifting out
ACR_T2_COUNT = 0x20          # T2 counts PB6 falling edges instead of phi2
ACR_T1_CONTINUOUS = 0x40     # T1 free-runs (reloads from its latches) instead of one-shot
ACR_T1_PB7 = 0x80            # T1 drives PB7
SR_IN_EXTERNAL, SR_OUT_EXTERNAL = 3, 7     # SR modes shifting under CB1

# PCR bits (peripheral control)
PCR_CA1_RISING = 0x01        # CA1 active edge rising (else falling)
PCR_CB1_RISING = 0x10
PCR_CA2_OUTPUT = 0x08        # CA2 mode 4-7: an output
PCR_CB2_OUTPUT = 0x80
# CA2/CB2 modes (PCR bits 3-1 / 7-5)
C2_IN_FALLING, C2_IN_FALLING_INDEPENDENT, C2_IN_RISING, C2_IN_RISING_INDEPENDENT = 0, 1, 2, 3
C2_HANDSHAKE, C2_PULSE, C2_LOW, C2_HIGH = 4, 5, 6, 7
C2_INDEPENDENT = (C2_IN_FALLING_INDEPENDENT, C2_IN_RISING_INDEPENDENT)
C2_RISING_BIT = 0x02         # in an input mode: active edge rising


class VIA6522(PortPins):
    def __init__(self, scheduler, irq=None, name: str = "user VIA") -> None:
        self.scheduler = scheduler
        self.irq = irq
        self.name = name
        self._init_ports()
        self._control_listeners = []
        self._control_in = {line: 1 for line in CONTROL_LINES}
        # timers, latches and SR survive reset
        self.t1_latch = 0xFFFF
        self._t1_t0 = 0             # cycle at which the counter read _t1_n0
        self._t1_n0 = 0xFFFF
        self._t1_next = NEVER       # cycle of the next time-out that will be processed
        self._t1_reloaded = False   # _t1_t0 is a free-run reload (the cycle before reads $FFFF)
        self._t1_pb7 = 1
        self.t2_latch_lo = 0xFF
        self._t2_t0 = 0
        self._t2_n0 = 0xFFFF
        self._t2_next = NEVER
        self._t2_count = 0xFFFF     # the counter in pulse-counting mode
        self._t2_armed = False      # pulse counting: IFR5 pending at zero
        self.sr = 0
        self._sr_done = NEVER       # cycle at which the 8 timed shifts complete
        self._sr_edges = 0          # CB1 edges counted in external-clock modes
        self._sr_active = False
        self._event = {}            # timer name -> (cycle, token)
        self._due = NEVER
        self._irq_level = False
        self._ca2_out = 1
        self._cb2_out = 1
        self.acr = self.pcr = self.ifr = self.ier = 0
        self.ddra = self.ddrb = self.ora = self.orb = 0
        self.reset()

    # ------------------------------------------------------------------ reset / state

    @property
    def ca2_mode(self) -> int:
        return (self.pcr >> 1) & 7

    @property
    def cb2_mode(self) -> int:
        return (self.pcr >> 5) & 7

    @property
    def sr_mode(self) -> int:
        return (self.acr & ACR_SR_MODE) >> 2

    def reset(self) -> None:
        """RES: clears ORx, DDRx, ACR, PCR, IFR, IER; timers, latches and SR are kept."""
        now = self.scheduler.now
        self._catch_up(now)
        self._write_acr(0, now)
        self.ora = self.orb = 0
        self.ddra = self.ddrb = 0
        self.acr = self.pcr = 0
        self.ifr = self.ier = 0
        self._ira_latch = 0xFF
        self._irb_latch = 0xFF
        self._sr_active = False
        self._sr_done = NEVER
        self._set_ca2_out(1, now)
        self._set_cb2_out(1, now)
        self._after_change(now)

    def state(self) -> dict:
        """Registers, pins, timers and flags, for reports and the debugger (no side effects)."""
        now = self.scheduler.now
        self._catch_up(now)
        pa_driven = self.output_levels("A")[1]
        pb_driven = self.output_levels("B")[1]
        return {
            "name": self.name, "cycle": now,
            "ORA": self.ora, "ORB": self.orb, "DDRA": self.ddra, "DDRB": self.ddrb,
            "PA": self._pins("A", None), "PB": self._pins("B", None),
            "PA_driven": pa_driven, "PB_driven": pb_driven,
            "T1": self.timer_value(1), "T1_latch": self.t1_latch,
            "T1_mode": ("one-shot", "free-run")[bool(self.acr & ACR_T1_CONTINUOUS)],
            "T1_running": self._t1_next != NEVER, "PB7_timer": self._t1_pb7,
            "T2": self.timer_value(2), "T2_latch_lo": self.t2_latch_lo,
            "T2_mode": ("one-shot", "pulse-count")[bool(self.acr & ACR_T2_COUNT)],
            "SR": self.sr, "ACR": self.acr, "PCR": self.pcr,
            "IFR": self._ifr_value(), "IER": self.ier | 0x80, "IRQ": self._irq_level,
            "CA1": self._control_in["CA1"], "CB1": self._control_in["CB1"],
            "CA2": self.control_level("CA2"), "CB2": self.control_level("CB2"),
        }

    # ------------------------------------------------------------------ pins API

    def add_port_listener(self, port: str, callback) -> None:
        """callback(levels, driven, cycle) whenever the levels the VIA drives on port change."""
        super().add_port_listener(port, callback)
        self._reschedule(self.scheduler.now)

    def add_control_listener(self, callback) -> None:
        """callback(line, level, cycle) when the CA2/CB2 output level changes."""
        self._control_listeners.append(callback)

    def _drive(self, port: str, mask: int, levels: int, release: bool = False) -> None:
        """Outside drivers changed (set_input, release_input): a PB6 falling edge counts for T2."""
        now = self.scheduler.now
        self._catch_up(now)
        old = self._pins(port, None)
        self._ext[port] = merge_drivers(self._ext[port], mask, levels, release)
        new = self._pins(port, None)
        if port == "B" and (old & 0x40) and not (new & 0x40) and (self.acr & ACR_T2_COUNT):
            self._t2_pulse(now)

    def set_control(self, line: str, level: int) -> None:
        """Drive CA1, CA2, CB1 or CB2 as an input; the active edge sets its IFR bit."""
        now = self.scheduler.now
        self._catch_up(now)
        level = 1 if level else 0
        old = self._control_in[line]
        self._control_in[line] = level
        if old == level:
            return
        rising = level == 1
        if line == "CA1":
            if rising == bool(self.pcr & PCR_CA1_RISING):
                if self.acr & ACR_PA_LATCH:
                    self._ira_latch = self._pins("A", now)
                self.ifr |= IRQ_CA1
                if self.ca2_mode == C2_HANDSHAKE:      # handshake: CA2 back high
                    self._set_ca2_out(1, now)
        elif line == "CB1":
            if rising == bool(self.pcr & PCR_CB1_RISING):
                if self.acr & ACR_PB_LATCH:
                    self._irb_latch = self._pins("B", now)
                self.ifr |= IRQ_CB1
                if self.cb2_mode == C2_HANDSHAKE:      # handshake: CB2 back high
                    self._set_cb2_out(1, now)
            self._sr_external_edge(rising, now)
        elif line == "CA2":
            mode = self.ca2_mode
            if mode < C2_HANDSHAKE and rising == bool(mode & C2_RISING_BIT):
                self.ifr |= IRQ_CA2
        elif line == "CB2":
            mode = self.cb2_mode
            if mode < C2_HANDSHAKE and rising == bool(mode & C2_RISING_BIT) and not self._sr_uses_cb2():
                self.ifr |= IRQ_CB2
        self._after_change(now)

    def control_level(self, line: str) -> int:
        """The level on a control line now: the output level for CA2/CB2 outputs."""
        if line == "CA2" and (self.pcr & PCR_CA2_OUTPUT):
            return self._ca2_out
        if line == "CB2" and (self.pcr & PCR_CB2_OUTPUT):
            return self._cb2_out
        return self._control_in[line]

    def output_levels(self, port: str) -> tuple[int, int]:
        """(levels, driven): driven = the bits the VIA drives, levels = their levels, others 1."""
        if port == "A":
            driven, latch = self.ddra, self.ora
        else:
            driven, latch = self.ddrb, self.orb
            if self.acr & ACR_T1_PB7:
                driven |= 0x80
                latch = (latch & 0x7F) | (self._t1_pb7 << 7)
        return (latch & driven) | (~driven & 0xFF), driven

    def timer_value(self, n: int, cycle: int | None = None) -> int:
        """The T1 (n = 1) or T2 (n = 2) counter at cycle (default now)."""
        c = self.scheduler.now if cycle is None else cycle
        if n == 1:
            if self.acr & ACR_T1_CONTINUOUS and c >= self._t1_next:   # time-outs not processed yet
                period = self.t1_latch + 2
                last = self._t1_next + (c - self._t1_next) // period * period
                return 0xFFFF if c == last else (self.t1_latch - (c - last - 1)) & 0xFFFF
            if c < self._t1_t0:
                return 0xFFFF if self._t1_reloaded else self._t1_n0
            return (self._t1_n0 - (c - self._t1_t0)) & 0xFFFF
        if self.acr & ACR_T2_COUNT:
            return self._t2_count
        if c < self._t2_t0:
            return self._t2_n0
        return (self._t2_n0 - (c - self._t2_t0)) & 0xFFFF

    # ------------------------------------------------------------------ bus

    def read(self, addr: int) -> int:
        reg = addr & 0xF
        now = self.scheduler.now
        if now >= self._due:
            self._process(now)
        if reg == ORB:
            value = self._read_port_b(now)
            if self.ifr & (IRQ_CB1 | IRQ_CB2):
                self._clear_port_flags(IRQ_CB1, self.cb2_mode)
                self._after_change(now)
            return value
        if reg == ORA or reg == ORA_NH:
            value = self._ira_latch if self.acr & ACR_PA_LATCH else self._pins("A", now)
            if reg == ORA and (self.ifr & (IRQ_CA1 | IRQ_CA2) or self.pcr & PCR_CA2_OUTPUT):
                self._clear_port_flags(IRQ_CA1, self.ca2_mode)
                self._c2_handshake("CA2", self.ca2_mode, now)
                self._after_change(now)
            return value
        if reg == DDRB:
            return self.ddrb
        if reg == DDRA:
            return self.ddra
        if reg == T1CL:
            value = self.timer_value(1, now) & 0xFF
            if self.ifr & IRQ_T1:
                self.ifr &= ~IRQ_T1
                self._after_change(now)
            return value
        if reg == T1CH:
            return self.timer_value(1, now) >> 8
        if reg == T1LL:
            return self.t1_latch & 0xFF
        if reg == T1LH:
            return self.t1_latch >> 8
        if reg == T2CL:
            value = self.timer_value(2, now) & 0xFF
            if self.ifr & IRQ_T2:
                self.ifr &= ~IRQ_T2
                self._after_change(now)
            return value
        if reg == T2CH:
            return self.timer_value(2, now) >> 8
        if reg == SR:
            value = self.sr
            self._sr_access(now)
            return value
        if reg == ACR:
            return self.acr
        if reg == PCR:
            return self.pcr
        if reg == IFR:
            return self._ifr_value()
        return self.ier | 0x80

    def peek(self, addr: int) -> int:
        """What a read would return, without side effects (no flag clearing, no input sources)."""
        reg = addr & 0xF
        self._catch_up(self.scheduler.now)
        if reg == ORB:
            outputs = self.ddrb | (0x80 if self.acr & ACR_T1_PB7 else 0)
            inputs = self._irb_latch if self.acr & ACR_PB_LATCH else self._pins("B", None)
            return (self.output_levels("B")[0] & outputs) | (inputs & ~outputs & 0xFF)
        if reg == ORA or reg == ORA_NH:
            return self._ira_latch if self.acr & ACR_PA_LATCH else self._pins("A", None)
        if reg in (T1CL, T1CH, T2CL, T2CH):
            value = self.timer_value(1 if reg < T2CL else 2)
            return value & 0xFF if reg & 1 == 0 else value >> 8
        if reg == SR:
            return self.sr
        if reg == IFR:
            return self._ifr_value()
        return self.read(addr)          # the rest have no read side effects

    def write(self, addr: int, value: int) -> None:
        reg = addr & 0xF
        value &= 0xFF
        now = self.scheduler.now
        if now >= self._due:
            self._process(now)
        if reg == ORB:
            self.orb = value
            self._clear_port_flags(IRQ_CB1, self.cb2_mode)
            self._c2_handshake("CB2", self.cb2_mode, now)
        elif reg == ORA or reg == ORA_NH:
            self.ora = value
            if reg == ORA:
                self._clear_port_flags(IRQ_CA1, self.ca2_mode)
                self._c2_handshake("CA2", self.ca2_mode, now)
        elif reg == DDRB:
            self.ddrb = value
        elif reg == DDRA:
            self.ddra = value
        elif reg == T1CL or reg == T1LL:
            self.t1_latch = (self.t1_latch & 0xFF00) | value
        elif reg == T1CH:
            self.t1_latch = (self.t1_latch & 0x00FF) | (value << 8)
            self.ifr &= ~IRQ_T1
            self._t1_t0 = now + 1
            self._t1_n0 = self.t1_latch
            self._t1_reloaded = False
            self._t1_next = now + self.t1_latch + 2
            self._t1_pb7 = 0
        elif reg == T1LH:
            self.t1_latch = (self.t1_latch & 0x00FF) | (value << 8)
            self.ifr &= ~IRQ_T1
        elif reg == T2CL:
            self.t2_latch_lo = value
        elif reg == T2CH:
            n = (value << 8) | self.t2_latch_lo
            self.ifr &= ~IRQ_T2
            if self.acr & ACR_T2_COUNT:
                self._t2_count = n
                self._t2_armed = True
            else:
                self._t2_t0 = now + 1
                self._t2_n0 = n
                self._t2_next = now + n + 2
        elif reg == SR:
            self.sr = value
            self._sr_access(now)
        elif reg == ACR:
            self._write_acr(value, now)
        elif reg == PCR:
            self._write_pcr(value, now)
        elif reg == IFR:
            self.ifr &= ~value & 0x7F
        elif reg == IER:
            if value & 0x80:
                self.ier |= value & 0x7F
            else:
                self.ier &= ~value & 0x7F
        self._after_change(now)
        for callback in self._write_listeners:
            callback(reg, value, now)

    # ------------------------------------------------------------------ ports

    def _read_port_b(self, now: int) -> int:
        outputs = self.ddrb | (0x80 if self.acr & ACR_T1_PB7 else 0)
        inputs = self._irb_latch if self.acr & ACR_PB_LATCH else self._pins("B", now)
        latch, _ = self.output_levels("B")
        return (latch & outputs) | (inputs & ~outputs & 0xFF)

    def _clear_port_flags(self, flag1: int, mode2: int) -> None:
        """Port access: clear CA1/CB1, and CA2/CB2 unless that input is 'independent'."""
        flag2 = IRQ_CA2 if flag1 == IRQ_CA1 else IRQ_CB2
        self.ifr &= ~(flag1 if mode2 in C2_INDEPENDENT else flag1 | flag2)

    def _c2_handshake(self, line: str, mode: int, now: int) -> None:
        """The port access that starts a CA2/CB2 handshake (low until the next active
        CA1/CB1 edge) or pulse (low for one cycle)."""
        if mode == C2_HANDSHAKE:
            self._set_c2_out(line, 0, now)
        elif mode == C2_PULSE:
            self._set_c2_out(line, 0, now)
            self._set_c2_out(line, 1, now + 1)

    def _set_ca2_out(self, level: int, cycle: int) -> None:
        self._set_c2_out("CA2", level, cycle)

    def _set_cb2_out(self, level: int, cycle: int) -> None:
        self._set_c2_out("CB2", level, cycle)

    def _set_c2_out(self, line: str, level: int, cycle: int) -> None:
        attr = "_ca2_out" if line == "CA2" else "_cb2_out"
        if level != getattr(self, attr):
            setattr(self, attr, level)
            for callback in self._control_listeners:
                callback(line, level, cycle)

    def _write_pcr(self, value: int, now: int) -> None:
        self.pcr = value
        # manual modes set the level; handshake/pulse idle high; inputs float high
        self._set_ca2_out(0 if self.ca2_mode == C2_LOW else 1, now)
        self._set_cb2_out(0 if self.cb2_mode == C2_LOW else 1, now)

    # ------------------------------------------------------------------ timers

    def _write_acr(self, value: int, now: int) -> None:
        old = self.acr
        if (old ^ value) & ACR_T2_COUNT:
            if value & ACR_T2_COUNT:                      # timed -> pulse counting
                self._t2_count = self.timer_value(2, now)
                self._t2_armed = self._t2_next != NEVER
                self._t2_next = NEVER
            else:                                 # pulse counting -> timed
                self._t2_t0, self._t2_n0 = now, self._t2_count
                self._t2_next = now + self._t2_count + 1 if self._t2_armed else NEVER
        if (old ^ value) & ACR_T1_CONTINUOUS:
            v = self.timer_value(1, now)
            if value & ACR_T1_CONTINUOUS and self._t1_next == NEVER:
                # switching a fired one-shot to free-run: next time-out at the next $FFFF
                self._t1_t0, self._t1_n0, self._t1_reloaded = now, v, False
                self._t1_next = now + v + 1
        if (old ^ value) & ACR_SR_MODE:
            self._sr_active = False
            self._sr_done = NEVER
        self.acr = value

    def _t2_pulse(self, now: int) -> None:
        self._t2_count = (self._t2_count - 1) & 0xFFFF
        if self._t2_count == 0 and self._t2_armed:
            self._t2_armed = False
            self.ifr |= IRQ_T2
            self._after_change(now)

    def _catch_up(self, now: int) -> None:
        if now >= self._due:
            self._process(now)

    def _process(self, now: int) -> None:
        """Apply every time-out and SR completion at or before now."""
        if now >= self._t1_next:
            self._t1_timeouts(now)
        if now >= self._t2_next:
            self.ifr |= IRQ_T2
            self._t2_next = NEVER
        if now >= self._sr_done:
            self._sr_complete()
        self._after_change(now)

    def _t1_timeouts(self, now: int) -> None:
        first = self._t1_next
        self.ifr |= IRQ_T1
        if not self.acr & ACR_T1_CONTINUOUS:           # one-shot: once, PB7 back high
            self._t1_next = NEVER
            self._set_pb7(1, first)
            return
        period = self.t1_latch + 2
        count = 1 + (now - first) // period
        if self._port_listeners["B"] and self.acr & ACR_T1_PB7 and count < 64:
            for k in range(count):                      # each edge at its own cycle
                self._set_pb7(self._t1_pb7 ^ 1, first + k * period)
        elif count & 1:
            self._t1_pb7 ^= 1
        last = first + (count - 1) * period
        self._t1_t0, self._t1_n0, self._t1_reloaded = last + 1, self.t1_latch, True
        self._t1_next = last + period

    def _set_pb7(self, level: int, cycle: int) -> None:
        self._t1_pb7 = level
        if self.acr & ACR_T1_PB7:
            self._notify_ports(cycle)

    # ------------------------------------------------------------------ shift register

    def _sr_uses_cb2(self) -> bool:
        return bool(self.acr & ACR_SR_MODE)

    def _sr_access(self, now: int) -> None:
        """SR read or write: clear IFR2 and start 8 shifts in the timed/external modes."""
        self.ifr &= ~IRQ_SR
        mode = self.sr_mode
        self._sr_done = NEVER
        self._sr_active = mode not in (0, 4)
        self._sr_edges = 0
        if mode in (1, 5):
            self._sr_done = now + 8 * 2 * (self.t2_latch_lo + 2)
        elif mode in (2, 6):
            self._sr_done = now + 16
        self._after_change(now)

    def _sr_external_edge(self, rising: bool, now: int) -> None:
        if not self._sr_active or self.sr_mode not in (SR_IN_EXTERNAL, SR_OUT_EXTERNAL) or not rising:
            return
        self._sr_shift_one()
        self._sr_edges += 1
        if self._sr_edges == 8:
            self._sr_active = False
            self.ifr |= IRQ_SR

    def _sr_shift_one(self) -> None:
        if self.acr & ACR_SR_OUT:       # out: rotate
            self.sr = ((self.sr << 1) | (self.sr >> 7)) & 0xFF
        else:                           # in: CB2 level into bit 0
            self.sr = ((self.sr << 1) | self._control_in["CB2"]) & 0xFF

    def _sr_complete(self) -> None:
        for _ in range(8):
            self._sr_shift_one()
        self._sr_done = NEVER
        self._sr_active = False
        self.ifr |= IRQ_SR

    # ------------------------------------------------------------------ IRQ and events

    def _ifr_value(self) -> int:
        return self.ifr | (0x80 if self.ifr & self.ier & 0x7F else 0)

    def _after_change(self, now: int) -> None:
        level = bool(self.ifr & self.ier & 0x7F)
        if level != self._irq_level:
            self._irq_level = level
            if self.irq is not None:
                self.irq.set(self.name, level)
        if self._watched:
            self._notify_ports(now)
        self._reschedule(now)

    def _reschedule(self, now: int) -> None:
        self._due = min(self._t1_next, self._t2_next, self._sr_done)
        pb7_watched = bool(self.acr & ACR_T1_PB7 and self._port_listeners["B"])
        want = {
            "T1": self._t1_next if (self.ier & ~self.ifr & IRQ_T1) or pb7_watched else NEVER,
            "T2": self._t2_next if self.ier & ~self.ifr & IRQ_T2 else NEVER,
            "SR": self._sr_done if self.ier & ~self.ifr & IRQ_SR else NEVER,
        }
        for key, when in want.items():
            current = self._event.get(key)
            if current is not None and current[0] == when:
                continue
            if current is not None:
                self.scheduler.cancel(current[1])
                del self._event[key]
            if when != NEVER:
                self._event[key] = (when, self.scheduler.schedule(when, self._on_event))

    def _on_event(self, cycle: int) -> None:
        for key, (when, _) in list(self._event.items()):
            if when == cycle:
                del self._event[key]
        self._process(max(cycle, self.scheduler.now))
