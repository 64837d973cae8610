"""The `aim65` command line (also `python -m aim65`).

Subcommands are modules with register(subparsers): `basic` and `monitor` here,
and the later ones (thesis, debug, ik, workspace) wherever they live, each added
only if its module exists. Bad input gives one line on stderr and exit status 2.
"""
from __future__ import annotations

import argparse
import importlib
import sys

SUBCOMMAND_MODULES = (
    "cli.basic",
    "cli.monitor",
    "cli.thesis",
    "cli.debug",
    "cli.ik",
    "cli.workspace",
    "cli.sweep",
)


class OneLineParser(argparse.ArgumentParser):
    """argparse, but a usage error is one line on stderr (and exit status 2)."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _available(module_name: str):
    """The subcommand's module; None if it is not there yet; an Exception if it fails to import."""
    try:
        return importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name and module_name.startswith(exc.name):
            return None       # the module (or its package) is not there yet
        return exc
    except Exception as exc:   # a broken subcommand must not take the others down
        return exc


def _register_broken(subparsers, module_name: str, exc: Exception) -> None:
    name = module_name.rsplit(".", 1)[-1]
    p = subparsers.add_parser(name, help=f"(unavailable: {exc})", add_help=False)
    p.add_argument("rest", nargs=argparse.REMAINDER)

    def refuse(args):
        raise SystemExit(f"aim65: error: the {name} command cannot be loaded: {exc}")
    p.set_defaults(run=refuse)


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="aim65", description="A Rockwell AIM-65 with our monitor and BASIC, "
                                                      "driving the thesis robot.")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    for name in SUBCOMMAND_MODULES:
        module = _available(name)
        if isinstance(module, Exception):
            _register_broken(subparsers, name, module)
        elif module is not None and hasattr(module, "register"):
            module.register(subparsers)
    return parser


def main(argv=None) -> int:
    from cli.session import UsageError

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
