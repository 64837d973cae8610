"""The scripted front end: type the keys of a file, print the terminal stream, stop at the
first wait for a key with none left (the conformance-test runner, `--keys`).
"""
from __future__ import annotations

import sys

BOOT_CYCLES = 5_000_000


class BootError(Exception):
    pass


def boot(machine, enter_basic: bool, max_cycles: int | None = None) -> str:
    """Power up to the monitor prompt; then, for BASIC, enter its cold start (key 5).

    Returns "keywait", or "limit" if max_cycles (from power-up) came first.
    """
    budget = BOOT_CYCLES if max_cycles is None else min(BOOT_CYCLES, max(0, max_cycles - machine.cycles))
    reason = machine.boot_monitor(budget)
    if reason == "limit" and max_cycles is not None and machine.cycles >= max_cycles:
        return reason
    if reason != "keywait":
        raise BootError(f"the monitor did not reach its prompt ({reason} after {machine.cycles} cycles)")
    if enter_basic:
        machine.start_basic()
    return reason


def split_dialogue(keys: str) -> tuple[str, str]:
    """The first two lines (MEMORY SIZE?, WIDTH?) and the rest."""
    parts = keys.split("\n", 2)
    if len(parts) < 3:
        return keys, ""
    return parts[0] + "\n" + parts[1] + "\n", parts[2]


def run_keys(machine, keys: str, max_cycles: int | None = None, program: str | None = None) -> str:
    """Type keys (BASIC already entered or not) until a key wait with none left; the stop reason.

    max_cycles counts from power-up. With a program, it is placed in memory once
    the cold start dialogue (the first two lines) has been answered.
    """
    def budget():
        return None if max_cycles is None else max(0, max_cycles - machine.cycles)

    if program is not None:
        from aim65.loader import load_program
        dialogue, keys = split_dialogue(keys)
        machine.keyboard.type(dialogue)
        reason = machine.run(budget())
        if reason != "keywait":
            return reason
        load_program(machine, program)
    machine.keyboard.type(keys)
    return machine.run(budget())


def run_case(keys: str, ram_kib: int = 4, basic_rom=None, max_cycles: int = 2_000_000_000,
             machine_factory=None) -> tuple[str, str]:
    """One conformance case on a fresh machine: (transcript from BASIC's cold start, stop reason)."""
    from aim65.machine import Machine
    machine = (machine_factory or Machine)(ram_kib=ram_kib, basic_rom=basic_rom)
    boot(machine, enter_basic=True)
    reason = run_keys(machine, keys, max_cycles=max_cycles)
    return machine.transcript, reason


def run(machine, keys: str, enter_basic: bool, max_cycles: int | None = None, program: str | None = None,
        out=None, err=None) -> int:
    """The `--keys` front end: prints the transcript; 0 at a key wait, 1 at the cycle limit."""
    out = out or sys.stdout.buffer
    err = err or sys.stderr
    try:
        reason = boot(machine, enter_basic, max_cycles)
    except BootError as exc:
        print(f"aim65: {exc}", file=err)
        return 1
    if reason == "keywait":
        reason = run_keys(machine, keys, max_cycles=max_cycles, program=program)
    out.write(machine.transcript.encode("latin-1"))
    out.flush()
    if reason == "keywait":
        return 0
    if reason == "limit":
        print(f"aim65: stopped by --max-cycles {max_cycles} at PC=${machine.cpu.pc:04X}: "
              "the program was still running", file=err)
        return 1
    print(f"aim65: stopped: {reason} at PC=${machine.cpu.pc:04X} after {machine.cycles} cycles", file=err)
    return 1
