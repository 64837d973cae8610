"""The debugger's command prompt (a `cmd.Cmd`): the commands, their aliases, help and completion.

Commands read the same from a terminal (history and line editing through
readline, Tab completes commands, labels and VIA registers) and from a
`--commands` file, one per line; `#` starts a comment. Every bad input gives one
line and the prompt comes back.
"""
from __future__ import annotations

import cmd
import sys
import textwrap

from aim65.debugger import memory
from aim65.debugger.engine import CHIPS, Debugger, Stop, register_offset
from aim65.debugger.expressions import DECIMAL_HOW, ExpressionError, format_value, parse_count, parse_value
from aim65.debugger.registers import set_register
from aim65.devices.via6522 import REGISTER_NAMES

PROMPT = "(aim65) "
LIVE_SLICE = 100_000     # cycles between looks at the terminal during a live continue
HELP_COLUMN, HELP_WIDTH = 32, 100
MEM_DEFAULT, DISASM_DEFAULT, HISTORY_DEFAULT = 64, 12, 20

# name: (usage, what it does); the order is the order of `help`
HELP = {
    "step": ("step [N]", "execute N instructions (default 1)"),
    "next": ("next", "step over a JSR: run until it returns to the next instruction"),
    "finish": ("finish", "run until the current subroutine returns (RTS/RTI)"),
    "until": ("until ADDR", "run until PC reaches ADDR"),
    "continue": ("continue [CYCLES]", "run until a breakpoint, watch, catch or the cycle limit; at a "
                 "terminal typed keys go to the AIM and Ctrl-C stops, from a script it also stops "
                 "when the machine waits for a key"),
    "break": ("break [ADDR[-END] [if COND] [count N]]", "stop before the instruction at ADDR (when COND "
              "holds, from the N-th hit on); with no argument, list every breakpoint, watch and catch"),
    "watch": ("watch ADDR[-END] [r|w|rw] [if COND] | watch via|sysvia REG [r|w|rw] [if COND]",
              "stop after an instruction that reads (r) or writes (w, the default) that memory, "
              "or a VIA register in any of its mirrors"),
    "catch": ("catch KIND [if COND]", "stop after a peripheral's event: the robot's load (a controller "
              "register latches; fields leg, value) or pb4 (movement complete changes; field level)"),
    "bline": ("bline LINE [if COND] [count N]", "stop when BASIC line LINE starts"),
    "delete": ("delete [ID]", "delete breakpoint, watch or catch ID (all without ID)"),
    "disable": ("disable ID", "disable breakpoint, watch or catch ID"),
    "enable": ("enable ID", "enable breakpoint, watch or catch ID"),
    "ignore": ("ignore ID N", "let the next N hits of ID pass without stopping"),
    "registers": ("registers [REG=VALUE ...]", "show the CPU registers, or set A X Y SP P PC"),
    "mem": ("mem [ADDR [COUNT]]", "dump COUNT bytes of memory (default 64; I/O read without side effects)"),
    "fill": ("fill ADDR COUNT BYTE [BYTE ...]", "fill COUNT bytes with a byte pattern"),
    "disasm": ("disasm [ADDR [COUNT]]", "disassemble COUNT instructions (default 12, around PC)"),
    "history": ("history [N]", "the last N instructions stepped under the debugger"),
    "trace": ("trace FILE | trace off", "write every instruction with cycles and registers to FILE "
              "(every run then steps)"),
    "cycles": ("cycles", "emulated cycles since power-up, and emulated time"),
    "where": ("where ADDR", "what decodes at ADDR (chip, ROM socket, RAM) and its name"),
    "bstep": ("bstep", "run to the start of the next BASIC statement"),
    "line": ("line", "the BASIC line being executed, the statement at TXTPTR marked"),
    "list": ("list [N[-M]]", "list the BASIC program in memory (lines N to M)"),
    "vars": ("vars", "BASIC's variables and arrays, decoded"),
    "print": ("print EXPR", "the value of an expression: registers, memory, labels, BASIC variables"),
    "via": ("via [sysvia]", "a VIA's registers, pins, timers and flags (default the user VIA)"),
    "legs": ("legs", "the robot's six legs: registers, counters, motors, lengths, PB4"),
    "type": ("type TEXT", "type TEXT on the AIM's keyboard as it is; \\n is RETURN, \\\\ a backslash"),
    "keys": ("keys NOTATION", "type keys in the transcripts' notation: {ESC} {F1} {CTRL-x} ..."),
    "help": ("help [COMMAND]", "this list, or one command"),
    "quit": ("quit", "leave the debugger"),
}
ALIASES = {"s": "step", "n": "next", "fin": "finish", "c": "continue", "cont": "continue", "u": "until",
           "b": "break", "w": "watch", "d": "delete", "r": "registers", "reg": "registers", "m": "mem",
           "x": "mem", "f": "fill", "dis": "disasm", "hist": "history", "t": "trace", "cy": "cycles",
           "bl": "bline", "bs": "bstep", "ln": "line", "l": "list", "v": "vars", "p": "print",
           "h": "help", "q": "quit", "k": "type", "exit": "quit"}
