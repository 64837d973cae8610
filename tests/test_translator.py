"""The translated code against py65's plain MPU: every legal opcode, every addressing
mode, page crossings, BCD, device accesses with their cycle counts, RAM code that
changes, and random instruction sequences traced over several instructions."""
import random
from types import SimpleNamespace

import pytest
from py65.devices.mpu6502 import MPU

from aim65.core import translator
from aim65.core.bus import Bus, Region
from aim65.core.cpu import CPU
from aim65.core.engine import UNTRANSLATED, TranslatingEngine
from aim65.core.scheduler import Scheduler
from aim65.core.translator import INVALID, STEP

RAM_END, DEVICE_PAGE, ROM_START = 0x7FFF, 0x80, 0x8100
LEGAL = [op for op in range(256) if MPU.disassemble[op][0] not in ("???", "BRK")]


class Device:
    """Registers that log every access with the CPU's cycle count and PC at that moment."""

    def __init__(self, cpu_ref):
        self.cpu_ref = cpu_ref
        self.log = []

    def read(self, addr):
        cpu = self.cpu_ref()
        self.log.append(("r", addr, cpu.processorCycles, cpu.pc))
        return (addr * 7 + len(self.log)) & 0xFF

    def write(self, addr, value):
        cpu = self.cpu_ref()
        self.log.append(("w", addr, value, cpu.processorCycles, cpu.pc))


class ReferenceMemory(list):
    """py65's plain memory list with the same map: RAM, the device page, ROM (writes dropped)."""

    def __init__(self, image, device):
        super().__init__(image)
        self.device = device

    def __getitem__(self, addr):
        if isinstance(addr, int) and addr >> 8 == DEVICE_PAGE:
            return self.device.read(addr & 0xFF)
        return list.__getitem__(self, addr)

    def __setitem__(self, addr, value):
        if addr >> 8 == DEVICE_PAGE:
            self.device.write(addr & 0xFF, value)
        elif addr <= RAM_END:
            list.__setitem__(self, addr, value)


class Rig:
    """Our bus, CPU and translating engine beside py65's MPU, on the same image."""

    def __init__(self, image):
        self.bus = Bus()
        self.bus.map(Region(0, RAM_END, "ram"))
        self.ours_dev = Device(lambda: self.cpu)
        self.bus.map(Region(DEVICE_PAGE << 8, (DEVICE_PAGE << 8) | 0xFF, "io", "device", self.ours_dev, 0xFF))
        self.bus.map(Region(ROM_START, 0xFFFF, "rom"), bytes(image[ROM_START:]))
        self.bus.ram[:RAM_END + 1] = image[:RAM_END + 1]
        self.cpu = CPU(self.bus)
        sched = Scheduler()
        sched.cpu = self.cpu
        machine = SimpleNamespace(cpu=self.cpu, bus=self.bus, scheduler=sched)
        self.engine = TranslatingEngine(machine, share=False)      # the tests rewrite ROM storage
        self.engine.code_changed([page != DEVICE_PAGE for page in range(256)], set())
        self.ref_dev = Device(lambda: self.ref)
        self.ref = MPU(memory=ReferenceMemory(image + [image[0]], self.ref_dev), pc=0)
        self.invalidated = 0

    def set_state(self, pc, a, x, y, sp, p):
        for cpu in (self.cpu, self.ref):
            cpu.pc, cpu.a, cpu.x, cpu.y, cpu.sp, cpu.p = pc, a, x, y, sp, p

    def run_ours(self):
        """One trace (or, where the engine would step, one py65 step)."""
        cpu = self.cpu
        entry = self.engine.traces.get(cpu.pc) or self.engine.translate(cpu.pc)
        if entry is not UNTRANSLATED:
            result = entry[1]()
            if result == INVALID:                 # RAM code changed: as the engine does
                self.engine._drop(cpu.pc)
                self.engine.translate(cpu.pc, fresh=True)
                self.invalidated += 1
                return self.run_ours()
            if result != STEP:
                return
        cpu.step()

    def state(self, cpu):
        return (cpu.pc, cpu.a, cpu.x, cpu.y, cpu.sp, cpu.p, cpu.processorCycles)

    def compare(self, what):
        assert self.state(self.cpu) == self.state(self.ref), what
        assert self.ours_dev.log == self.ref_dev.log, what
        assert self.bus.ram[:RAM_END + 1] == list.__getitem__(self.ref.memory, slice(0, RAM_END + 1)), what


def random_image(rng):
    image = list(rng.randbytes(0x10000))
    image[DEVICE_PAGE << 8:(DEVICE_PAGE + 1) << 8] = [0xFF] * 256
    return image


def operand_for(rng, mode):
    """Operands that reach RAM, ROM and the device page, and cross pages."""
    r = rng.random()
    if mode in ("abs", "abx", "aby", "ind"):
        if r < 0.2:
            return (DEVICE_PAGE << 8) | rng.choice((0x00, 0x10, 0xF8, 0xFF))
        if r < 0.4:
            return rng.randrange(0x100) << 8 | rng.randrange(0xF0, 0x100)      # near a page end
        return rng.randrange(0x10000)
    return rng.randrange(0x100)


