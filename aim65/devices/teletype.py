"""A serial teletype on the AIM 65's TTY lines at the pins of the system VIA (reference B6).

Wiring: PB2 is the AIM's transmit line (out, idle 1), PB6 its receive line (in, idle
1), PB3 the KB/TTY switch (in, 0 = TTY). The monitor bit-bangs both lines with T2
timing; this model is the terminal at the other end, in emulated time:

- Receiving (AIM -> host): every PB2 change is kept with its cycle; a falling edge
  on an idle line starts a frame, which is decoded once its stop bit's middle has
  passed, by sampling the middle of each nominal bit at `baud`: start bit 0 (a 1 is
  noise: the search goes on from there), `data_bits` data bits least significant
  first, the stop bit 1 (a 0 is counted in `framing_errors` and the frame is
  dropped). Decoded bytes (all eight bits as sent) go to `received` and to the
  `on_receive` callbacks.
- Sending (host -> AIM): `send(data)` queues bytes; each goes out on PB6 as a start
  bit, the data bits least significant first and `stop_bits` stop bits, with
  `char_gap` idle bit times between characters, each change at its own cycle
  through the scheduler.
- `switch` is "TTY" or "KB" (PB3).
- `receiver="tolerant"` (what the host end uses): the AIM's output bits are longer
  than its measured bit time (reference B6: by the loop, about 26 us, a quarter
  of a bit at 9600 baud), more than a receiver clocked at `baud` tolerates. This
  receiver times each character from its own edges, as a terminal that tracks
  the sender does: the frame's one-bit edge-to-edge intervals (the median of
  those near the shortest) give the bit time, refined over the data edges, and
  kept for frames that have no isolated bit; the bits are sampled at their
  middles by that time from the start edge.

The host end (a pty, a terminal) uses only `send`, `read`/`on_receive`, `baud` and
`switch`. Call `drive_pins()` again after anything else has driven PB3/PB6.
"""
from __future__ import annotations

from collections import deque
from typing import Callable

CPU_HZ = 1_000_000
PB2_TX = 0x04       # the AIM transmits
PB3_SWITCH = 0x08   # 1 = KB, 0 = TTY
PB6_RX = 0x40       # the AIM receives
SLOW_LIMIT = 1.4    # the tolerant receiver follows a sender up to 40 % slower than baud


