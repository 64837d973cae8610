"""`aim65 debug`: the machine stopped at reset (or at BASIC's cold start), under the debugger."""
from __future__ import annotations

import sys
from pathlib import Path

from cli.options import UsageError, add_machine_arguments, build_machine
from cli.session import read_keys, read_program


def register(subparsers) -> None:
    p = subparsers.add_parser("debug", help="step through 6502 code and BASIC lines",
                              description="The machine stopped at reset under the debugger "
                                          "(at BASIC's cold start with --basic). Type 'help'.")
    add_machine_arguments(p)
    p.add_argument("--basic", action="store_true",
                   help="boot the monitor, then stop at BASIC's cold start ($B000)")
    p.add_argument("--load", metavar="PROG.bas",
                   help="with --basic: answer the cold start dialogue from --keys, then place PROG in memory")
    p.add_argument("--commands", metavar="FILE", help="run debugger commands from FILE, then stop")
    p.set_defaults(run=run)


def run(args) -> int:
    from aim65.debugger import Debugger
    from aim65.debugger.console import Console
    from basic.debugview import BasicView
    from aim65.frontend import scripted

    commands = None
    if args.commands:
        try:
            commands = Path(args.commands).read_text().splitlines()
        except OSError as exc:
            raise UsageError(f"cannot read the command file {args.commands}: {exc.strerror}") from None
    if args.max_cycles is not None:
        # --max-cycles counts from power-up wherever it is taken; the debugger's runs have
        # their own limits, counted from where they start
        raise UsageError("aim65 debug takes no --max-cycles: give the limit to the run "
                         "(continue N: N cycles from now)")
    if args.load and not args.basic:
        raise UsageError("--load needs --basic")
    program = read_program(args.load)
    keys = read_keys(args.keys) if args.keys is not None else ""
    machine = build_machine(args)
    try:
        if args.basic:
            if program is None:
                scripted.boot(machine, enter_basic=True)
            else:
                from basic.session import boot_basic
                dialogue, keys = scripted.split_dialogue(keys or "\n\n")
                boot_basic(machine, tuple(dialogue.split("\n")[:2]), program)
        if keys:
            machine.type(keys)
        console = Console(Debugger(machine, basic=BasicView(machine.peek)))
        console.say(f"aim65 debugger: {console.dbg.registers_line()}   "
                    f"{console.dbg.disasm.one(machine.cpu.pc)[1]}   (help lists the commands)")
        console._shown = len(machine.transcript)
        if commands is not None:
            console.run_script(commands)
        elif sys.stdin.isatty():
            from cli.frontend import debugger_front_end
            console.front_end = debugger_front_end(args)
            console.interact()
        else:
            console.run_script(sys.stdin.read().splitlines())
        console.dbg.trace_to(None)
        if args.report:
            from aim65.report import write_report
            write_report(args.report, machine)
    finally:
        machine.close()
    return 0
