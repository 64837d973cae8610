"""Running the robot's subcommands (peripherals/commands) in-process, as `aim65 NAME ...` would."""
import argparse

from peripherals.commands import register_all


def run_subcommand(name, argv, capsys):
    """`aim65 NAME *argv` -> (exit code, stdout, stderr)."""
    parser = argparse.ArgumentParser(prog="aim65")
    register_all(parser.add_subparsers())
    args = parser.parse_args([name, *argv])
    code = args.func(args)
    out, err = capsys.readouterr()
    return code, out, err
