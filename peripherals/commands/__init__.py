"""Subcommands of `aim65` that belong to the robot: each module has register(subparsers),
which adds its subparser with func (and run, which aim65/cli.py calls) = callable(args) -> exit code."""
from __future__ import annotations

from peripherals.commands import ik, workspace

MODULES = [ik, workspace]


def register_all(subparsers) -> None:
    for module in MODULES:
        module.register(subparsers)
