"""Run control: stepping, continuing, and noticing what must stop the run.

The machine runs at its own speed under the debugger. Nothing is checked per
instruction; each thing that can stop a run is noticed where it happens:

- an exec checkpoint, and the target of `next` and `until`, through a fetch hook
  at its address (`Machine.add_fetch_hook`): the hook keeps the instruction from
  executing and asks the scheduler to stop, so the run stops before it;
- a load or store checkpoint through a wrapper around the bus page's reader or
  writer, which notes the access and asks to stop after the instruction;
- a peripheral's event through its listener (`add_listener(callback(kind, detail,
  cycle))`, the robot's register loads and PB4);
- a BASIC statement start (`bline`, `bstep`) through a store watch on the break
  check's write to DRA2, after which the few instructions up to the return from
  CHRGET are stepped (basic/debugview.py says why that is a statement start);
- `finish` through a load watch on the stack above the current frame: the RTS
  or RTI that pops it is the return.

Conditions are evaluated once the run has stopped there, and the run goes on at
once if they do not hold. Single steps go through `Machine.step`, which does what
`Machine.run` does for one instruction, so a program reaches the same state at
the same cycle with or without the debugger. History and trace record only the
instructions stepped (a trace file makes every run step).
"""
from __future__ import annotations

import signal
from collections import deque
from dataclasses import dataclass

from aim65.debugger import memory
from aim65.debugger.checkpoints import Checkpoint, EventPoint, LinePoint, Point, PointTable
from aim65.debugger.disasm import Disasm
from aim65.debugger.expressions import Context, Expression, ExpressionError
from aim65.debugger.registers import registers_line
from aim65.devices.via6522 import REGISTER_NAMES
from aim65.firmware.entries import MONITOR_ROM_START as MONITOR_START
from aim65.typist import BREAK_COLUMNS as BREAK_CHECK_COLUMNS

DRA2 = 0xA480                  # the RIOT's keyboard columns: BASIC's break check writes $7F here

OPCODE_JSR = 0x20
STACK = 0x0100
EXEC_RANGE_MAX = 0x100            # addresses one exec checkpoint may cover (a fetch hook each)
STATEMENT_WINDOW = 200            # instructions from the break check to CHRGET at most
CHIPS = {"via": "user_via", "user_via": "user_via", "sysvia": "system_via", "system_via": "system_via"}


@dataclass
class Stop:
    """Why a run stopped: step, next, finish, until, continue ends as break, watch,
    event, bline, bstep, keywait, limit, interrupt, error, or a reason of the machine."""

    reason: str
    pc: int
    cycles: int
    detail: str = ""

    def __str__(self) -> str:
        text = f"[{self.reason}] PC=${self.pc:04X} cycles={self.cycles}"
        return f"{text}  {self.detail}" if self.detail else text


def register_offset(name: str) -> int:
    """A VIA register's offset from its name (`ORB`, `T1C-L` or `T1CL`, any case)."""
    wanted = name.upper().replace("-", "")
    for offset, reg in enumerate(REGISTER_NAMES):
        if reg.replace("-", "") == wanted:
            return offset
    raise ValueError(f"unknown VIA register {name!r}: one of {' '.join(REGISTER_NAMES)}")


class NoBasic:
    """Stands in for the BASIC view when none is given: BASIC commands say so."""

    CHRGET_FIRST = CHRGET_LAST = -1

    def __getattr__(self, name):
        def refuse(*args, **kwargs):
            raise ValueError("the BASIC view is not attached (aim65 debug attaches it)")
        return refuse


