"""The 6520 PIA (peripheral interface adapter): two ports with control lines CA1/CA2/CB1/CB2.

Spec: ../shared/reference/aim65-hardware.md section 5 and the 6520 data sheet. On the AIM
it drives the display; `read`/`write` take the full address and decode bits 0-1:
0 = ORA or DDRA, 1 = CRA, 2 = ORB or DDRB, 3 = CRB (CRx bit 2 = 1 selects the ORx).

CRA/CRB bits:
  0   C1 interrupt enable           1   C1 active edge (0 falling, 1 rising)
  2   0 = DDR, 1 = data register    5-3 C2 control:
      0 x y: C2 input, y = IRQ enable, x = active edge (0 falling, 1 rising)
      1 0 0: handshake output (CA2: low after an ORA read; CB2: low after an ORB write;
             back high at the next active C1 edge)
      1 0 1: pulse output, low for one cycle after that access
      1 1 y: manual output, C2 = y
  6   C2 flag (read only; input modes only)   7   C1 flag (read only)
Reading ORA/ORB clears both flags of that side. IRQA = (CRA7 and CRA0) or (CRA6 and
CRA3, C2 an input); IRQB likewise; both drive the IRQ line as "<name> A"/"<name> B".

Ports behave like the VIA's: port A reads pin levels, port B reads the latch on output
bits; outside drivers (set_input, set_input_source) are wired-AND, undriven inputs read 1.
`add_port_listener(port, cb(levels, driven, cycle))` reports changes of the driven
levels; `add_write_listener(cb(register 0-3, value, cycle))` sees every write (with
`ddr_selected` telling whether a 0/2 write went to the DDR). The PIA has no timers:
nothing is ever scheduled.
"""
from __future__ import annotations

from aim65.devices.ports import PortPins



class _Side:
    """One half of the PIA: OR, DDR, CR, the C1 input and the C2 line."""

    def __init__(self) -> None:
        self.out = 0
        self.ddr = 0
        self.cr = 0
        self.c1 = 1
        self.c2_in = 1
        self.c2_out = 1


