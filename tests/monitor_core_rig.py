"""A machine with the new monitor ROM for the core part's tests.

`CoreRig` builds an AIM 65 with the new monitor (aim65/firmware/monitor/),
its thermal print head on the system VIA, and the RUN/STEP switch following
`{STEP}`/`{RUN}` in key scripts. It can:
  - boot cold (the genuine power-up: greeting, printer on) or warm with the
    printer off (the monitor RAM preset as a cold start leaves it, but PRIFLG
    0), which skips the slow printed lines of the greeting;
  - type keys in the monitor notation and run until the next key wait;
  - call one monitor routine as a subroutine (`call`) with given registers and
    stop when it returns, to check an entry point's contract;
  - give the three transcript sections (display stream, paper, display lines).
"""
from __future__ import annotations

from aim65.config import MachineConfig
from aim65.firmware.build import monitor_rom
from aim65.firmware.entries import MONITOR_RAM
from aim65.frontend.scripted import end_label
from aim65.machine import Machine

RUN_LIMIT = 200_000_000
SENTINEL = 0x0F00              # a RAM address the routine under test returns to
NMIV2 = MONITOR_RAM["NMIV2"]
PRIFLG = MONITOR_RAM["PRIFLG"]
FLAG_C, FLAG_Z, FLAG_D, FLAG_V = 0x01, 0x02, 0x08, 0x40


def rom():
    return monitor_rom()


def label(name: str) -> int:
    """The address of a label of the new monitor ROM."""
    return rom().labels[name.upper()]


class CoreRig:
    def __init__(self, *, printer: bool = True, basic: bool = False, step: bool = False,
                 ram_kib: int = 4) -> None:
        config = MachineConfig(step=step, ram_kib=ram_kib, printer=printer)
        if basic:
            from basic.build import basic_rom
            image = basic_rom()
            config = config.with_rom("Z26+Z25", bytes(image.image), "basic", dict(image.labels))
        self.m = m = Machine(config)
        self.head = m.printer                            # the print head on the system VIA
        m.typist.on_event = self._event
        m.set_stop_on_open_bus(True)
        m.poke(SENTINEL, 0xEA)                          # NOP
        m.add_fetch_hook(SENTINEL, self._returned)
        self.reason: str | None = None

    # -- running ------------------------------------------------------------

    def _event(self, name: str) -> None:
        if name in ("STEP", "RUN"):
            self.m.step_switch = name == "STEP"

    def _returned(self, pc: int) -> bool:
        # stop after the NOP there, letting the other hooks at this address run (the
        # typist releases a key when GETKY returns)
        self.m.scheduler.request_stop("returned")
        return False

    def run(self, limit: int = RUN_LIMIT) -> str:
        self.reason = self.m.run(limit)
        return self.reason

    def keys(self, notation: str, limit: int = RUN_LIMIT) -> str:
        """Type keys (monitor notation) and run until a key wait with none left."""
        self.m.type_keys(notation)
        return self.run(limit)

    def cold_boot(self) -> str:
        """Power up as the conformance machine does and run to the first key wait."""
        return self.run()

    def warm_boot(self, priflg: int = 0x00) -> str:
        """Preset the monitor RAM as a cold start leaves it but with PRIFLG = priflg,
        so RESET takes the warm path (no printed greeting with the printer off)."""
        table = rom().labels["RAMTAB"]
        image = rom().image
        for i in range(21):
            self.m.poke(NMIV2 + i, image[table - 0xE000 + i])
        self.m.poke(PRIFLG, priflg)
        return self.run()

    def call(self, routine, a: int = 0, x: int = 0, y: int = 0, p: int = 0x20,
             keys: str = "", limit: int = RUN_LIMIT) -> str:
        """Call a routine (label or address) with these registers; run until it returns
        to SENTINEL (reason "returned") or something else stops the machine."""
        m, cpu = self.m, self.m.cpu
        if keys:
            m.type_keys(keys)
        address = label(routine) if isinstance(routine, str) else routine
        cpu.sp = 0xFF
        ret = SENTINEL - 1
        m.poke(0x1FF, ret >> 8)
        m.poke(0x1FE, ret & 0xFF)
        cpu.sp = 0xFD
        cpu.a, cpu.x, cpu.y, cpu.p = a, x, y, p | 0x20
        cpu.pc = address
        return self.run(limit)

    # -- what the machine showed ---------------------------------------------

    @property
    def cpu(self):
        return self.m.cpu

    def peek(self, addr: int) -> int:
        return self.m.peek(addr)

    def poke(self, addr: int, value: int) -> None:
        self.m.poke(addr, value)

    @property
    def stream(self) -> str:
        """The display stream so far (conformance form: bit 7 off, CRs as newlines)."""
        return self.m.transcript

    @property
    def raw_stream(self) -> bytes:
        return bytes(self.m.stream.raw)

    def clear_stream(self) -> None:
        self.m.clear_transcript()

    @property
    def display(self) -> str:
        """The 20 display positions as the DL1416 chips hold them."""
        return self.m.display.transcript_text

    @property
    def paper(self) -> list[str]:
        """The printed lines, trailing spaces removed."""
        return self.head.text().splitlines()

    def transcript(self) -> str:
        """The three sections of a conformance transcript."""
        m = self.m
        display = "".join(line + "\n" for line in m.typist.lines)
        display += f"|{m.display.transcript_text}| {end_label(self.reason or 'keywait')}\n"
        return f"{m.transcript}\n=== printer ===\n{self.head.text()}=== display ===\n{display}"
