"""What `aim65 basic` and `aim65 monitor` share: the machine options, building the
machine from them, booting it, and choosing the scripted or interactive front end.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from aim65.machine import BASIC_SIZE, Machine
from aim65.rombuild import RomBuildError


class UsageError(Exception):
    """Bad input from the command line: one line on stderr, exit status 2."""


def _ram_kib(text: str) -> int:
    try:
        value = int(text, 0)
    except ValueError:
        raise argparse.ArgumentTypeError(f"RAM size must be a number of KiB, not {text!r}") from None
    if not 1 <= value <= 40:
        raise argparse.ArgumentTypeError(f"RAM size must be 1..40 KiB, not {value}")
    return value


def _cycles(text: str) -> int:
    try:
        value = int(float(text)) if "e" in text.lower() else int(text, 0)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a cycle count: {text!r}") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"the cycle count must be positive, not {value}")
    return value


def add_machine_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--ram", type=_ram_kib, default=4, metavar="KIB",
                        help="RAM from $0000, in KiB (1..40, default 4)")
    parser.add_argument("--basic-rom", metavar="FILE",
                        help="a BASIC ROM image of 8 KiB for $B000-$CFFF (default: ours)")
    parser.add_argument("--keys", metavar="FILE",
                        help="type the keys in FILE ('-' = stdin), print the terminal stream, "
                             "and exit when the machine waits for a key with none left")
    parser.add_argument("--max-cycles", type=_cycles, metavar="N",
                        help="stop after N emulated cycles (exit status 1)")
    parser.add_argument("--report", metavar="FILE.json", help="write the machine's end state as JSON")
    parser.add_argument("--printer", metavar="FILE",
                        help="write the printer's paper tape to FILE as it is printed")
    parser.add_argument("--tape", metavar="DIR", default=".", help="folder of NAME.tap tape files")
    try:
        from peripherals import robot
    except ImportError:            # the robot boards are optional while they are being written
        return
    robot.add_arguments(parser)


def read_basic_rom(path: str | None) -> bytes | None:
    if path is None:
        return None
    try:
        image = Path(path).read_bytes()
    except OSError as exc:
        raise UsageError(f"cannot read the BASIC ROM {path}: {exc.strerror}") from None
    if len(image) != BASIC_SIZE:
        raise UsageError(f"the BASIC ROM {path} is {len(image)} bytes; an 8 KiB image (8192 bytes) is needed")
    return image


def build_machine(args) -> tuple[Machine, object]:
    """The machine the options describe, and its robot (or None)."""
    basic = read_basic_rom(args.basic_rom)
    tape = Path(args.tape)
    if not tape.is_dir():
        raise UsageError(f"--tape {args.tape}: no such folder")
    try:
        machine = Machine(ram_kib=args.ram, basic_rom=basic, printer_path=args.printer, tape_dir=tape)
    except OSError as exc:
        raise UsageError(f"--printer {args.printer}: {exc.strerror}") from None
    except RomBuildError as exc:
        raise SystemExit(f"aim65: cannot build a ROM: {str(exc).splitlines()[0]}") from None
    robot = None
    if hasattr(args, "no_robot"):
        from peripherals import robot as robot_module
        robot = robot_module.from_args(args, machine)
    return machine, robot


def read_keys(path: str) -> str:
    try:
        data = sys.stdin.buffer.read() if path == "-" else Path(path).read_bytes()
    except OSError as exc:
        raise UsageError(f"cannot read the keys file {path}: {exc.strerror}") from None
    return data.decode("latin-1")


def run_session(args, enter_basic: bool) -> int:
    """Build, boot and drive the machine as the options say; the exit status."""
    from aim65.frontend import scripted

    program = None
    if getattr(args, "load", None):
        try:
            program = Path(args.load).read_text(encoding="latin-1")
        except OSError as exc:
            raise UsageError(f"cannot read the program {args.load}: {exc.strerror}") from None
        from aim65.loader import LoadError, check_program
        try:
            check_program(program)
        except LoadError as exc:
            raise UsageError(f"--load {args.load}: {exc}") from None
    keys = None
    if args.keys is not None:
        keys = read_keys(args.keys)
    elif not sys.stdin.isatty():
        keys = read_keys("-")
    machine, robot = build_machine(args)
    try:
        if keys is not None:
            status = scripted.run(machine, keys, enter_basic=enter_basic, max_cycles=args.max_cycles,
                                  program=program, out=sys.stdout.buffer, err=sys.stderr)
        else:
            from aim65.frontend import terminal
            status = terminal.run(machine, robot, enter_basic=enter_basic, max_cycles=args.max_cycles,
                                  program=program)
        if args.report:
            from aim65.report import write_report
            write_report(args.report, machine, robot)
    finally:
        machine.close()
    return status
