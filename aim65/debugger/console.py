"""The debugger's command prompt: the commands, their aliases and their help.

Commands read the same from a terminal (with history through readline) and from
a `--commands` file, one per line; `#` starts a comment. Addresses are hex (as in
MAME's and VICE's monitors: `break e97a`, `$E97A` and `0xE97A` also work) or a
label from our ROMs' assembler maps; counts and BASIC line numbers are decimal.
"""
from __future__ import annotations

import shlex
import sys

from aim65.debugger.basicview import BasicView
from aim65.debugger.conditions import ExpressionError, parse_number
from aim65.debugger.core import VIA_REGISTERS, Breakpoint, Debugger, Watch

HELP = {
    "step": ("step [N]", "execute N instructions (default 1)"),
    "next": ("next", "step over a JSR: run until the subroutine returns"),
    "finish": ("finish", "run until the current subroutine returns (RTS/RTI)"),
    "continue": ("continue [CYCLES]", "run until a breakpoint, watch or the cycle limit (at a terminal typed "
                 "keys go to the AIM, Ctrl-C stops; from a script: also at a key wait)"),
    "until": ("until ADDR", "run until PC reaches ADDR"),
    "break": ("break [ADDR|LABEL [if COND] [count N]] | break load [K] | break pb4",
              "stop before ADDR (optionally when COND holds, from the N-th hit on); on a controller "
              "register load or a PB4 change; with no argument, list breakpoints and watches"),
    "watch": ("watch ADDR[-END] [r|w|rw] [if COND] | watch via REG [r|w|rw]",
              "stop after an instruction that reads/writes that memory or user-VIA register"),
    "delete": ("delete [ID]", "delete breakpoint/watch ID (all without ID)"),
    "disable": ("disable ID", "disable breakpoint/watch ID"),
    "enable": ("enable ID", "enable breakpoint/watch ID"),
    "registers": ("registers [A=v X=v Y=v SP=v PC=v P=v]", "show or set the CPU registers"),
    "mem": ("mem ADDR [COUNT]", "dump memory (no side effects on I/O)"),
    "fill": ("fill ADDR COUNT BYTE [BYTE...]", "fill memory with a byte pattern"),
    "disasm": ("disasm [ADDR] [COUNT]", "disassemble (default: around PC) with ROM labels"),
    "history": ("history [N]", "the last N instructions executed under the debugger (ring buffer)"),
    "trace": ("trace FILE | trace off", "record every instruction with cycles and registers to FILE"),
    "cycles": ("cycles", "emulated cycles since reset and emulated time"),
    "bline": ("bline N [if COND] [count N]", "stop when BASIC line N starts"),
    "bstep": ("bstep", "run to the start of the next BASIC statement"),
    "line": ("line", "the BASIC line being executed (CURLIN, TXTPTR)"),
    "list": ("list [N[-M]]", "list the BASIC program from memory"),
    "vars": ("vars", "BASIC variables and arrays, decoded"),
    "print": ("print EXPR", "evaluate a simple expression of BASIC variables, e.g. print N(K)*2"),
    "via": ("via", "the user VIA: registers, pins, timers, IFR/IER"),
    "legs": ("legs", "the six legs: registers, counters, motors, lengths, PB4"),
    "type": ("type TEXT", "type keys into the AIM keyboard (\\n = RETURN)"),
    "help": ("help [COMMAND]", "this help"),
    "quit": ("quit", "leave the debugger"),
}
LIVE_SLICE = 100_000     # cycles between looks at the terminal during a live continue
ALIASES = {"s": "step", "n": "next", "fin": "finish", "c": "continue", "cont": "continue", "u": "until",
           "b": "break", "w": "watch", "d": "delete", "r": "registers", "reg": "registers", "m": "mem",
           "x": "mem", "f": "fill", "dis": "disasm", "hist": "history", "t": "trace", "cy": "cycles",
           "bl": "bline", "bs": "bstep", "ln": "line", "l": "list", "v": "vars", "p": "print",
           "?": "print", "h": "help", "q": "quit", "k": "type"}


