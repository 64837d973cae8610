"""The machine's command-line options, and the one place where they become a MachineConfig.

Every check of user input happens here, before anything runs: a bad number, a
ROM file that cannot be read or has the wrong size, overlapping ROMs, an output
file that cannot be written. Each gives one line (UsageError, exit status 2).
"""
from __future__ import annotations

import argparse
import os
from pathlib import Path

from aim65.config import (BAUD_RANGE, ENGINES, MAX_RAM_KIB, ConfigError, MachineConfig, TapeFile,
                          socket_address)
from peripherals.kinematics import PoseError, leg_lengths, parse_pose
from peripherals.leg import MAX_LENGTH_IN, MIN_LENGTH_IN
from peripherals.robot import CLOCK_HZ, DEFAULT_LENGTH_IN, DEFAULT_PPS, LEGS, RobotOptions, cycles_per_turn

BASIC_SIZE = 0x2000
MONITOR_SIZE = 0x2000


class UsageError(Exception):
    """Bad input from the command line: one line on stderr, exit status 2."""


# -- value parsers (argparse types) --------------------------------------------

def ram_kib(text: str) -> int:
    try:
        value = int(text, 0)
    except ValueError:
        raise argparse.ArgumentTypeError(f"RAM size must be a number of KiB, not {text!r}") from None
    if not 1 <= value <= MAX_RAM_KIB:
        raise argparse.ArgumentTypeError(f"RAM size must be 1..{MAX_RAM_KIB} KiB, not {value}")
    return value


def cycles(text: str) -> int:
    try:
        value = int(float(text)) if "e" in text.lower() else int(text, 0)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a cycle count: {text!r}") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"the cycle count must be positive, not {value}")
    return value


def rom_option(text: str) -> tuple[str, str]:
    """SOCKET=FILE or ADDRESS=FILE."""
    where, sep, path = text.partition("=")
    if not sep or not where or not path:
        raise argparse.ArgumentTypeError(f"--rom needs SOCKET=FILE (e.g. Z24=assembler.bin), not {text!r}")
    try:
        socket_address(where)
    except ConfigError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return where, path


def _six(text: str, convert, what: str) -> list | None:
    if text == "auto":
        return None
    parts = [p for p in text.split(",") if p.strip()]
    try:
        values = [convert(p) for p in parts]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{what}: not a number in {text!r}") from None
    if len(values) == 1:
        values *= LEGS
    if len(values) != LEGS:
        raise argparse.ArgumentTypeError(f"{what}: give 1 or {LEGS} values, got {len(values)}")
    return values


def leg_lengths_option(text: str):
    if text.lower().startswith("pose="):
        # the legs of a pose (Table III-1 geometry), e.g. pose=0,0,20,0,0,0
        try:
            pose = parse_pose(text[5:])
        except PoseError as exc:
            raise argparse.ArgumentTypeError(f"--legs-init: {exc}") from None
        text = ",".join(repr(float(x)) for x in leg_lengths(pose))
    values = _six(text, float, "--legs-init")
    if values is None:
        raise argparse.ArgumentTypeError("--legs-init: give 1 or 6 lengths in inches")
    for v in values:
        if not MIN_LENGTH_IN <= v <= MAX_LENGTH_IN:
            raise argparse.ArgumentTypeError(f"--legs-init: {v} outside {MIN_LENGTH_IN}..{MAX_LENGTH_IN} in")
    return values


def counts_option(text: str):
    values = _six(text, int, "count")
    if values is not None and any(not 0 <= v <= 0xFFFF for v in values):
        raise argparse.ArgumentTypeError("counter/register values must be 0..65535")
    return values


