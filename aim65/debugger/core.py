"""The debugger's engine: run control, breakpoints, watches, history and trace.

Everything works through the Machine's public surface (step, run, peek, bus pages,
scheduler) and the documented AIM 65 BASIC zero page, so it serves our ROMs and a
genuine BASIC ROM alike. Stepping goes through `Machine.step`, which takes IRQs
and due events exactly as `Machine.run` does, so a run under the debugger ends in
the same state and cycle count as one without it.
"""
from __future__ import annotations

import signal
from collections import deque
from dataclasses import dataclass, field

from aim65.debugger.conditions import Expression
from aim65.debugger.disasm import Disasm

# AIM 65 BASIC zero page (genuine addresses, see aim65-basic.md section 4)
CURLIN = 0x81
TXTPTR = 0xC6
CHRGET_LO, CHRGET_HI = 0xBF, 0xD6
DRA2 = 0xA480                  # BASIC's break check writes $7F here before every statement
OPCODE_JSR, OPCODE_RTS, OPCODE_RTI, OPCODE_BRK = 0x20, 0x60, 0x40, 0x00

VIA_REGISTERS = ["ORB", "ORA", "DDRB", "DDRA", "T1CL", "T1CH", "T1LL", "T1LH", "T2CL", "T2CH",
                 "SR", "ACR", "PCR", "IFR", "IER", "ORANH"]
VIA_BASE, VIA_END = 0xA000, 0xA400


@dataclass
class Stop:
    """Why a run stopped."""

    reason: str          # step, break, watch, bline, bstep, event, finish, until, keywait, limit, interrupt
    pc: int
    cycles: int
    detail: str = ""

    def __str__(self) -> str:
        text = f"[{self.reason}] PC=${self.pc:04X} cycles={self.cycles}"
        return f"{text}  {self.detail}" if self.detail else text


@dataclass
class Breakpoint:
    """Stop before the instruction at `address` (kind exec), when BASIC line `line`
    starts (kind bline), or on a robot event (kind load / pb4)."""

    id: int
    kind: str
    address: int | None = None
    line: int | None = None
    leg: int | None = None
    condition: Expression | None = None
    count: int = 1                # stop on the count-th hit and every hit after it
    hits: int = 0
    enabled: bool = True
    name: str = ""

    def describe(self) -> str:
        if self.kind == "exec":
            where = f"${self.address:04X}" + (f" ({self.name})" if self.name else "")
        elif self.kind == "bline":
            where = f"BASIC line {self.line}"
        elif self.kind == "load":
            where = "register load" + ("" if self.leg is None else f" of leg {self.leg}")
        else:
            where = "PB4 change"
        extra = f" if {self.condition}" if self.condition else ""
        extra += f" count {self.count}" if self.count > 1 else ""
        state = "" if self.enabled else " [disabled]"
        return f"#{self.id} break {where}{extra}  hits={self.hits}{state}"


@dataclass
class Watch:
    """Stop after an instruction that reads and/or writes memory in [lo, hi]."""

    id: int
    lo: int
    hi: int
    access: str = "w"             # r, w or rw
    via_register: int | None = None
    condition: Expression | None = None
    hits: int = 0
    enabled: bool = True
    log: list = field(default_factory=list)

    def matches(self, addr: int, kind: str) -> bool:
        if not self.enabled or kind not in self.access:
            return False
        if self.via_register is not None:
            return VIA_BASE <= addr < VIA_END and (addr & 0xF) == self.via_register
        return self.lo <= addr <= self.hi

    def describe(self) -> str:
        if self.via_register is not None:
            where = f"VIA {VIA_REGISTERS[self.via_register]} (${VIA_BASE + self.via_register:04X})"
        elif self.lo == self.hi:
            where = f"${self.lo:04X}"
        else:
            where = f"${self.lo:04X}-${self.hi:04X}"
        state = "" if self.enabled else " [disabled]"
        return f"#{self.id} watch {self.access} {where}  hits={self.hits}{state}"