class PIA6520(PortPins):
    def __init__(self, scheduler, irq=None, name: str = "PIA") -> None:
        self.scheduler = scheduler
        self.irq = irq
        self.name = name
        self.a = _Side()
        self.b = _Side()
        self._init_ports()
        self._control_listeners = []
        self._irq_level = {"A": False, "B": False}
        self.reset()

    def reset(self) -> None:
        """RES: every register cleared (ports are inputs, DDRs selected, IRQs off)."""
        now = self.scheduler.now
        for side in (self.a, self.b):
            side.out = side.ddr = side.cr = 0
        self._set_c2("A", 1, now)
        self._set_c2("B", 1, now)
        self._after_change(now)

    # ------------------------------------------------------------------ pins API
    # (PortPins; write listeners get the register 0-3)

    def add_control_listener(self, callback) -> None:
        """callback(line, level, cycle) when the CA2/CB2 output level changes."""
        self._control_listeners.append(callback)

    def output_levels(self, port: str) -> tuple[int, int]:
        side = self.a if port == "A" else self.b
        return (side.out & side.ddr) | (~side.ddr & 0xFF), side.ddr

    def ddr_selected(self, port: str) -> bool:
        """True while CRx bit 2 = 0, i.e. register 0/2 addresses the DDR."""
        return not (self.a if port == "A" else self.b).cr & 0x04

    def set_control(self, line: str, level: int) -> None:
        """Drive CA1, CA2, CB1 or CB2 as an input; the active edge sets its CR flag."""
        now = self.scheduler.now
        level = 1 if level else 0
        port = line[1]
        side = self.a if port == "A" else self.b
        if line[2] == "1":
            old, side.c1 = side.c1, level
            if old != level and bool(level) == bool(side.cr & 0x02):
                side.cr |= 0x80
                if side.cr & 0x38 == 0x20:            # handshake: C2 back high
                    self._set_c2(port, 1, now)
        else:
            old, side.c2_in = side.c2_in, level
            if old != level and not side.cr & 0x20 and bool(level) == bool(side.cr & 0x10):
                side.cr |= 0x40
        self._after_change(now)

    def control_level(self, line: str) -> int:
        side = self.a if line[1] == "A" else self.b
        if line[2] == "1":
            return side.c1
        return side.c2_out if side.cr & 0x20 else side.c2_in

    def state(self) -> dict:
        return {
            "name": self.name,
            "ORA": self.a.out, "DDRA": self.a.ddr, "CRA": self.a.cr,
            "ORB": self.b.out, "DDRB": self.b.ddr, "CRB": self.b.cr,
            "PA": self._pins("A", None), "PB": self._pins("B", None),
            "CA2": self.control_level("CA2"), "CB2": self.control_level("CB2"),
            "IRQA": self._irq_level["A"], "IRQB": self._irq_level["B"],
        }

    # ------------------------------------------------------------------ bus

    def read(self, addr: int) -> int:
        reg = addr & 3
        now = self.scheduler.now
        port = "A" if reg < 2 else "B"
        side = self.a if reg < 2 else self.b
        if reg & 1:
            return side.cr
        if not side.cr & 0x04:
            return side.ddr
        if port == "A":
            value = self._pins("A", now)
        else:
            value = (side.out & side.ddr) | (self._pins("B", now) & ~side.ddr & 0xFF)
        side.cr &= 0x3F
        if port == "A":
            self._c2_strobe("A", now)
        self._after_change(now)
        return value

    def peek(self, addr: int) -> int:
        """What a read would return, without side effects (no flag clearing, no input sources)."""
        reg = addr & 3
        side = self.a if reg < 2 else self.b
        if reg & 1:
            return side.cr
        if not side.cr & 0x04:
            return side.ddr
        pins = self._pins("A" if reg < 2 else "B", None)
        return pins if reg < 2 else (side.out & side.ddr) | (pins & ~side.ddr & 0xFF)

    def write(self, addr: int, value: int) -> None:
        reg = addr & 3
        value &= 0xFF
        now = self.scheduler.now
        port = "A" if reg < 2 else "B"
        side = self.a if reg < 2 else self.b
        if reg & 1:
            side.cr = (side.cr & 0xC0) | (value & 0x3F)
            mode = (value >> 3) & 7
            if mode >= 6:
                self._set_c2(port, mode & 1, now)
            elif mode >= 4:
                self._set_c2(port, 1, now)
        elif not side.cr & 0x04:
            side.ddr = value
        else:
            side.out = value
            if port == "B":
                self._c2_strobe("B", now)
        self._after_change(now)
        for callback in self._write_listeners:
            callback(reg, value, now)

    # ------------------------------------------------------------------ internals

    def _c2_strobe(self, port: str, now: int) -> None:
        side = self.a if port == "A" else self.b
        mode = (side.cr >> 3) & 7
        if mode == 4:
            self._set_c2(port, 0, now)
        elif mode == 5:
            self._set_c2(port, 0, now)
            self._set_c2(port, 1, now + 1)

    def _set_c2(self, port: str, level: int, cycle: int) -> None:
        side = self.a if port == "A" else self.b
        if level != side.c2_out:
            side.c2_out = level
            for callback in self._control_listeners:
                callback("C" + port + "2", level, cycle)

    def _after_change(self, now: int) -> None:
        for port, side in (("A", self.a), ("B", self.b)):
            cr = side.cr
            level = bool((cr & 0x81) == 0x81 or ((cr & 0x48) == 0x48 and not cr & 0x20))
            if level != self._irq_level[port]:
                self._irq_level[port] = level
                if self.irq is not None:
                    self.irq.set(self.name + " " + port, level)
        if self._watched:
            self._notify_ports(now)
