"""`aim65 monitor`: boot to the monitor's `<` prompt."""
from __future__ import annotations

from cli.options import add_machine_arguments
from cli.session import run_session


def register(subparsers) -> None:
    p = subparsers.add_parser("monitor", help="boot to the monitor prompt",
                              description="Boot the AIM-65 to the monitor's < prompt.")
    add_machine_arguments(p)
    p.set_defaults(run=lambda args: run_session(args, enter_basic=False))
