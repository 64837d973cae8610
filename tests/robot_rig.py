"""Test rig for the robot: the real VIA model on a scheduler whose CPU is just a
cycle counter, so tests can POKE the VIA and let emulated time pass."""
from __future__ import annotations

import io

from chip_rigs import FakeCpu

from aim65.core.scheduler import Scheduler
from aim65.devices.via6522 import VIA6522
from peripherals.robot import Robot

ORB, ORA, DDRB, DDRA = 0xA000, 0xA001, 0xA002, 0xA003


class Rig:
    def __init__(self, trace: bool = False, **robot_options) -> None:
        self.scheduler = Scheduler()
        self.cpu = FakeCpu()
        self.scheduler.cpu = self.cpu
        self.via = VIA6522(self.scheduler)
        self.trace = io.StringIO() if trace else None
        self.robot = Robot(self.via, self.scheduler, trace=self.trace, **robot_options)

    @property
    def now(self) -> int:
        return self.cpu.processorCycles

    def advance(self, cycles: int) -> None:
        """Let emulated time pass, running scheduled events as the run loop would."""
        target = self.now + cycles
        while self.scheduler.next_event() <= target:
            self.cpu.processorCycles = max(self.now, int(self.scheduler.next_event()))
            self.scheduler.run_due()
        self.cpu.processorCycles = target
        self.scheduler.run_due()

    def poke(self, addr: int, value: int, cycles: int = 4) -> None:
        self.via.write(addr, value)
        self.advance(cycles)

    def peek(self, addr: int) -> int:
        return self.via.read(addr)

    def load(self, k: int, n: int) -> None:
        """The thesis's procedure (lines 500-530 / 600-650): select 7, data, select K."""
        self.poke(DDRA, 255)
        self.poke(DDRB, 239)
        self.poke(ORB, 7)
        self.poke(ORA, n & 0xFF)
        self.poke(ORB, k | (n >> 8) << 6)

    def movement_complete(self) -> bool:
        return self.peek(ORB) & 0x10 != 0