NUMBERS_HELP = [
    "Values (addresses, bytes, register values, numbers in conditions and print) are hex:",
    f"  {DECIMAL_HOW}.",
    "Counts (step N, mem ADDR COUNT, continue CYCLES, count N, ignore ID N), IDs and BASIC",
    "  line numbers are decimal.",
    "Conditions and print: registers A X Y SP PC P, flags P.C P.Z P.I P.D P.B P.V P.N, [ADDR] a byte,",
    "  w[ADDR] a word, labels (OUTPUT, START), BASIC variables (K, N(K), A$; @A when the name",
    "  is also a register or hex), == != < <= > >= && || ! + - * / & | ^ << >>.",
]
STOPS_SHOWING_REGISTERS = ("step", "next", "break", "watch", "finish", "until", "event", "interrupt", "error")


class Console(cmd.Cmd):
    prompt = PROMPT

    def __init__(self, debugger: Debugger, out=None) -> None:
        super().__init__(stdout=out or sys.stdout)
        self.dbg = debugger
        self.m = debugger.m
        self.out = self.stdout
        self.basic = debugger.basic
        self._shown = len(self.m.transcript)
        self.quit = False
        self.live = False          # interact(): continue runs with the terminal attached
        self._line_open = False    # a live continue left the terminal in mid-line
        self.front_end = None      # a live continue's front end (the command line gives the panel)

    # -- helpers -------------------------------------------------------------

    def say(self, text: str = "") -> None:
        self.out.write(text + "\n")

    def _value(self, text: str) -> int:
        return parse_value(text, self.dbg.context(), self.dbg.labels)

    def _addr(self, text: str) -> int:
        value = self._value(text)
        if not 0 <= value <= 0xFFFF:
            raise ValueError(f"{text} is ${value:X}, not an address ($0000-$FFFF)")
        return value

    def _range(self, text: str) -> tuple[int, int]:
        """ADDR or ADDR-END (a dash outside parentheses; `(OUTPUT-1)` is arithmetic)."""
        depth = 0
        for i, ch in enumerate(text):
            depth += {"(": 1, "[": 1, ")": -1, "]": -1}.get(ch, 0)
            if ch == "-" and depth == 0 and 0 < i < len(text) - 1:
                return self._addr(text[:i]), self._addr(text[i + 1:])
        value = self._addr(text)
        return value, value

    def _flush_terminal(self) -> None:
        text = self.m.transcript
        if len(text) < self._shown:
            self._shown = 0
        new = text[self._shown:]
        self._shown = len(text)
        if new:
            self.say("".join(c for c in new if c != "\b").rstrip("\n").replace("\n", "\n| ").join(["| ", ""]))

    def _report(self, stop: Stop) -> None:
        self._flush_terminal()
        self.say(str(stop))
        if stop.reason in STOPS_SHOWING_REGISTERS:
            self.say(self.dbg.registers_line() + "   " + self.dbg.disasm.one(self.m.cpu.pc)[1])
        if stop.reason in ("bline", "bstep"):
            self.say(self.basic.current())

    def _condition(self, args: list[str], what: str) -> tuple[list[str], str | None, int]:
        """Split `... [if COND] [count N]` (count before or after the condition) off the arguments."""
        count = 1
        lowered = [a.lower() for a in args]
        cut = lowered.index("if") if "if" in lowered else len(args)
        if "count" in lowered[:cut]:
            i = lowered.index("count")
            if i + 1 >= cut:
                raise ValueError(f"{what}: count needs a number (count N)")
            count = parse_count(args[i + 1], "count")
            args = args[:i] + args[i + 2:]
        elif len(args) - cut >= 3 and lowered[-2] == "count":
            count = parse_count(args[-1], "count")
            args = args[:-2]
        cond = None
        lowered = [a.lower() for a in args]
        if "if" in lowered:
            i = lowered.index("if")
            cond = " ".join(args[i + 1:])
            if not cond:
                raise ValueError(f"{what}: a condition must follow if")
            args = args[:i]
        return args, cond, count

    def _warn_hex_words(self, point) -> None:
        if point.condition is not None and point.condition.hex_words:
            words = ", ".join(point.condition.hex_words)
            self.say(f"note: {words} read as hex; write @{point.condition.hex_words[0]} for a BASIC variable")

    def _need(self, args: list[str], n: int, usage: str) -> None:
        if len(args) < n:
            raise ValueError(f"usage: {usage}")

    # -- cmd.Cmd's machinery -----------------------------------------------------

    def precmd(self, line: str) -> str:
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            return ""
        word, _, rest = stripped.partition(" ")
        name = ALIASES.get(word.lower(), word.lower())
        return f"{name} {rest}".rstrip()

    def emptyline(self) -> bool:
        return False                  # an empty line does nothing (no repeat)

    def default(self, line: str) -> bool:
        self.say(f"unknown command {line.split()[0]!r} (help lists the commands)")
        return False

    def onecmd(self, line: str) -> bool:
        try:
            return bool(super().onecmd(line))
        except (ExpressionError, ValueError, OverflowError) as exc:
            self.say(f"error: {exc}")
        except OSError as exc:
            self.say(f"error: {exc.strerror or exc}")
        except Exception as exc:       # noqa: BLE001 - a command never ends the session with a traceback
            self.say(f"error: {type(exc).__name__}: {exc}")
        return False

    def execute(self, line: str) -> None:
        """Run one command line (as typed or read from a script)."""
        if self.onecmd(self.precmd(line)):
            self.quit = True

    def run_script(self, lines, echo: bool = True) -> None:
        for line in lines:
            if self.quit:
                break
            text = line.strip()
            if echo and text and not text.startswith("#"):
                self.say(f"{PROMPT}{text}")
            self.execute(line)

    def interact(self) -> None:
        self.live = True
        while not self.quit:
            try:
                self.cmdloop()
            except KeyboardInterrupt:
                self.say("")
                continue
            break

    def postcmd(self, stop: bool, line: str) -> bool:
        return stop or self.quit

    def completenames(self, text, *ignored):
        names = [n for n in HELP if n.startswith(text.lower())]
        return names + [a for a in ALIASES if a.startswith(text.lower()) and a not in names]

    def completedefault(self, text, line, begidx, endidx):
        words = line.split()
        if len(words) >= 2 and words[0] in ("watch", "w") and words[1].lower() in CHIPS:
            return [r for r in REGISTER_NAMES if r.startswith(text.upper())]
        upper = text.upper()
        return sorted(name for name in self.dbg.labels if name.startswith(upper))

    def complete_help(self, text, *ignored):
        return self.completenames(text)

    # -- run control -------------------------------------------------------------

    def do_step(self, arg: str) -> None:
        args = arg.split()
        n = parse_count(args[0], "step") if args else 1
        self._report(self.dbg.step(n))

    def do_next(self, arg: str) -> None:
        self._report(self.dbg.next())

    def do_finish(self, arg: str) -> None:
        self._report(self.dbg.finish())

    def do_until(self, arg: str) -> None:
        args = arg.split()
        if not args:
            raise ValueError("until needs an address: until ADDR (e.g. until E97A or until OUTPUT)")
        self._report(self.dbg.until(self._addr(args[0])))

    def do_continue(self, arg: str) -> None:
        args = arg.split()
        limit = parse_count(args[0], "the cycle limit") if args else None
        if self.live:
            self._line_open = False
            stop = self._continue_live(limit)
            if self._line_open:
                self.say()                     # the report starts on a line of its own
            self._report(stop)
        else:
            self._report(self.dbg.cont(limit))

    def _continue_live(self, max_cycles):
        """continue at a terminal: what the program prints appears as it runs, typed keys go
        to the AIM's keyboard, and a key wait sleeps until the user types; Ctrl-C stops.
        With a front end given (`front_end(console, max_cycles) -> stop`: the panel), it runs
        the machine instead."""
        if self.front_end is not None:
            stop = self.front_end(self, max_cycles)
            self._shown = len(self.m.transcript)
            return stop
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
            self._line_open = not new.endswith("\n")

    def do_bstep(self, arg: str) -> None:
        self._report(self.dbg.bstep())

    # -- breakpoints, watches, catches ---------------------------------------------------

    def _list_points(self) -> None:
        if not len(self.dbg.points):
            self.say("no breakpoints, watches or catches")
        for point in self.dbg.points:
            self.say(point.describe())

    def do_break(self, arg: str) -> None:
        args = arg.split()
        if not args:
            return self._list_points()
        rest, cond, count = self._condition(args, "break")
        if len(rest) != 1:
            raise ValueError("usage: " + HELP["break"][0])
        lo, hi = self._range(rest[0])
        point = self.dbg.break_at(lo, cond, count, end=hi)
        self.say(point.describe())
        self._warn_hex_words(point)

    def do_watch(self, arg: str) -> None:
        args = arg.split()
        if not args:
            return self._list_points()
        rest, cond, _ = self._condition(args, "watch")
        if rest and rest[0].lower() in CHIPS:
            self._need(rest, 2, "watch via|sysvia REG [r|w|rw]")
            point = self.dbg.watch_register(rest[0], rest[1], rest[2] if len(rest) > 2 else "w", cond)
        else:
            self._need(rest, 1, HELP["watch"][0])
            lo, hi = self._range(rest[0])
            point = self.dbg.watch(lo, hi, rest[1] if len(rest) > 1 else "w", cond)
        self.say(point.describe())
        self._warn_hex_words(point)

    def do_catch(self, arg: str) -> None:
        args = arg.split()
        if not args:
            return self._list_points()
        rest, cond, _ = self._condition(args, "catch")
        if len(rest) != 1:
            raise ValueError("usage: " + HELP["catch"][0])
        self.say(self.dbg.catch(rest[0], cond).describe())

    def do_bline(self, arg: str) -> None:
        rest, cond, count = self._condition(arg.split(), "bline")
        if len(rest) != 1:
            raise ValueError("usage: " + HELP["bline"][0])
        point = self.dbg.break_line(parse_count(rest[0], "a BASIC line number", minimum=0), cond, count)
        self.say(point.describe())
        self._warn_hex_words(point)

    def _ident(self, args: list[str], usage: str) -> int:
        if not args:
            raise ValueError(f"usage: {usage}")
        return parse_count(args[0], "the ID")

    def do_delete(self, arg: str) -> None:
        args = arg.split()
        if args:
            self.dbg.delete(self._ident(args, "delete [ID]"))
            self.say(f"deleted #{args[0]}")
        else:
            self.dbg.delete()
            self.say("deleted every breakpoint, watch and catch")

    def do_disable(self, arg: str) -> None:
        self.say(self.dbg.enable(self._ident(arg.split(), "disable ID"), False).describe())

    def do_enable(self, arg: str) -> None:
        self.say(self.dbg.enable(self._ident(arg.split(), "enable ID"), True).describe())

    def do_ignore(self, arg: str) -> None:
        args = arg.split()
        self._need(args, 2, "ignore ID N")
        self.say(self.dbg.set_ignore(self._ident(args, "ignore ID N"),
                                     parse_count(args[1], "the number of hits", minimum=0)).describe())

    # -- machine state -----------------------------------------------------------------

    def do_registers(self, arg: str) -> None:
        changes = []
        for item in arg.split():
            reg, eq, val = item.partition("=")
            if not eq or not reg or not val:
                raise ValueError(f"registers: write REG=VALUE, not {item!r}")
            changes.append((reg, self._value(val)))
        for reg, value in changes:
            set_register(self.m.cpu, reg, value)
        self.say(self.dbg.registers_line())

    def do_mem(self, arg: str) -> None:
        args = arg.split()
        start = self._addr(args[0]) if args else self.m.cpu.pc
        count = parse_count(args[1], "the byte count") if len(args) > 1 else MEM_DEFAULT
        for text in memory.dump(self.m.peek, start, count):
            self.say(text)

    def do_fill(self, arg: str) -> None:
        args = arg.split()
        self._need(args, 3, HELP["fill"][0])
        start, count = self._addr(args[0]), parse_count(args[1], "the byte count")
        pattern = [self._value(b) for b in args[2:]]
        bad = [b for b in pattern if not 0 <= b <= 0xFF]
        if bad:
            raise ValueError(f"${bad[0]:X} is not a byte")
        memory.fill(self.m.poke, start, count, pattern)
        self.say(f"filled ${start:04X}-${(start + count - 1) & 0xFFFF:04X}")

    def do_disasm(self, arg: str) -> None:
        args = arg.split()
        count = parse_count(args[1], "the instruction count") if len(args) > 1 else DISASM_DEFAULT
        start = self._addr(args[0]) if args else self.dbg.disasm.back(self.m.cpu.pc, 4)
        for text in self.dbg.disasm.lines(start, count, self.m.peek):
            marker = ">" if int(text[:4], 16) == self.m.cpu.pc else " "
            self.say(marker + text)

    def do_history(self, arg: str) -> None:
        args = arg.split()
        lines = self.dbg.history_lines(parse_count(args[0], "the count") if args else HISTORY_DEFAULT)
        if not lines:
            self.say("no instructions stepped yet")
        for text in lines:
            self.say(text)

    def do_trace(self, arg: str) -> None:
        path = arg.strip()
        if not path:
            raise ValueError("usage: " + HELP["trace"][0])
        if path.lower() == "off":
            self.dbg.trace_to(None)
            self.say("trace off")
        else:
            self.dbg.trace_to(path)
            self.say(f"tracing every instruction to {path}")

    def do_cycles(self, arg: str) -> None:
        c = self.m.cycles
        self.say(f"{c} cycles = {c / 1e6:.6f} s of emulated time at 1 MHz")

    def do_where(self, arg: str) -> None:
        args = arg.split()
        self._need(args, 1, "where ADDR")
        addr = self._addr(args[0])
        region = memory.region_name(self.m, addr)
        name = self.dbg.disasm.name_of(addr)
        if region in CHIPS.values():
            start, _end, mask = memory.chip_range(region)
            name = REGISTER_NAMES[(addr - start) & mask]
        self.say(f"${addr:04X} {region}" + (f" {name}" if name else ""))

    # -- BASIC ---------------------------------------------------------------------------

    def do_line(self, arg: str) -> None:
        self.say(self.basic.current())

    def do_list(self, arg: str) -> None:
        first, last = 0, 63999
        if arg.strip():
            a, dash, b = arg.strip().partition("-")
            first = parse_count(a, "a line number", minimum=0) if a else 0
            last = parse_count(b, "a line number", minimum=0) if b else (63999 if dash else first)
        lines = self.basic.listing(first, last)
        if not lines:
            self.say("no BASIC lines there")
        for text in lines:
            self.say(text)

    def do_vars(self, arg: str) -> None:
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

    def do_print(self, arg: str) -> None:
        if not arg.strip():
            raise ValueError("usage: print EXPR")
        expression = self.dbg.expression(arg)
        self.say(format_value(expression.evaluate(self.dbg.context())))

    # -- peripherals -----------------------------------------------------------------------

    def do_via(self, arg: str) -> None:
        which = arg.strip().lower() or "via"
        if which not in CHIPS:
            raise ValueError(f"unknown VIA {arg.strip()!r}: via (the user VIA) or sysvia")
        chip = self.m.user_via if CHIPS[which] == "user_via" else self.m.system_via
        for key, value in chip.state().items():
            if isinstance(value, bool):
                self.say(f"{key:<10} {int(value)}")
            elif isinstance(value, int) and key != "cycle":
                self.say(f"{key:<10} ${value:02X}" if value < 0x100 else f"{key:<10} ${value:04X}")
            else:
                self.say(f"{key:<10} {value}")

    def do_legs(self, arg: str) -> None:
        robot = self.dbg.robot
        if robot is None:
            self.say("no robot attached")
            return
        rep = robot.report()
        self.say(" K  register  counter  motor     length")
        for k in range(len(rep["registers"])):
            self.say(f" {k}  {rep['registers'][k]:>8}  {rep['counters'][k]:>7}  {rep['motors'][k]:<8}"
                     f"  {rep['lengths_in'][k]:7.3f} in")
        self.say(f"PB4 (movement complete) = {int(bool(rep['movement_complete']))}")

    def do_type(self, arg: str) -> None:
        text = typed_text(arg)
        if not text:
            raise ValueError("usage: " + HELP["type"][0])
        self.m.type(text)
        self.say(f"typed {len(text)} keys")

    def do_keys(self, arg: str) -> None:
        if not arg.strip():
            raise ValueError("usage: " + HELP["keys"][0])
        before = len(self.m.typist.queue)
        self.m.type_keys(arg.strip())
        self.say(f"typed {len(self.m.typist.queue) - before} keys")

    # -- the rest -------------------------------------------------------------------------

    def do_help(self, arg: str) -> None:
        topic = arg.strip().lower()
        if topic:
            name = ALIASES.get(topic, topic)
            if name not in HELP:
                raise ValueError(f"no command {arg.strip()!r} (help lists the commands)")
            usage, text = HELP[name]
            aliases = sorted(a for a, n in ALIASES.items() if n == name)
            self.say(f"{usage}\n    {text}" + (f"\n    aliases: {' '.join(aliases)}" if aliases else ""))
            return
        for usage, text in HELP.values():
            lines = textwrap.wrap(text, HELP_WIDTH - HELP_COLUMN)
            if len(usage) > HELP_COLUMN - 2:
                self.say(usage)
                usage = ""
            self.say(f"{usage:<{HELP_COLUMN}}{lines[0]}")
            for more in lines[1:]:
                self.say(" " * HELP_COLUMN + more)
        self.say("")
        for text in NUMBERS_HELP:
            self.say(text)
        self.say("VIA registers: " + " ".join(REGISTER_NAMES))

    def do_quit(self, arg: str) -> bool:
        self.quit = True
        return True

    do_eof = do_quit             # Ctrl-D at the prompt (cmd.Cmd sends "EOF", precmd lowers it)


def typed_text(arg: str) -> str:
    """The keys of `type`: the text as written, or inside one pair of quotes; \\n = RETURN, \\\\ = \\."""
    text = arg.strip()
    if len(text) >= 2 and text[0] == text[-1] and text[0] in "\"'":
        text = text[1:-1]
    out, i = [], 0
    while i < len(text):
        ch = text[i]
        if ch == "\\" and i + 1 < len(text) and text[i + 1] in "n\\":
            out.append("\n" if text[i + 1] == "n" else "\\")
            i += 2
            continue
        out.append(ch)
        i += 1
    return "".join(out)


__all__ = ["Console", "HELP", "ALIASES", "typed_text", "register_offset"]