class Debugger:
    def __init__(self, machine, history_size: int = 256) -> None:
        self.m = machine
        self.robot = machine.peripherals.get("robot")
        self.points: dict[int, Breakpoint | Watch] = {}
        self._next_id = 1
        self.history: deque = deque(maxlen=history_size)
        self.trace_file = None
        self.disasm = Disasm(machine.peek, machine.labels)
        self.labels = self.disasm.labels
        self._hooked: dict[int, tuple] = {}
        self._accesses: list = []          # (addr, kind, value, pc) seen during the current instruction
        self._events: list = []            # robot events seen during the current instruction
        self._interrupted = False
        self._last_curlin = self._curlin()
        if self.robot is not None and hasattr(self.robot, "add_listener"):
            self.robot.add_listener(self._robot_event)

    # -- breakpoints and watches -------------------------------------------

    def _new_id(self) -> int:
        i = self._next_id
        self._next_id += 1
        return i

    def break_at(self, address: int, condition: str | None = None, count: int = 1) -> Breakpoint:
        bp = Breakpoint(self._new_id(), "exec", address=address & 0xFFFF,
                        condition=Expression(condition) if condition else None, count=max(1, count),
                        name=self.disasm.by_addr.get(address & 0xFFFF, ""))
        self.points[bp.id] = bp
        return bp

    def break_line(self, line: int, condition: str | None = None, count: int = 1) -> Breakpoint:
        bp = Breakpoint(self._new_id(), "bline", line=line,
                        condition=Expression(condition) if condition else None, count=max(1, count))
        self.points[bp.id] = bp
        return bp

    def break_event(self, kind: str, leg: int | None = None) -> Breakpoint:
        """kind "load" (a controller register latches; optionally only leg K) or "pb4"."""
        if self.robot is None:
            raise ValueError("no robot is attached (run without --no-robot)")
        bp = Breakpoint(self._new_id(), kind, leg=leg)
        self.points[bp.id] = bp
        return bp

    def watch(self, lo: int, hi: int | None = None, access: str = "w", condition: str | None = None) -> Watch:
        access = "".join(sorted(set(access.lower()))).replace("wr", "rw")
        if access not in ("r", "w", "rw"):
            raise ValueError("watch access is r, w or rw")
        w = Watch(self._new_id(), lo & 0xFFFF, (lo if hi is None else hi) & 0xFFFF, access,
                  condition=Expression(condition) if condition else None)
        self.points[w.id] = w
        self._hook_pages(range(w.lo >> 8, (w.hi >> 8) + 1))
        return w

    def watch_via(self, register: str, access: str = "w") -> Watch:
        name = register.upper()
        if name not in VIA_REGISTERS:
            raise ValueError(f"unknown VIA register {register!r}: one of {' '.join(VIA_REGISTERS)}")
        w = self.watch(VIA_BASE, VIA_END - 1, access)
        w.via_register = VIA_REGISTERS.index(name)
        return w

    def delete(self, ident: int | None = None) -> None:
        if ident is None:
            self.points.clear()
        elif ident in self.points:
            del self.points[ident]
        else:
            raise ValueError(f"no breakpoint or watch #{ident}")
        if not any(isinstance(p, Watch) for p in self.points.values()):
            self._unhook_pages()

    def enable(self, ident: int, on: bool = True) -> None:
        if ident not in self.points:
            raise ValueError(f"no breakpoint or watch #{ident}")
        self.points[ident].enabled = on

    # -- memory access hooks (installed only while watches exist) ------------

    def _hook_pages(self, pages) -> None:
        bus = self.m.bus
        for page in pages:
            if page in self._hooked:
                continue
            rd, wr = bus.readers[page], bus.writers[page]
            self._hooked[page] = (rd, wr)
            bus.readers[page] = self._make_reader(rd)
            bus.writers[page] = self._make_writer(wr)

    def _unhook_pages(self) -> None:
        bus = self.m.bus
        for page, (rd, wr) in self._hooked.items():
            bus.readers[page], bus.writers[page] = rd, wr
        self._hooked.clear()

    def _make_reader(self, rd):
        ram, accesses, cpu = self.m.bus.ram, self._accesses, self.m.cpu

        def reader(addr):
            value = ram[addr] if rd is None else rd(addr)
            accesses.append((addr, "r", value, cpu.pc))
            return value
        return reader

    def _make_writer(self, wr):
        ram, accesses, cpu = self.m.bus.ram, self._accesses, self.m.cpu

        def writer(addr, value):
            accesses.append((addr, "w", value, cpu.pc))
            if wr is None:
                ram[addr] = value
            else:
                wr(addr, value)
        return writer

    def _robot_event(self, kind: str, detail: dict, cycle: int) -> None:
        self._events.append((kind, detail, cycle))

    # -- state helpers -------------------------------------------------------

    def _curlin(self) -> int:
        peek = self.m.peek
        return peek(CURLIN) | peek(CURLIN + 1) << 8

    def _condition_ok(self, cond: Expression | None) -> bool:
        return cond is None or bool(cond.evaluate(self.m.cpu, self.m.peek, self.m.cycles))

    def _stop(self, reason: str, detail: str = "") -> Stop:
        return Stop(reason, self.m.cpu.pc, self.m.cycles, detail)

    def _needs_stepping(self) -> bool:
        return bool(self.trace_file) or any(p.enabled for p in self.points.values())

    def registers_line(self) -> str:
        c = self.m.cpu
        flags = "".join(f if c.p & bit else "." for f, bit in zip("NV-BDIZC", (128, 64, 32, 16, 8, 4, 2, 1)))
        return f"PC={c.pc:04X} A={c.a:02X} X={c.x:02X} Y={c.y:02X} SP={c.sp:02X} P={c.p:02X} {flags}"

    # -- the stepping engine ---------------------------------------------------

    def _one(self):
        """Execute one instruction under observation; returns a Stop or None."""
        m, cpu = self.m, self.m.cpu
        pc = cpu.pc
        entry = (m.cycles, pc, cpu.a, cpu.x, cpu.y, cpu.sp, cpu.p)
        self.history.append(entry)
        if self.trace_file is not None:
            self.trace_file.write(f"{entry[0]:>12} {pc:04X} A={entry[2]:02X} X={entry[3]:02X} "
                                  f"Y={entry[4]:02X} SP={entry[5]:02X} P={entry[6]:02X}  "
                                  f"{self.disasm.one(pc)[1]}\n")
        self._accesses.clear()
        self._events.clear()
        reason = m.step()
        if reason:
            return self._stop(reason, "the machine waits for a key" if reason == "keywait" else "")
        for p in self.points.values():
            if isinstance(p, Watch):
                for addr, kind, value, at in self._accesses:
                    if p.matches(addr, kind) and self._condition_ok(p.condition):
                        p.hits += 1
                        p.log.append((m.cycles, addr, kind, value, at))
                        return self._stop("watch", f"#{p.id} {'read' if kind == 'r' else 'write'} "
                                          f"${addr:04X} = ${value:02X} by ${at:04X}")
        for kind, detail, cycle in self._events:
            for p in self.points.values():
                if isinstance(p, Breakpoint) and p.enabled and p.kind == kind:
                    if kind == "load" and p.leg is not None and detail.get("leg") != p.leg:
                        continue
                    p.hits += 1
                    text = " ".join(f"{k}={v}" for k, v in detail.items())
                    return self._stop("event", f"#{p.id} {kind} {text} at cycle {cycle}")
        newpc = cpu.pc
        for p in self.points.values():
            if isinstance(p, Breakpoint) and p.enabled and p.kind == "exec" and p.address == newpc:
                if self._condition_ok(p.condition):
                    p.hits += 1
                    if p.hits >= p.count:
                        return self._stop("break", p.describe())
        cur = self._curlin()
        if cur != self._last_curlin:
            self._last_curlin = cur
            for p in self.points.values():
                if (isinstance(p, Breakpoint) and p.enabled and p.kind == "bline" and p.line == cur
                        and self._condition_ok(p.condition)):
                    p.hits += 1
                    if p.hits >= p.count:
                        return self._stop("bline", f"BASIC line {cur} starts")
        if self._interrupted:
            self._interrupted = False
            return self._stop("interrupt", "Ctrl-C")
        return None

    def _loop(self, done, max_cycles: int | None, first_free: bool = True) -> Stop:
        """Step until a breakpoint/watch/event stops us or done() says so."""
        limit = None if max_cycles is None else self.m.cycles + max_cycles
        first = first_free
        while True:
            if limit is not None and self.m.cycles >= limit:
                return self._stop("limit", f"{max_cycles} cycles")
            if first:
                # leaving a breakpoint address must not hit it again at once
                saved = [(p, p.enabled) for p in self.points.values()
                         if isinstance(p, Breakpoint) and p.kind == "exec" and p.address == self.m.cpu.pc]
                for p, _ in saved:
                    p.enabled = False
                stop = self._one()
                for p, was in saved:
                    p.enabled = was
                first = False
            else:
                stop = self._one()
            if stop is not None:
                return stop
            result = done()
            if result:
                return self._stop(*result) if isinstance(result, tuple) else self._stop(result)

    def _with_sigint(self, fn):
        def handler(signum, frame):
            self._interrupted = True
            self.m.scheduler.request_stop("interrupt")
        try:
            old = signal.signal(signal.SIGINT, handler)
        except ValueError:          # not in the main thread
            return fn()
        try:
            return fn()
        finally:
            signal.signal(signal.SIGINT, old)

    # -- run control (the commands) ----------------------------------------------

    def step(self, n: int = 1) -> Stop:
        count = [0]

        def done():
            count[0] += 1
            return "step" if count[0] >= n else None
        return self._with_sigint(lambda: self._loop(done, None))

    def next(self) -> Stop:
        """Step over a JSR (run until it returns); otherwise one step."""
        cpu = self.m.cpu
        if self.m.peek(cpu.pc) != OPCODE_JSR:
            return self.step(1)
        ret, sp = (cpu.pc + 3) & 0xFFFF, cpu.sp
        return self._with_sigint(lambda: self._loop(
            lambda: "step" if cpu.pc == ret and cpu.sp == sp else None, None))

    def finish(self) -> Stop:
        """Run until the current subroutine returns (an RTS/RTI that pops above our frame)."""
        cpu = self.m.cpu
        sp0 = cpu.sp
        state = {"op": self.m.peek(cpu.pc)}

        def done():
            was = state["op"]
            state["op"] = self.m.peek(cpu.pc)
            if was in (OPCODE_RTS, OPCODE_RTI) and cpu.sp > sp0:
                return "finish"
            return None
        return self._with_sigint(lambda: self._loop(done, None))

    def until(self, address: int, max_cycles: int | None = None) -> Stop:
        address &= 0xFFFF
        return self._with_sigint(lambda: self._loop(
            lambda: "until" if self.m.cpu.pc == address else None, max_cycles))

    def cont(self, max_cycles: int | None = None) -> Stop:
        if self._needs_stepping():
            return self._with_sigint(lambda: self._loop(lambda: None, max_cycles))

        def fast():
            reason = self.m.run(max_cycles)
            self._last_curlin = self._curlin()
            if reason == "interrupt":
                self._interrupted = False
                return self._stop("interrupt", "Ctrl-C")
            detail = "the machine waits for a key" if reason == "keywait" else ""
            return self._stop(reason or "stopped", detail)
        return self._with_sigint(fast)

    def bstep(self, max_cycles: int | None = None) -> Stop:
        """Run to the start of the next BASIC statement.

        BASIC checks the break key (DRA2 := $7F) before every statement; after that
        check the statement loop calls CHRGET, and when CHRGET returns TXTPTR points
        at the statement's first character and CURLIN names its line. Both ROMs do
        this, so no labels are needed.
        """
        self._hook_pages([DRA2 >> 8])
        cpu = self.m.cpu
        state = {"phase": 0}

        def done():
            if state["phase"] == 0:
                if any(a == DRA2 and k == "w" and v == 0x7F for a, k, v, _ in self._accesses):
                    state["phase"] = 1
            elif state["phase"] == 1:
                if CHRGET_LO <= cpu.pc <= CHRGET_HI:
                    state["phase"] = 2
            elif not CHRGET_LO <= cpu.pc <= CHRGET_HI:
                return "bstep", f"line {self._curlin()}"
            return None
        try:
            return self._with_sigint(lambda: self._loop(done, max_cycles))
        finally:
            if not any(isinstance(p, Watch) for p in self.points.values()):
                self._unhook_pages()

    # -- trace ------------------------------------------------------------------

    def trace_to(self, path: str | None) -> None:
        if self.trace_file is not None:
            self.trace_file.close()
            self.trace_file = None
        if path:
            self.trace_file = open(path, "w")

    def history_lines(self, n: int = 20) -> list[str]:
        out = []
        for cycles, pc, a, x, y, sp, p in list(self.history)[-n:]:
            out.append(f"{cycles:>12} {pc:04X} A={a:02X} X={x:02X} Y={y:02X} SP={sp:02X} P={p:02X}  "
                       f"{self.disasm.one(pc)[1]}")
        return out
