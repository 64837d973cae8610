"""Booting into our BASIC (or a genuine image) the way a person does, in one place.

`boot_basic(machine, answers, program)`: power up to the monitor's prompt, key 5
(BASIC's cold start), answer MEMORY SIZE? and WIDTH?, and optionally place a
program in memory as BASIC stores it (`basic/loader.py`). The display stream
(`machine.transcript`) starts at BASIC's cold start.
"""
from __future__ import annotations

from aim65.frontend.scripted import boot

DIALOGUE_CYCLES = 50_000_000


class BootError(RuntimeError):
    pass


def boot_basic(machine, answers: tuple[str, str] = ("", ""), program: str | None = None,
               max_cycles: int = DIALOGUE_CYCLES) -> str:
    """Boot, enter BASIC, answer its two questions, load program; the transcript so far."""
    boot(machine, enter_basic=True)
    machine.type(f"{answers[0]}\n{answers[1]}\n")
    reason = machine.run(max_cycles)
    if reason != "keywait":
        raise BootError(f"BASIC's cold start did not finish ({reason})")
    if program is not None:
        from basic.loader import load_program
        load_program(machine, program)
    return machine.transcript


def machine_with_basic(config=None, **options):
    """A Machine with our BASIC in Z26+Z25 (config: a MachineConfig, or its fields as options)."""
    from aim65.config import MachineConfig
    from aim65.machine import Machine
    from basic.build import with_our_basic
    return Machine(with_our_basic(config or MachineConfig(**options)))


def run_case(keys: str, ram_kib: int = 4, config=None, max_cycles: int = 2_000_000_000) -> tuple[str, str]:
    """One BASIC conformance case on a fresh machine (our ROMs unless config says otherwise):
    (the display stream from BASIC's cold start, the stop reason)."""
    from aim65.frontend.scripted import run_keys
    machine = machine_with_basic(ram_kib=ram_kib) if config is None else _machine(config)
    machine.set_stop_on_open_bus(True)
    boot(machine, enter_basic=True)
    reason = run_keys(machine, keys, max_cycles=max_cycles)
    machine.close()
    return machine.transcript, reason


def _machine(config):
    from aim65.machine import Machine
    return Machine(config)
