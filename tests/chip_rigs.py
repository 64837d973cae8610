"""Test rig for one chip model (VIA, RIOT, PIA): a scheduler whose CPU is just a cycle
counter, the IRQ line, and the chip on them."""
from aim65.core.irq import IrqLine
from aim65.core.scheduler import Scheduler


class FakeCpu:
    def __init__(self):
        self.processorCycles = 0


def chip_rig(chip_class, **options):
    """(scheduler, irq line, chip_class(scheduler, irq, **options)) at cycle 0."""
    sched = Scheduler()
    sched.cpu = FakeCpu()
    irq = IrqLine(sched)
    return sched, irq, chip_class(sched, irq, **options)


def at(sched, cycle):
    """Advance emulated time to cycle and run due events (as the run loop would)."""
    sched.cpu.processorCycles = cycle
    sched.run_due()