def pps_option(text: str) -> float:
    try:
        value = float(text)
        cycles_per_turn(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--pps: need a positive number, got {text!r}") from None
    if value > CLOCK_HZ:
        raise argparse.ArgumentTypeError(f"--pps: at most {CLOCK_HZ} (one screw turn per cycle)")
    return value


def tape_option(text: str) -> tuple[str | None, str]:
    """[play:|record:]FILE.wav: the button, or None to choose by whether the file exists."""
    button, sep, path = text.partition(":")
    if sep and button in ("play", "record") and path:
        return button, path
    return None, text


def baud_option(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--baud: a rate such as 300 or 9600, not {text!r}") from None
    if not BAUD_RANGE[0] <= value <= BAUD_RANGE[1]:
        raise argparse.ArgumentTypeError(f"--baud: {BAUD_RANGE[0]}..{BAUD_RANGE[1]}, not {text}")
    return value


def tape_rate_option(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if not 8000 <= value <= 192_000:
        raise argparse.ArgumentTypeError(f"--tape-rate: a sample rate in Hz (8000..192000), not {text!r}")
    return value


# -- the options ---------------------------------------------------------------

def add_machine_arguments(parser: argparse.ArgumentParser, robot: bool = True) -> None:
    parser.add_argument("--ram", type=ram_kib, default=4, metavar="KIB",
                        help=f"RAM from $0000, in KiB (1..{MAX_RAM_KIB}, default 4)")
    parser.add_argument("--basic-rom", metavar="FILE",
                        help="an 8 KiB BASIC image for Z26+Z25 ($B000-$CFFF) (default: ours)")
    parser.add_argument("--monitor-rom", metavar="FILE[,FILE]",
                        help="a monitor image: 8 KiB for $E000-$FFFF, or the two 4 KiB chips Z23,Z22 "
                             "(default: ours)")
    parser.add_argument("--rom", type=rom_option, action="append", default=[], metavar="SOCKET=FILE",
                        help="an image in socket Z24 ($D000), Z25 ($C000), Z26 ($B000), or at an address "
                             "of the expansion space ($4000=FILE); repeatable")
    parser.add_argument("--keys", metavar="FILE",
                        help="type the keys in FILE ('-' = stdin), print what the machine showed, "
                             "and exit when it waits for a key with none left")
    parser.add_argument("--max-cycles", type=cycles, metavar="N",
                        help="stop after N emulated cycles counted from power-up, with a notice "
                             "(exit status 1)")
    parser.add_argument("--report", metavar="FILE.json", help="write the machine's end state as JSON")
    parser.add_argument("--printer", metavar="FILE",
                        help="write the printer's paper tape to FILE as it is printed")
    parser.add_argument("--printer-png", metavar="FILE.png",
                        help="at the end, draw the printer's 20-column thermal tape as printed (its dots)")
    parser.add_argument("--step", action="store_true", help="the RUN/STEP switch on STEP at power-up")
    group = parser.add_argument_group("cassettes and teletype")
    for unit in (1, 2):
        group.add_argument(f"--tape{unit}", type=tape_option, metavar="[play:|record:]FILE.wav",
                           help=f"a WAV file in cassette unit {unit}: play: plays it, record: records "
                                "on it (overwriting it); without a prefix an existing file is played, "
                                "a new one recorded (default: the ideal deck, in memory)")
    group.add_argument("--tape-rate", type=tape_rate_option, default=44_100, metavar="HZ",
                       help="sample rate of recorded WAV files (default 44100)")
    group.add_argument("--tape-bits", type=int, choices=(8, 16), default=16,
                       help="sample size of recorded WAV files (default 16)")
    group.add_argument("--tty", action="store_true",
                       help="the KB/TTY switch on TTY: this terminal is the AIM's teletype")
    group.add_argument("--tty-pty", action="store_true",
                       help="the KB/TTY switch on TTY, the teletype on a new pseudo-terminal (its name "
                            "is printed) for another program to open")
    group.add_argument("--baud", type=baud_option, default=9600, metavar="RATE",
                       help="the teletype's rate, 110..9600 (default 9600): the monitor measures it "
                            "from the RETURN the teletype sends at power-up")
    group.add_argument("--baud-set", action="store_true",
                       help="after the monitor's measurement, store RATE's count in CNTH30/CNTL30 as "
                            "the measurement gives it without its quirk (as a user may; for 300 baud "
                            "with --baud-strict, where the genuine measurement comes out 256 us long)")
    group.add_argument("--baud-strict", action="store_true",
                       help="the teletype sends and receives at exactly RATE, as a fixed-rate terminal: "
                            "the genuine routines' limits show (default: after the measurement it "
                            "sends at the rate the AIM reads at and follows the rate the AIM sends at)")
    group.add_argument("--tty-fast", action="store_true",
                       help="run as fast as the host can instead of at the AIM's real speed")
    parser.add_argument("--no-printer", action="store_true",
                        help="the printer switched off (the monitor then says PRINTER DOWN)")
    parser.add_argument("--engine", choices=ENGINES, default="translate",
                        help="translate: run unchanging code as translated Python (default); "
                             "step: py65 one instruction at a time (the same machine, slower)")
    from cli.frontend import add_frontend_arguments
    add_frontend_arguments(parser)
    if robot:
        add_robot_arguments(parser)


def add_robot_arguments(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("robot (six controller boards on the user VIA)")
    group.add_argument("--no-robot", action="store_true", help="leave the user VIA's pins unconnected")
    group.add_argument("--pps", type=pps_option, default=DEFAULT_PPS, metavar="TURNS",
                       help=f"motor speed, screw turns (encoder pulses) per second (default {DEFAULT_PPS:g})")
    group.add_argument("--legs-init", type=leg_lengths_option, default=[DEFAULT_LENGTH_IN] * LEGS,
                       metavar="L[,L...]|pose=X0,..,G",
                       help=f"power-up leg lengths in inches, 1 or 6 values, or the legs of a pose "
                            f"(default {DEFAULT_LENGTH_IN})")
    group.add_argument("--counters-init", type=counts_option, default=None, metavar="auto|N[,N...]",
                       help="power-up counters (default auto: 32 x L - 496 of each leg)")
    group.add_argument("--registers-init", type=counts_option, default=None, metavar="auto|N[,N...]",
                       help="power-up registers (default auto: equal to the counters, nothing moves)")
    group.add_argument("--trace-io", metavar="FILE", default=None,
                       help="log every user-VIA write, register load and leg start/stop with cycle times")


# -- files ---------------------------------------------------------------------

def read_image(path: str, what: str) -> bytes:
    try:
        return Path(path).read_bytes()
    except OSError as exc:
        raise UsageError(f"cannot read the {what} {path}: {exc.strerror}") from None


def check_output_path(path: str | None, option: str) -> None:
    """An output file must be creatable: its folder exists and is writable."""
    if path is None:
        return
    folder = Path(path).resolve().parent
    if not folder.is_dir():
        raise UsageError(f"{option} {path}: the folder {folder.name or folder} does not exist")
    if Path(path).is_dir():
        raise UsageError(f"{option} {path}: is a folder, not a file")
    if not os.access(folder, os.W_OK):
        raise UsageError(f"{option} {path}: cannot write in that folder")


def tape_files(args) -> tuple[TapeFile, ...]:
    """The --tape1/--tape2 files, each checked: a file to play must be a WAV we can read, a file
    to record must be creatable."""
    from aim65.devices.tape_audio import WavError, read_wav
    out = []
    for unit in (1, 2):
        option = getattr(args, f"tape{unit}", None)
        if option is None:
            continue
        button, path = option
        if button is None:
            button = "play" if Path(path).exists() else "record"
        if button == "play":
            if not Path(path).is_file():
                raise UsageError(f"--tape{unit} {path}: no such file to play")
            try:
                read_wav(path)
            except WavError as exc:
                raise UsageError(f"--tape{unit} {path}: {exc}") from None
        else:
            check_output_path(path, f"--tape{unit}")
        out.append(TapeFile(unit, path, button))
    return tuple(out)


def tty_attached(args) -> bool:
    return bool(getattr(args, "tty", False) or getattr(args, "tty_pty", False))


def machine_config(args, with_robot: bool = True) -> MachineConfig:
    """The MachineConfig the options describe (every ROM and tape file read and checked)."""
    tty = tty_attached(args)
    config = MachineConfig(ram_kib=args.ram, step=getattr(args, "step", False), tty=tty,
                           printer=not getattr(args, "no_printer", False),
                           engine=getattr(args, "engine", "translate"), tapes=tape_files(args),
                           tape_rate=getattr(args, "tape_rate", 44_100),
                           tape_bits=getattr(args, "tape_bits", 16),
                           teletype_baud=getattr(args, "baud", 9600) if tty else None)
    if getattr(args, "monitor_rom", None):
        paths = args.monitor_rom.split(",")
        if len(paths) == 1:
            image = read_image(paths[0], "monitor ROM")
            if len(image) != MONITOR_SIZE:
                raise UsageError(f"the monitor ROM {paths[0]} is {len(image)} bytes; an 8 KiB image "
                                 "(8192 bytes) for $E000-$FFFF is needed, or two 4 KiB files Z23,Z22")
            config = config.with_rom("Z23+Z22", image, "monitor ROM")
        elif len(paths) == 2:
            for socket, path in zip(("Z23", "Z22"), paths):
                image = read_image(path, "monitor ROM")
                if len(image) != 0x1000:
                    raise UsageError(f"the monitor ROM chip {path} is {len(image)} bytes; "
                                     f"{socket} takes 4 KiB (4096 bytes)")
                config = config.with_rom(socket, image, f"monitor {socket}")
        else:
            raise UsageError("--monitor-rom takes one 8 KiB file or two 4 KiB files (Z23,Z22)")
    if args.basic_rom:
        image = read_image(args.basic_rom, "BASIC ROM")
        if len(image) != BASIC_SIZE:
            raise UsageError(f"the BASIC ROM {args.basic_rom} is {len(image)} bytes; an 8 KiB image "
                             "(8192 bytes) is needed")
        config = config.with_rom("Z26+Z25", image, f"BASIC ROM {args.basic_rom}")
    for where, path in getattr(args, "rom", []):
        image = read_image(path, "ROM")
        config = config.with_rom(where, image, f"ROM {path} at {where}")
    if not args.basic_rom and not any(0xB000 <= rom.address <= 0xCFFF for rom in config.roms):
        from basic.build import with_our_basic
        config = with_our_basic(config)
    if with_robot and hasattr(args, "no_robot") and not args.no_robot:
        check_output_path(args.trace_io, "--trace-io")
        robot = RobotOptions(pps=args.pps, lengths_in=tuple(args.legs_init),
                             counters=tuple(args.counters_init) if args.counters_init else None,
                             registers=tuple(args.registers_init) if args.registers_init else None,
                             trace_path=args.trace_io)
        config = MachineConfig(**{**config.__dict__, "peripherals": (robot,)})
    try:
        config.validate()
    except ConfigError as exc:
        raise UsageError(str(exc)) from None
    check_output_path(getattr(args, "report", None), "--report")
    check_output_path(getattr(args, "printer", None), "--printer")
    check_output_path(getattr(args, "printer_png", None), "--printer-png")
    return config


def build_machine(args, with_robot: bool = True):
    """The machine the options describe."""
    from aim65.firmware.assemble import RomBuildError
    from aim65.machine import Machine
    config = machine_config(args, with_robot)
    try:
        machine = Machine(config)
    except RomBuildError as exc:
        raise SystemExit(f"aim65: cannot build a ROM: {str(exc).splitlines()[0]}") from None
    if args.printer:
        paper = open(args.printer, "w", encoding="latin-1")

        def log(line, text):
            paper.write(text.rstrip() + "\n")
            paper.flush()
        machine.printer.add_line_listener(log)
    if getattr(args, "printer_png", None):
        _draw_tape_at_close(machine, args.printer_png)
    return machine


def _draw_tape_at_close(machine, path: str) -> None:
    """--printer-png: the tape is drawn when the run ends (machine.close(), also after Ctrl-C)."""
    close = machine.close

    def close_and_draw() -> None:
        close()
        machine.printer.png(path)
    machine.close = close_and_draw
