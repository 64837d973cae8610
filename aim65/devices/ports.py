"""The port-pin machinery the VIA, the RIOT and the PIA share (docs/machine.md, "The 6522 VIA").

Each chip has two 8-bit ports, "A" and "B". A chip using `PortPins` provides
`output_levels(port) -> (levels, driven)` (what it drives: its latch on the driven
bits, 1 elsewhere) and calls `_init_ports()` in its constructor. This module gives it:

  - outside drivers: `set_input(port, mask, levels)` / `release_input(port, mask)`
    (eager; a chip that must react to pin edges overrides `_drive`), and
    `set_input_source(port, fn(cycle) -> (mask, levels))`, asked at each read;
  - `_pins(port, cycle)`: the pin levels, the chip's outputs wired-AND with the
    outside drivers (the input source only when cycle is not None, i.e. at a read);
    undriven inputs read 1;
  - listeners: `add_port_listener(port, cb(levels, driven, cycle))`, told by
    `_notify_ports` only when (levels, driven) has changed (`_watched` lists the
    ports that have listeners), and
    `add_write_listener(cb(register, value, cycle))`, which the chip calls itself.
"""
from __future__ import annotations


def merge_drivers(current: tuple[int, int], mask: int, levels: int, release: bool) -> tuple[int, int]:
    """Outside drivers (mask, levels) after driving (or releasing) the pins in mask."""
    old_mask, old_levels = current
    mask &= 0xFF
    if release:
        return old_mask & ~mask & 0xFF, old_levels | mask
    return old_mask | mask, (old_levels & ~mask | levels & mask) & 0xFF


class PortPins:
    """Mixin: the pins of ports A and B, their outside drivers and their listeners."""

    def _init_ports(self) -> None:
        self._port_listeners = {"A": [], "B": []}
        self._write_listeners = []
        self._sources = {"A": None, "B": None}
        self._ext = {"A": (0, 0xFF), "B": (0, 0xFF)}      # eager input pins: (mask, levels)
        self._reported = {"A": None, "B": None}
        self._watched = ()          # the ports with listeners, in order A, B (empty: skip notifying)

    # ------------------------------------------------------------------ pins API

    def add_port_listener(self, port: str, callback) -> None:
        """callback(levels, driven, cycle) whenever the levels the chip drives on port change."""
        self._port_listeners[port].append(callback)
        self._reported[port] = self.output_levels(port)
        self._watched = tuple(p for p in ("A", "B") if self._port_listeners[p])

    def add_write_listener(self, callback) -> None:
        """callback(register, value, cycle) after every CPU write (registers as the chip numbers them)."""
        self._write_listeners.append(callback)

    def set_input_source(self, port: str, fn) -> None:
        """fn(cycle) -> (mask, levels), asked at each read of the port; None removes it."""
        self._sources[port] = fn

    def set_input(self, port: str, mask: int, levels: int) -> None:
        """Drive the pins in mask to levels from outside, now; other pins keep their drivers."""
        self._drive(port, mask, levels)

    def release_input(self, port: str, mask: int) -> None:
        """Stop driving the pins in mask from outside (they float back to 1)."""
        self._drive(port, mask, 0xFF, release=True)

    def output_levels(self, port: str) -> tuple[int, int]:
        """(levels, driven): driven = the bits the chip drives, levels = their levels, others 1.

        Each chip defines its own."""
        raise NotImplementedError

    # ------------------------------------------------------------------ internals

    def _drive(self, port: str, mask: int, levels: int, release: bool = False) -> None:
        """Change the outside drivers of port (chips that see pin edges extend this)."""
        self._ext[port] = merge_drivers(self._ext[port], mask, levels, release)

    def _pins(self, port: str, cycle) -> int:
        """Pin levels: latch on outputs, 1 on undriven inputs, wired-AND with outside drivers."""
        levels, _ = self.output_levels(port)
        mask, ext = self._ext[port]
        levels &= ext | (~mask & 0xFF)
        source = self._sources[port]
        if source is not None and cycle is not None:
            mask, ext = source(cycle)
            levels &= (ext | ~mask) & 0xFF
        return levels

    def _notify_ports(self, cycle: int) -> None:
        """Tell each port's listeners the driven levels, if they changed since last told.

        Hot (every register write): callers may skip the call while `_watched` is empty."""
        for port in self._watched:
            levels = self.output_levels(port)
            if levels != self._reported[port]:
                self._reported[port] = levels
                for callback in self._port_listeners[port]:
                    callback(levels[0], levels[1], cycle)