class Teletype:
    def __init__(self, via, scheduler, baud: float = 110, switch: str = "TTY",
                 data_bits: int = 8, stop_bits: int = 2, char_gap: float = 0,
                 receiver: str = "ideal") -> None:
        self.via = via
        self.scheduler = scheduler
        self.baud = baud
        self.data_bits = data_bits
        self.stop_bits = stop_bits
        self.char_gap = char_gap
        self.received = bytearray()
        self.receiver = receiver
        self.rx_bit_cycles: float | None = None     # the tolerant receiver's estimate
        self.framing_errors = 0
        self.on_receive: list[Callable[[int], None]] = []
        self._switch = switch
        self._line = 1                      # PB6 as driven now
        # receiving
        self._tx_edges: list[tuple[int, int]] = []  # (cycle, level) of PB2 since the frame search point
        self._tx_level = (via.output_levels("B")[0] >> 2) & 1
        self._search_from = scheduler.now   # edges before this are already decoded
        self._frame_event = None
        # sending
        self._queue: deque[int] = deque()
        self._sending = False
        via.add_port_listener("B", self._port_changed)
        self.drive_pins()

    # ------------------------------------------------------------------ host API

    @property
    def bit_cycles(self) -> float:
        return CPU_HZ / self.baud

    @property
    def switch(self) -> str:
        return self._switch

    @switch.setter
    def switch(self, position: str) -> None:
        if position not in ("TTY", "KB"):
            raise ValueError(f"the KB/TTY switch is 'KB' or 'TTY', not {position!r}")
        self._switch = position
        self.drive_pins()

    def drive_pins(self) -> None:
        """Drive PB3 (the switch) and PB6 (the line as it is now)."""
        self.via.set_input("B", PB3_SWITCH | PB6_RX,
                           (PB3_SWITCH if self._switch == "KB" else 0) | (PB6_RX if self._line else 0))

    def send(self, data: bytes | str) -> None:
        """Queue bytes to type to the AIM; they go out back to back (plus char_gap)."""
        if isinstance(data, str):
            data = data.encode("latin-1")
        self._queue.extend(data)
        if not self._sending:
            self._start_char(self.scheduler.now)

    @property
    def idle(self) -> bool:
        """Nothing queued or being sent."""
        return not self._sending

    def read(self) -> bytes:
        """The bytes received since the last read."""
        data = bytes(self.received)
        self.received.clear()
        return data

    # ------------------------------------------------------------------ sending

    def _set_line(self, level: int) -> None:
        self._line = level
        self.via.set_input("B", PB6_RX, PB6_RX if level else 0)

    def _start_char(self, cycle: float) -> None:
        if not self._queue:
            self._sending = False
            return
        self._sending = True
        byte = self._queue.popleft()
        t = self.bit_cycles
        levels = [0] + [(byte >> i) & 1 for i in range(self.data_bits)] + [1]
        for i, level in enumerate(levels):
            self._at(cycle + i * t, level)
        end = cycle + (len(levels) - 1 + self.stop_bits + self.char_gap) * t
        self.scheduler.schedule(round(end), lambda when: self._start_char(end))

    def _at(self, cycle: float, level: int) -> None:
        when = round(cycle)
        if when <= self.scheduler.now:
            self._set_line(level)
        else:
            self.scheduler.schedule(when, lambda _when, lv=level: self._set_line(lv))

    # ------------------------------------------------------------------ receiving

    def _port_changed(self, levels: int, driven: int, cycle: int) -> None:
        level = (levels >> 2) & 1
        if level == self._tx_level:
            return
        self._tx_level = level
        self._tx_edges.append((cycle, level))
        if level == 0 and self._frame_event is None:
            self._look_for_start()

    def _level_at(self, cycle: float) -> int:
        level = None
        for when, lv in self._tx_edges:
            if when <= cycle:
                level = lv
            else:
                break
        if level is None:
            # before every kept edge: the level the first kept edge left
            return 1 - self._tx_edges[0][1] if self._tx_edges else self._tx_level
        return level

    def _look_for_start(self) -> None:
        """Find the first falling edge at or after the search point and wait for its frame."""
        slack = SLOW_LIMIT if self.receiver == "tolerant" else 1.0
        for when, level in self._tx_edges:
            if level == 0 and when >= self._search_from:
                frame_end = when + (self.data_bits + 1.5) * self.bit_cycles * slack
                self._frame_event = self.scheduler.schedule(
                    max(round(frame_end), self.scheduler.now), lambda _c, t0=when: self._decode(t0))
                return

    def _frame_bit(self, t0: int) -> float:
        """The tolerant receiver's bit time for the frame starting at t0."""
        nominal = self.bit_cycles
        known = self.rx_bit_cycles or nominal
        edges = [when for when, _ in self._tx_edges
                 if t0 <= when <= t0 + (self.data_bits + 1.6) * nominal * SLOW_LIMIT]
        gaps = [b - a for a, b in zip(edges, edges[1:]) if b - a > 0.6 * nominal]
        one = None
        if gaps:
            singles = sorted(g for g in gaps if g < 1.5 * min(gaps))   # the one-bit intervals
            one = singles[len(singles) // 2]
        if one is not None and one < 1.5 * nominal:
            known = one
        # refine over the data edges: each is a whole number of bits after the start
        pairs = [(when - t0, round((when - t0) / known)) for when in edges[1:]]
        pairs = [(d, n) for d, n in pairs if 1 <= n <= self.data_bits]
        if pairs:
            known = sum(d for d, _ in pairs) / sum(n for _, n in pairs)
        if one is not None and one < 1.5 * nominal:
            self.rx_bit_cycles = known
        return known

    def _decode(self, t0: int) -> None:
        self._frame_event = None
        t = self._frame_bit(t0) if self.receiver == "tolerant" else self.bit_cycles
        sample = [self._level_at(t0 + (k + 0.5) * t) for k in range(self.data_bits + 2)]
        if sample[0] != 0:                  # noise: look again after it
            self._search_from = t0 + 1
        else:
            self._search_from = t0 + (self.data_bits + 1.5) * t
            if sample[-1] != 1:
                self.framing_errors += 1
            else:
                byte = sum(bit << i for i, bit in enumerate(sample[1:-1]))
                self.received.append(byte)
                for callback in self.on_receive:
                    callback(byte)
        # keep the edge that sets the level at the search point, drop older ones
        keep = [e for e in self._tx_edges if e[0] >= self._search_from]
        before = [e for e in self._tx_edges if e[0] < self._search_from]
        self._tx_edges = before[-1:] + keep
        self._look_for_start()
