"""`aim65 debug`: the machine stopped at reset (or at BASIC's cold start), under the debugger."""
from __future__ import annotations

import sys
from pathlib import Path

from cli.options import UsageError, add_machine_arguments, build_machine
from cli.session import read_keys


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
    from aim65.frontend import scripted

    commands = None
    if args.commands:
        try:
            commands = Path(args.commands).read_text().splitlines()
        except OSError as exc:
            raise UsageError(f"cannot read the command file {args.commands}: {exc.strerror}") from None
    program = None
    if args.load:
        if not args.basic:
            raise UsageError("--load needs --basic")
        try:
            program = Path(args.load).read_text(encoding="latin-1")
        except OSError as exc:
            raise UsageError(f"cannot read the program {args.load}: {exc.strerror}") from None
    keys = read_keys(args.keys) if args.keys is not None else ""
    machine = build_machine(args)
    try:
        if args.basic:
            scripted.boot(machine, enter_basic=True)
            if program is not None:
                from basic.loader import load_program
                dialogue, keys = scripted.split_dialogue(keys or "\n\n")
                machine.type(dialogue)
                machine.run(5_000_000)
                load_program(machine, program)
        if keys:
            machine.type(keys)
        console = Console(Debugger(machine))
        console.say(f"aim65 debugger: {console.dbg.registers_line()}   "
                    f"{console.dbg.disasm.one(machine.cpu.pc)[1]}   (help lists the commands)")
        if commands is not None:
            console.run_script(commands)
        elif sys.stdin.isatty():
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
