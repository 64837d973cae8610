"""What `aim65 basic` and `aim65 monitor` share: build the machine from the options, boot
it, and drive it with the scripted or the interactive front end."""
from __future__ import annotations

import sys
from pathlib import Path

from cli.options import UsageError, build_machine


def read_keys(path: str) -> str:
    try:
        data = sys.stdin.buffer.read() if path == "-" else Path(path).read_bytes()
    except OSError as exc:
        raise UsageError(f"cannot read the keys file {path}: {exc.strerror}") from None
    return data.decode("latin-1")


def read_program(path: str | None) -> str | None:
    """A --load program, checked line by line before anything runs."""
    if not path:
        return None
    try:
        program = Path(path).read_text(encoding="latin-1")
    except OSError as exc:
        raise UsageError(f"cannot read the program {path}: {exc.strerror}") from None
    from basic.loader import LoadError, check_program
    try:
        check_program(program)
    except LoadError as exc:
        raise UsageError(f"--load {path}: {exc}") from None
    return program


def loader_for(program: str | None):
    """What the interactive front ends do once BASIC's dialogue is answered: place the
    --load program (None without one); returns the notice to show."""
    if program is None:
        return None
    from basic.loader import LoadError, load_program

    def load(machine) -> str:
        try:
            return f"program loaded, ends at ${load_program(machine, program):04X}"
        except LoadError as exc:
            return f"--load: {exc}"
    return load


def run_session(args, enter_basic: bool) -> int:
    """Build, boot and drive the machine as the options say; the exit status."""
    from aim65.frontend import scripted
    from cli.options import tty_attached
    if tty_attached(args):
        from cli.tty import run_tty_session       # the teletype is the terminal or a pty
        if args.keys is None and (args.tty_pty or sys.stdin.isatty()):
            return run_tty_session(args, enter_basic)
        return run_tty_session(args, enter_basic, read_keys(args.keys or "-").encode("latin-1"))

    program = read_program(getattr(args, "load", None))
    keys = None
    if args.keys is not None:
        keys = read_keys(args.keys)
    elif not sys.stdin.isatty():
        keys = read_keys("-")
    machine = build_machine(args)
    try:
        if keys is not None:
            load = None
            if program is not None:
                from basic.loader import load_program

                def load(machine):
                    return load_program(machine, program)
            status = scripted.run(machine, keys, enter_basic=enter_basic, max_cycles=args.max_cycles,
                                  load=load, out=sys.stdout.buffer, err=sys.stderr)
        else:
            from cli.frontend import run_interactive
            status = run_interactive(machine, args, enter_basic=enter_basic,
                                     after_dialogue=loader_for(program))
        if args.report:
            from aim65.report import write_report
            write_report(args.report, machine)
    finally:
        machine.close()
    return status