@pytest.mark.parametrize("where", ["rom", "ram"])
def test_every_opcode_one_instruction_at_a_time(where, monkeypatch):
    """One-instruction traces: registers, flags, cycles, memory and device accesses."""
    monkeypatch.setattr(translator, "MAX_INSTRUCTIONS", 1)
    rng = random.Random(6502 if where == "rom" else 6510)
    rig = Rig(random_image(rng))
    ref_memory = rig.ref.memory

    def poke(addr, value):                 # into both, ROM storage included
        rig.bus.ram[addr] = value
        list.__setitem__(ref_memory, addr, value)

    for op in LEGAL:
        mode = MPU.disassemble[op][1]
        size = translator.SIZE[mode]
        for case in range(24):
            page = rng.randrange(ROM_START >> 8, 0xFF) if where == "rom" else rng.randrange(0x02, 0x7F)
            pc = page << 8 | (rng.randrange(0xF0, 0xFD) if case % 2 else rng.randrange(0xFD))
            operand = operand_for(rng, mode)
            if mode in ("inx", "iny"):
                operand = rng.randrange(0x100)
                if case % 3 == 0:              # a pointer into the device page, or near a page end
                    pointer = operand_for(rng, "abs")
                    for z in range(0x100):
                        poke(z, pointer >> (8 * (z & 1)) & 0xFF)
                    operand &= 0xFE
            for i, byte in enumerate([op] + [(operand >> (8 * i)) & 0xFF for i in range(size - 1)]):
                poke(pc + i, byte)
            rig.engine.invalidate_all()
            rig.ours_dev.log.clear()
            rig.ref_dev.log.clear()
            p = rng.randrange(256) | 0x30
            if MPU.disassemble[op][0] in ("ADC", "SBC"):
                p = p | 0x08 if case % 4 == 0 else p & ~0x08      # decimal mode: py65's own routine
            a, x, y, sp = (rng.randrange(256) for _ in range(4))
            rig.set_state(pc, a, x, y, sp, p)
            rig.run_ours()
            rig.ref.step()
            rig.compare(f"{op:02X} {MPU.disassemble[op]} at ${pc:04X} case {case}")


def legal_instruction(rng, code_start, code_end):
    op = rng.choice(LEGAL)
    name, mode = MPU.disassemble[op]
    if name in ("JMP", "JSR") and mode == "abs":
        operand = rng.randrange(code_start, code_end)
    elif name == "JMP":
        operand = operand_for(rng, "abs")
    else:
        operand = operand_for(rng, mode)
    size = translator.SIZE[mode]
    return [op] + [(operand >> (8 * i)) & 0xFF for i in range(size - 1)]


@pytest.mark.parametrize("where", ["rom", "ram"])
def test_random_sequences_traced(where):
    """Random legal code run as long traces, compared with py65 after each trace."""
    rng = random.Random(1975 if where == "rom" else 1976)
    start, end = (0xC000, 0xC400) if where == "rom" else (0x0400, 0x0800)
    traces = steps = 0
    for case in range(30):
        image = random_image(rng)
        addr, starts = start, []
        while addr < end - 3:
            ins = legal_instruction(rng, start, end)
            image[addr:addr + len(ins)] = ins
            starts.append(addr)
            addr += len(ins)
        rig = Rig(image)
        rig.set_state(start, rng.randrange(256), rng.randrange(256), rng.randrange(256), 0xFF,
                      (rng.randrange(256) | 0x30) & ~0x08 if case % 3 else rng.randrange(256) | 0x30)
        for _ in range(100):
            while MPU.disassemble[rig.bus.ram[rig.cpu.pc]][0] in ("???", "BRK") or rig.cpu.pc >= 0xFFFD:
                # random data as code: go on from one of the instructions written
                rig.cpu.pc = rig.ref.pc = rng.choice(starts)
            rig.run_ours()
            traces += 1
            while rig.ref.processorCycles < rig.cpu.processorCycles:
                rig.ref.step()
                steps += 1
            rig.compare(f"case {case} trace to ${rig.cpu.pc:04X}")
    assert traces == 3000 and steps > 2 * traces


def test_ram_code_that_changes_is_translated_again():
    """A trace of RAM code checks its opcodes, and reads its operands when it runs."""
    image = [0] * 0x10000
    image[0x0400:0x0407] = [0xA9, 0x01, 0x8D, 0x05, 0x04, 0xEA, 0x60]   # LDA #1; STA $0405; NOP; RTS
    rig = Rig(image)
    rig.set_state(0x0400, 0, 0, 0, 0xFD, 0x30)
    rig.run_ours()
    # the store hit the trace's own NOP: the trace ended after the store
    assert rig.cpu.pc == 0x0405 and rig.bus.ram[0x0405] == 0x01
    rig.bus.ram[0x0401] = 0x42                    # a new operand: the same trace sees it
    rig.bus.ram[0x0405] = 0xEA
    rig.cpu.pc = 0x0400
    rig.run_ours()
    assert rig.bus.ram[0x0405] == 0x42 and rig.cpu.pc == 0x0405
    rig.bus.ram[0x0400] = 0xA2                    # LDX #: the opcode changed
    entry = rig.engine.traces[0x0400]
    assert entry[1]() == INVALID


def test_trace_source_is_readable():
    image = [0] * 0x10000
    image[0xC000:0xC006] = [0xA5, 0x10, 0x69, 0x05, 0xD0, 0xFA]        # LDA $10; ADC #5; BNE
    rig = Rig(image)
    source = rig.engine.source_of(0xC000)
    assert "# $C000  LDA $10" in source and "# $C004  BNE $C000" in source
    assert "a = ram[0x10]" in source
