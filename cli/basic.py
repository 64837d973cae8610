"""`aim65 basic`: boot the monitor, then enter BASIC's cold start as key 5 would."""
from __future__ import annotations

from cli.options import add_machine_arguments
from cli.session import run_session


def register(subparsers) -> None:
    p = subparsers.add_parser("basic", help="boot and enter BASIC's cold start",
                              description="Boot the AIM-65 and start BASIC (monitor key 5).")
    add_machine_arguments(p)
    p.add_argument("--load", metavar="PROG.bas",
                   help="after the cold start dialogue, place this program in memory as BASIC stores it")
    p.set_defaults(run=lambda args: run_session(args, enter_basic=True))