class Debugger:
    def __init__(self, machine, basic=None, history_size: int = 256) -> None:
        """basic: the BASIC view (basic/debugview.py BasicView) for bline, bstep, line, list,
        vars and BASIC variables in expressions; None leaves those out."""
        self.m = machine
        self.points = PointTable()
        self.disasm = Disasm(machine.peek, machine.labels)
        self.labels = self.disasm.labels
        self.basic = basic if basic is not None else NoBasic()
        self.history: deque = deque(maxlen=history_size)
        self.trace_file = None
        self.robot = machine.peripherals.get("robot")
        self.event_sources = []
        self._fetch_hooks: set[int] = set()
        self._hooked_pages: dict[int, tuple] = {}
        self._loads: set[int] = set()          # addresses whose reads are looked at
        self._stores: set[int] = set()         # addresses whose writes are looked at
        self._watched_loads: set[int] = set()  # ... of those, the ones load checkpoints cover
        self._watched_stores: set[int] = set()
        self._accesses: list = []              # (address, "load"/"store", value, instruction address)
        self._events: list = []                # (device, kind, detail, cycle)
        self._fired: tuple | None = None       # what a fetch hook stopped for
        self._suspended = False                # the first instruction of a run leaves its breakpoint
        self._target: tuple | None = None      # (address, SP or None): next / until
        self._finish_sp: int | None = None
        self._stack_read = False
        self._bstep = False
        self._statement = 0                    # 0 wait for the break check, 1 before CHRGET, 2 in CHRGET
        self._statement_steps = 0
        self._interrupted = False
        for name, device in machine.peripherals.items():
            if hasattr(device, "add_listener"):
                device.add_listener(lambda kind, detail, cycle, name=name: self._on_event(name, kind, detail,
                                                                                       cycle))
                self.event_sources.append(name)

    # -- making points -----------------------------------------------------

    def context(self, fields: dict | None = None) -> Context:
        return Context(self.m.cpu, self.m.peek, self.m.cycles, self.basic, fields or {})

    def expression(self, text: str | None) -> Expression | None:
        return Expression(text, self.labels) if text else None

    def break_at(self, address: int, condition: str | None = None, count: int = 1,
                 end: int | None = None) -> Checkpoint:
        """Stop before the instruction at address (or anywhere in address..end)."""
        start, last = address & 0xFFFF, (address if end is None else end) & 0xFFFF
        if last < start:
            raise ValueError(f"the range ${start:04X}-${last:04X} ends before it starts")
        if last - start + 1 > EXEC_RANGE_MAX:
            raise ValueError(f"a breakpoint covers {EXEC_RANGE_MAX} addresses at most")
        cp = Checkpoint(self.points.new_id(), self.expression(condition), ignore=max(1, count) - 1,
                        start=start, end=last, exec=True, where=self.disasm.name_of(start))
        self.points.add(cp)
        self._sync_hooks()
        return cp

    def watch(self, lo: int, hi: int | None = None, access: str = "store",
              condition: str | None = None) -> Checkpoint:
        """Stop after an instruction that loads and/or stores memory in lo..hi."""
        load, store = _access(access)
        lo, hi = lo & 0xFFFF, (lo if hi is None else hi) & 0xFFFF
        if hi < lo:
            raise ValueError(f"the range ${lo:04X}-${hi:04X} ends before it starts")
        cp = Checkpoint(self.points.new_id(), self.expression(condition), start=lo, end=hi,
                        load=load, store=store, where=self.disasm.name_of(lo) if lo == hi else "")
        self.points.add(cp)
        self._sync_hooks()
        return cp

    def watch_register(self, chip: str, register: str, access: str = "store",
                       condition: str | None = None) -> Checkpoint:
        """A watch on a VIA register in all its mirrors (chip "via" = the user VIA, or "sysvia")."""
        what = CHIPS.get(chip.lower())
        if what is None:
            raise ValueError(f"unknown chip {chip!r}: via (the user VIA) or sysvia")
        offset = register_offset(register)
        start, end, mask = memory.chip_range(what)
        load, store = _access(access)
        cp = Checkpoint(self.points.new_id(), self.expression(condition), start=start, end=end, load=load,
                        store=store, register=offset, mask=mask, where=f"{what} {REGISTER_NAMES[offset]}")
        self.points.add(cp)
        self._sync_hooks()
        return cp

    def catch(self, kind: str, condition: str | None = None, device: str | None = None) -> EventPoint:
        """Stop after an event a peripheral reports (the robot: load, pb4)."""
        if not self.event_sources:
            raise ValueError("no peripheral reports events (run without --no-robot for the robot's)")
        if device is not None and device not in self.event_sources:
            raise ValueError(f"no peripheral {device!r}: {' '.join(self.event_sources)}")
        point = EventPoint(self.points.new_id(), self.expression(condition), kind=kind.lower(), device=device)
        return self.points.add(point)

    def break_line(self, line: int, condition: str | None = None, count: int = 1) -> LinePoint:
        """Stop when BASIC line `line` starts (at its first statement)."""
        if not 0 <= line <= 63999:
            raise ValueError(f"a BASIC line number is 0..63999, not {line}")
        point = LinePoint(self.points.new_id(), self.expression(condition), ignore=max(1, count) - 1,
                          line=line)
        self.points.add(point)
        self._sync_hooks()
        return point

    def delete(self, ident: int | None = None) -> None:
        if ident is None:
            for point in self.points:
                self.points.remove(point.id)
        else:
            self.points.remove(ident)
        self._sync_hooks()

    def enable(self, ident: int, on: bool = True) -> Point:
        point = self.points.get(ident)
        point.enabled = on
        return point

    def set_ignore(self, ident: int, count: int) -> Point:
        point = self.points.get(ident)
        point.ignore = count
        return point

    # -- hooks: fetch hooks, bus page wrappers --------------------------------------

    def _sync_hooks(self) -> None:
        """Install exactly the fetch hooks and page wrappers the points and goals need."""
        wanted: set[int] = set()
        loads: set[int] = set()
        stores: set[int] = set()
        for cp in self.points.of(Checkpoint):
            addresses = [a for a in range(cp.start, cp.end + 1) if cp.covers(a)]
            if cp.exec:
                wanted.update(addresses)
            if cp.load:
                loads.update(addresses)
            if cp.store:
                stores.update(addresses)
        self._watched_loads, self._watched_stores = set(loads), set(stores)
        if self._target is not None:
            wanted.add(self._target[0])
        if self._finish_sp is not None:
            loads.update(range(STACK + self._finish_sp + 1, STACK + 0x100))
        if self._tracking_statements():
            stores.add(DRA2)
        for addr in self._fetch_hooks - wanted:
            self.m.remove_fetch_hook(addr, self._on_fetch)
        for addr in wanted - self._fetch_hooks:
            self.m.add_fetch_hook(addr, self._on_fetch)
        self._fetch_hooks = wanted
        self._loads, self._stores = loads, stores
        pages = {a >> 8 for a in loads | stores}
        bus = self.m.bus
        for page in list(self._hooked_pages):
            if page not in pages:
                bus.readers[page], bus.writers[page] = self._hooked_pages.pop(page)
        for page in pages - set(self._hooked_pages):
            rd, wr = bus.readers[page], bus.writers[page]
            self._hooked_pages[page] = (rd, wr)
            bus.readers[page] = self._make_reader(rd)
            bus.writers[page] = self._make_writer(wr)

    def _tracking_statements(self) -> bool:
        return self._bstep or bool(self.points.of(LinePoint))

    def _make_reader(self, rd):
        ram, noted = self.m.bus.ram, self._load_seen

        def reader(addr):
            value = ram[addr] if rd is None else rd(addr)
            noted(addr, value)
            return value
        return reader

    def _make_writer(self, wr):
        ram, noted = self.m.bus.ram, self._store_seen

        def writer(addr, value):
            if wr is None:
                ram[addr] = value
            else:
                wr(addr, value)
            noted(addr, value)
        return writer

    def _load_seen(self, addr: int, value: int) -> None:
        if addr in self._loads:
            stop = False
            if self._finish_sp is not None and STACK + self._finish_sp < addr < STACK + 0x100:
                self._stack_read = stop = True
            if addr in self._watched_loads:
                self._accesses.append((addr, "load", value, (self.m.cpu.pc - 1) & 0xFFFF))
                stop = True
            if stop:
                self.m.scheduler.request_stop("access")

    def _store_seen(self, addr: int, value: int) -> None:
        if addr in self._stores:
            pc = self.m.cpu.pc
            stop = False
            if (addr == DRA2 and value == BREAK_CHECK_COLUMNS and pc < MONITOR_START and self._statement == 0
                    and self._tracking_statements()):
                self._statement, self._statement_steps = 1, 0
                stop = True
            if addr in self._watched_stores:
                self._accesses.append((addr, "store", value, (pc - 1) & 0xFFFF))
                stop = True
            if stop:
                self.m.scheduler.request_stop("access")

    def _on_fetch(self, pc: int) -> bool:
        if self._suspended:
            return False
        target = self._target
        if target is not None and target[0] == pc and target[1] in (None, self.m.cpu.sp):
            return self._fire(("target", None, ""))
        ctx = None
        for cp in self.points.of(Checkpoint):
            if cp.exec and cp.covers(pc):
                ctx = ctx or self.context()
                try:
                    if cp.hit(ctx):
                        return self._fire(("break", cp, cp.describe()))
                except ValueError as exc:
                    return self._fire(("error", cp, f"the condition of #{cp.id}: {exc}"))
        return False

    def _fire(self, what: tuple) -> bool:
        self._fired = what
        self.m.scheduler.request_stop("break")
        return True

    def _on_event(self, device: str, kind: str, detail: dict, cycle: int) -> None:
        if any(p.matches(device, kind) for p in self.points.of(EventPoint)):
            self._events.append((device, kind, detail, cycle))
            self.m.scheduler.request_stop("event")

    # -- the run loop ---------------------------------------------------------------

    def _stop(self, reason: str, detail: str = "") -> Stop:
        return Stop(reason, self.m.cpu.pc, self.m.cycles, detail)

    def registers_line(self) -> str:
        return registers_line(self.m.cpu)

    def _step_once(self) -> str | None:
        """One instruction through Machine.step, recorded in the history (and the trace) if it ran."""
        m, cpu = self.m, self.m.cpu
        entry = (m.cycles, cpu.pc, cpu.a, cpu.x, cpu.y, cpu.sp, cpu.p)
        why = m.step()
        if m.cycles != entry[0]:
            self.history.append(entry)
            if self.trace_file is not None:
                self.trace_file.write(_history_line(entry, self.disasm) + "\n")
        return why

    def _go(self, reason: str, max_cycles: int | None = None, steps: int | None = None) -> Stop:
        m = self.m
        limit = None if max_cycles is None else m.cycles + max_cycles
        self._sync_hooks()
        first, done = True, 0
        while True:
            if limit is not None and m.cycles >= limit:
                return self._stop("limit", f"{max_cycles} cycles")
            if first or steps is not None or self._statement or self.trace_file is not None:
                self._suspended = first
                try:
                    why = self._step_once()
                finally:
                    self._suspended = False
                first = False
                done += 1
            else:
                why = m.run(None if limit is None else limit - m.cycles)
            stop = self._settle(why, reason)
            if stop is not None:
                return stop
            if steps is not None and done >= steps:
                return self._stop(reason)

    def _settle(self, why: str | None, reason: str) -> Stop | None:
        """After a run or a step: what stopped it, and whether the debugger stops."""
        fired, self._fired = self._fired, None
        if fired is not None:
            kind, _point, detail = fired
            if kind == "target":
                return self._stop(reason)
            return self._stop(kind, detail)
        stop = self._check_accesses() or self._check_events()
        if stop is not None:
            return stop
        if self._finish_sp is not None and self._stack_read:
            self._stack_read = False
            if self._returned(self._finish_sp):
                return self._stop("finish")
        if self._statement:
            stop = self._statement_step()
            if stop is not None:
                return stop
        if self._interrupted or why == "interrupt":
            self._interrupted = False
            return self._stop("interrupt", "Ctrl-C")
        if why in (None, "access", "event", "break", "limit"):
            return None
        if why == "keywait":
            return self._stop("keywait", "the machine waits for a key")
        return self._stop(why)

    def _check_accesses(self) -> Stop | None:
        accesses, self._accesses = self._accesses, []
        ctx = None
        for addr, op, value, at in accesses:
            for cp in self.points.of(Checkpoint):
                if getattr(cp, op) and cp.covers(addr):
                    ctx = ctx or self.context()
                    try:
                        fires = cp.hit(ctx)
                    except ValueError as exc:
                        return self._stop("error", f"the condition of #{cp.id}: {exc}")
                    if fires:
                        return self._stop("watch", f"#{cp.id} {op} ${addr:04X} = ${value:02X} by ${at:04X}")
        return None

    def _check_events(self) -> Stop | None:
        events, self._events = self._events, []
        for device, kind, detail, cycle in events:
            fields = {str(k).lower(): v for k, v in detail.items()}
            for point in self.points.of(EventPoint):
                if point.matches(device, kind):
                    try:
                        fires = point.hit(self.context(fields))
                    except ValueError as exc:
                        return self._stop("error", f"the condition of #{point.id}: {exc}")
                    if fires:
                        text = " ".join(f"{k}={v}" for k, v in detail.items())
                        return self._stop("event", f"#{point.id} {device} {kind} {text} at cycle {cycle}")
        return None

    def _returned(self, sp0: int) -> bool:
        """Whether the instruction just done was an RTS or RTI that popped the frame above sp0."""
        cpu, peek = self.m.cpu, self.m.peek
        if cpu.sp <= sp0:
            return False
        popped = peek(STACK + ((cpu.sp - 1) & 0xFF)) | peek(STACK + cpu.sp) << 8
        return cpu.pc in (popped, (popped + 1) & 0xFFFF)

    def _statement_step(self) -> Stop | None:
        pc = self.m.cpu.pc
        in_chrget = self.basic.CHRGET_FIRST <= pc <= self.basic.CHRGET_LAST
        self._statement_steps += 1
        if self._statement == 1:
            if in_chrget:
                self._statement = 2
            elif self._statement_steps > STATEMENT_WINDOW:
                self._statement = 0              # a break check that no statement followed (LIST)
            return None
        if in_chrget:
            return None
        self._statement = 0
        if self._bstep:
            line = self.basic.line_number()
            return self._stop("bstep", "direct mode" if line is None else f"line {line}")
        line = self.basic.line_number()
        points = [p for p in self.points.of(LinePoint) if p.enabled and p.line == line]
        if not points or not self.basic.at_line_start():
            return None
        ctx = self.context()
        for point in points:
            try:
                if point.hit(ctx):
                    return self._stop("bline", f"#{point.id} BASIC line {line} starts")
            except ValueError as exc:
                return self._stop("error", f"the condition of #{point.id}: {exc}")
        return None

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

    # -- run control (the commands) ---------------------------------------------------

    def step(self, n: int = 1) -> Stop:
        """Execute n instructions (stopping early at a breakpoint, watch or event)."""
        if n < 1:
            raise ValueError(f"step counts 1 or more instructions, not {n}")
        return self._with_sigint(lambda: self._go("step", steps=n))

    def next(self) -> Stop:
        """Step over a JSR: run until it returns to the next instruction with the same SP."""
        cpu = self.m.cpu
        if self.m.peek(cpu.pc) != OPCODE_JSR:
            return self._with_sigint(lambda: self._go("next", steps=1))
        return self._towards(((cpu.pc + 3) & 0xFFFF, cpu.sp), "next")

    def until(self, address: int, max_cycles: int | None = None) -> Stop:
        """Run until PC reaches address."""
        return self._towards((address & 0xFFFF, None), "until", max_cycles)

    def _towards(self, target: tuple, reason: str, max_cycles: int | None = None) -> Stop:
        self._target = target
        try:
            return self._with_sigint(lambda: self._go(reason, max_cycles))
        finally:
            self._target = None
            self._sync_hooks()

    def finish(self) -> Stop:
        """Run until the current subroutine returns: an RTS or RTI pops the frame above SP."""
        sp = self.m.cpu.sp
        if sp == 0xFF:
            raise ValueError("the stack is empty (SP=$FF): there is no subroutine to finish")
        self._finish_sp, self._stack_read = sp, False
        try:
            return self._with_sigint(lambda: self._go("finish"))
        finally:
            self._finish_sp = None
            self._sync_hooks()

    def cont(self, max_cycles: int | None = None) -> Stop:
        """Run until a point stops it, the machine waits for a key, or max_cycles have passed."""
        return self._with_sigint(lambda: self._go("continue", max_cycles))

    def bstep(self, max_cycles: int | None = None) -> Stop:
        """Run to the start of the next BASIC statement."""
        self._bstep = True
        try:
            return self._with_sigint(lambda: self._go("bstep", max_cycles))
        finally:
            self._bstep = False
            self._statement = 0
            self._sync_hooks()

    # -- trace and history ------------------------------------------------------------

    def trace_to(self, path: str | None) -> None:
        if self.trace_file is not None:
            self.trace_file.close()
            self.trace_file = None
        if path:
            self.trace_file = open(path, "w")

    def history_lines(self, n: int = 20) -> list[str]:
        return [_history_line(entry, self.disasm) for entry in list(self.history)[-n:]]


def _history_line(entry: tuple, disasm: Disasm) -> str:
    cycles, pc, a, x, y, sp, p = entry
    return (f"{cycles:>12} {pc:04X} A={a:02X} X={x:02X} Y={y:02X} SP={sp:02X} P={p:02X}  "
            f"{disasm.one(pc)[1]}")


def _access(text: str) -> tuple[bool, bool]:
    """(load, store) from r / w / rw, or load / store / both."""
    t = text.lower()
    table = {"r": (True, False), "load": (True, False), "w": (False, True), "store": (False, True),
             "rw": (True, True), "wr": (True, True), "both": (True, True)}
    if t not in table:
        raise ValueError(f"a watch is on load, store or both (r, w, rw), not {text!r}")
    return table[t]


__all__ = ["Debugger", "ExpressionError", "Stop", "register_offset"]
