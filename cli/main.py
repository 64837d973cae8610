"""The `aim65` command line (also `python -m cli`).

Every subcommand is a module of this package with `register(subparsers)`, which
adds its parser and sets `run` (a function of the parsed arguments returning the
exit status). Bad input gives one line on stderr and exit status 2.
"""
from __future__ import annotations

import argparse
import importlib
import sys

SUBCOMMANDS = ("basic", "monitor", "thesis", "debug", "ik", "workspace", "sweep", "tape")


class OneLineParser(argparse.ArgumentParser):
    """argparse, but a usage error is one line on stderr (and exit status 2)."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="aim65", description="A Rockwell AIM-65 with our monitor and BASIC, "
                                                      "driving the thesis robot.")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    for name in SUBCOMMANDS:
        importlib.import_module(f"cli.{name}").register(subparsers)
    return parser


def main(argv=None) -> int:
    from cli.options import UsageError

    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "run", None):
        commands = ", ".join(sorted(parser._subparsers._group_actions[0].choices))
        print(f"aim65: error: a command is needed ({commands}); see aim65 --help", file=sys.stderr)
        return 2
    try:
        return args.run(args) or 0
    except UsageError as exc:
        print(f"aim65: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    raise SystemExit(main())