class Console:
    def __init__(self, debugger: Debugger, out=None) -> None:
        self.dbg = debugger
        self.m = debugger.m
        self.out = out or sys.stdout
        self.basic = BasicView(self.m.peek)
        self._shown = len(self.m.transcript)
        self.quit = False
        self.live = False          # interact(): continue runs with the terminal attached

    # -- helpers -------------------------------------------------------------

    def say(self, text: str = "") -> None:
        self.out.write(text + "\n")

    def _addr(self, text: str) -> int:
        return parse_number(text, self.dbg.labels, radix=16) & 0xFFFF

    def _flush_terminal(self) -> None:
        text = self.m.transcript
        if len(text) < self._shown:
            self._shown = 0
        new = text[self._shown:]
        self._shown = len(text)
        if new:
            self.say("".join(c for c in new if c != "\b").rstrip("\n").replace("\n", "\n| ").join(["| ", ""]))

    def _report(self, stop) -> None:
        self._flush_terminal()
        self.say(str(stop))
        if stop.reason in ("step", "break", "watch", "finish", "until", "event", "interrupt"):
            self.say(self.dbg.registers_line() + "   " + self.dbg.disasm.one(self.m.cpu.pc)[1])
        if stop.reason in ("bline", "bstep"):
            self.say(self.basic.current())

    @staticmethod
    def _split_condition(args: list[str]) -> tuple[list[str], str | None, int]:
        cond, count = None, 1
        if "count" in args:
            i = args.index("count")
            count = int(args[i + 1])
            args = args[:i] + args[i + 2:]
        if "if" in args:
            i = args.index("if")
            cond = " ".join(args[i + 1:])
            args = args[:i]
        return args, cond, count

    # -- the loop --------------------------------------------------------------

    def execute(self, line: str) -> None:
        line = line.strip()
        if not line or line.startswith("#"):
            return
        try:
            words = shlex.split(line, posix=True)
        except ValueError:
            words = line.split()
        name, args = words[0].lower(), words[1:]
        name = ALIASES.get(name, name)
        handler = getattr(self, "do_" + name, None)
        if handler is None:
            self.say(f"unknown command {words[0]!r} (help lists the commands)")
            return
        try:
            handler(args)
        except (ExpressionError, ValueError, IndexError, KeyError) as exc:
            self.say(f"error: {exc}")

    def run_script(self, lines, echo: bool = True) -> None:
        for line in lines:
            if self.quit:
                break
            if echo and line.strip() and not line.strip().startswith("#"):
                self.say(f"(aim65) {line.strip()}")
            self.execute(line)

    def interact(self) -> None:
        self.live = True
        try:
            import readline  # noqa: F401 - history and line editing for input()
        except ImportError:
            pass
        while not self.quit:
            try:
                line = input("(aim65) ")
            except EOFError:
                break
            except KeyboardInterrupt:
                self.say("")
                continue
            self.execute(line)

    # -- run control -------------------------------------------------------------

    def do_step(self, args):
        self._report(self.dbg.step(int(args[0]) if args else 1))

    def do_next(self, args):
        self._report(self.dbg.next())

    def do_finish(self, args):
        self._report(self.dbg.finish())

    def do_continue(self, args):
        limit = int(args[0]) if args else None
        if self.live:
            self._report(self._continue_live(limit))
        else:
            self._report(self.dbg.cont(limit))

    def _continue_live(self, max_cycles):
        """continue at a terminal: what the program prints appears as it runs, typed keys go
        to the AIM's keyboard, and a key wait sleeps until the user types; Ctrl-C stops."""
        import os
        import select
        import termios
        import tty

        fd = sys.stdin.fileno()
        saved = termios.tcgetattr(fd)
        tty.setcbreak(fd)                      # keys one by one, no echo; Ctrl-C still a signal
        typist = self.m.typist
        end = None if max_cycles is None else self.m.cycles + max_cycles
        try:
            while True:
                chunk = LIVE_SLICE if end is None else max(1, min(LIVE_SLICE, end - self.m.cycles))
                stop = self.dbg.cont(chunk)
                self._flush_live()
                if stop.reason not in ("limit", "keywait"):
                    return stop
                if end is not None and self.m.cycles >= end:
                    return stop
                wait = None if stop.reason == "keywait" and not typist.queue else 0
                try:
                    while select.select([fd], [], [], wait)[0]:
                        data = os.read(fd, 256)
                        if not data:
                            return stop
                        text = data.decode("latin-1").replace("\r", "\n").replace("\b", "\x7f")
                        self.m.type(text)
                        wait = 0
                except KeyboardInterrupt:
                    return self.dbg._stop("interrupt", "Ctrl-C")
        finally:
            termios.tcsetattr(fd, termios.TCSADRAIN, saved)
            self._shown = len(self.m.transcript)

    def _flush_live(self) -> None:
        text = self.m.transcript
        new = text[self._shown:] if len(text) >= self._shown else text
        self._shown = len(text)
        if new:
            self.out.write(new.replace("\b", "\b \b"))
            self.out.flush()

    def do_until(self, args):
        self._report(self.dbg.until(self._addr(args[0])))

    def do_bstep(self, args):
        self._report(self.dbg.bstep())

    # -- breakpoints -----------------------------------------------------------------

    def do_break(self, args):
        if not args:
            if not self.dbg.points:
                self.say("no breakpoints or watches")
            for p in self.dbg.points.values():
                self.say(p.describe())
            return
        if args[0].lower() == "load":
            bp = self.dbg.break_event("load", int(args[1]) if len(args) > 1 else None)
        elif args[0].lower() == "pb4":
            bp = self.dbg.break_event("pb4")
        else:
            rest, cond, count = self._split_condition(args)
            bp = self.dbg.break_at(self._addr(rest[0]), cond, count)
        self.say(bp.describe())

    def do_bline(self, args):
        rest, cond, count = self._split_condition(args)
        self.say(self.dbg.break_line(int(rest[0]), cond, count).describe())

    def do_watch(self, args):
        if not args:
            return self.do_break([])
        rest, cond, _ = self._split_condition(args)
        if rest[0].lower() == "via":
            w = self.dbg.watch_via(rest[1], rest[2] if len(rest) > 2 else "w")
        else:
            lo_hi = rest[0].split("-") if "-" in rest[0][1:] else [rest[0]]
            lo = self._addr(lo_hi[0])
            hi = self._addr(lo_hi[1]) if len(lo_hi) > 1 else lo
            w = self.dbg.watch(lo, hi, rest[1] if len(rest) > 1 else "w", cond)
        self.say(w.describe())

    def do_delete(self, args):
        self.dbg.delete(int(args[0]) if args else None)
        self.say("deleted" if args else "all deleted")

    def do_disable(self, args):
        self.dbg.enable(int(args[0]), False)
        self.say(self.dbg.points[int(args[0])].describe())

    def do_enable(self, args):
        self.dbg.enable(int(args[0]), True)
        self.say(self.dbg.points[int(args[0])].describe())

    # -- machine state -----------------------------------------------------------------

    def do_registers(self, args):
        cpu = self.m.cpu
        for a in args:
            reg, _, val = a.partition("=")
            reg = reg.upper()
            value = parse_number(val, self.dbg.labels, radix=16)
            if reg == "PC":
                cpu.pc = value & 0xFFFF
            elif reg in ("A", "X", "Y", "P"):
                setattr(cpu, reg.lower(), value & 0xFF)
            elif reg in ("SP", "S"):
                cpu.sp = value & 0xFF
            else:
                raise ValueError(f"unknown register {reg}")
        self.say(self.dbg.registers_line())

    def do_mem(self, args):
        start = self._addr(args[0]) if args else self.m.cpu.pc
        count = int(args[1], 0) if len(args) > 1 else 64
        peek = self.m.peek
        for row in range(start, start + count, 16):
            data = [peek((row + i) & 0xFFFF) for i in range(min(16, start + count - row))]
            text = "".join(chr(b) if 32 <= b < 127 else "." for b in data)
            self.say(f"{row & 0xFFFF:04X}  {' '.join(f'{b:02X}' for b in data):<47}  {text}")

    def do_fill(self, args):
        start, count = self._addr(args[0]), int(args[1], 0)
        pattern = [parse_number(b, radix=16) & 0xFF for b in args[2:]] or [0]
        for i in range(count):
            self.m.poke((start + i) & 0xFFFF, pattern[i % len(pattern)])
        self.say(f"filled ${start:04X}-${(start + count - 1) & 0xFFFF:04X}")

    def do_disasm(self, args):
        count = int(args[1]) if len(args) > 1 else 12
        if args:
            start = self._addr(args[0])
        else:
            start = self.dbg.disasm.back(self.m.cpu.pc, 4)
        for text in self.dbg.disasm.lines(start, count, self.m.peek):
            marker = ">" if int(text[:4], 16) == self.m.cpu.pc else " "
            self.say(marker + text)

    def do_history(self, args):
        for text in self.dbg.history_lines(int(args[0]) if args else 20):
            self.say(text)

    def do_trace(self, args):
        if not args or args[0].lower() == "off":
            self.dbg.trace_to(None)
            self.say("trace off")
        else:
            self.dbg.trace_to(args[0])
            self.say(f"tracing every instruction to {args[0]}")

    def do_cycles(self, args):
        c = self.m.cycles
        self.say(f"{c} cycles = {c / 1e6:.6f} s of emulated time at 1 MHz")

    # -- BASIC ---------------------------------------------------------------------------

    def do_line(self, args):
        self.say(self.basic.current())

    def do_list(self, args):
        first, last = 0, 63999
        if args:
            a, dash, b = args[0].partition("-")
            first = int(a) if a else 0
            last = int(b) if b else (63999 if dash else first)
        for text in self.basic.listing(first, last):
            self.say(text)

    def do_vars(self, args):
        found = False
        for v in self.basic.variables():
            shown = f'"{v.value}"' if v.kind == "string" else v.value
            self.say(f"{v.name:<6} {v.kind:<8} {shown}")
            found = True
        for name, dims, values in self.basic.arrays():
            shown = ", ".join(f'"{x}"' if name.endswith("$") else str(x) for x in values[:24])
            more = " ..." if len(values) > 24 else ""
            self.say(f"{name}({','.join(str(d - 1) for d in dims)})  {shown}{more}")
            found = True
        if not found:
            self.say("no variables")

    def do_print(self, args):
        value = self.basic.evaluate(" ".join(args))
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        self.say(f'"{value}"' if isinstance(value, str) else str(value))

    # -- peripherals -----------------------------------------------------------------------

    def do_via(self, args):
        state = self.m.user_via.state()
        for key, value in state.items():
            if isinstance(value, dict):
                inner = " ".join(f"{k}={v:02X}" if isinstance(v, int) and v < 256 else f"{k}={v}"
                                 for k, v in value.items())
                self.say(f"{key:<10} {inner}")
            elif isinstance(value, int):
                self.say(f"{key:<10} ${value:02X} ({value})" if value < 256 else f"{key:<10} {value}")
            else:
                self.say(f"{key:<10} {value}")

    def do_legs(self, args):
        robot = self.dbg.robot
        if robot is None:
            self.say("no robot attached")
            return
        rep = robot.report()
        self.say(" K  register  counter  motor     length")
        for k in range(6):
            self.say(f" {k}  {rep['registers'][k]:>8}  {rep['counters'][k]:>7}  {rep['motors'][k]:<8}"
                     f"  {rep['lengths_in'][k]:7.3f} in")
        self.say(f"PB4 (movement complete) = {int(bool(rep['movement_complete']))}")

    def do_type(self, args):
        text = " ".join(args).replace("\\n", "\n")
        self.m.type(text)
        self.say(f"typed {len(text)} keys")

    # -- the rest -------------------------------------------------------------------------

    def do_help(self, args):
        if args:
            name = ALIASES.get(args[0].lower(), args[0].lower())
            if name not in HELP:
                self.say(f"unknown command {args[0]!r}")
                return
            usage, text = HELP[name]
            aliases = [a for a, n in ALIASES.items() if n == name]
            self.say(f"{usage}\n    {text}" + (f"\n    aliases: {' '.join(aliases)}" if aliases else ""))
            return
        for name, (usage, text) in HELP.items():
            self.say(f"{usage:<44} {text}" if len(usage) < 44 else f"{usage}\n{'':<44} {text}")
        self.say("VIA registers for watch via: " + " ".join(VIA_REGISTERS))

    def do_quit(self, args):
        self.quit = True


__all__ = ["Console", "Breakpoint", "Watch"]
