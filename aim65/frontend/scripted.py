"""The scripted front end (`--keys`): type a key script, print what the machine showed.

Two forms, both exact and reproducible:
- BASIC (`aim65 basic --keys`): the keys are raw (`aim65/keynotation.py`); the
  output is the display stream from BASIC's cold start on (the conformance
  transcripts of ../shared/conformance);
- the monitor (`aim65 monitor --keys`): the keys are in the monitor notation; the
  output has three sections, the display stream from power-up, the printed
  paper, and the display at every key event (../shared/conformance-monitor).
A run ends when the machine waits for a key and none is left, when the CPU
fetches an instruction where there is no memory, or when a cassette runs out.
"""
from __future__ import annotations

import sys

from aim65.firmware.entries import BASIC_COLD

BOOT_CYCLES = 5_000_000
MONITOR_CYCLES = 2_000_000_000


class BootError(Exception):
    pass


def _budget(machine, max_cycles):
    return None if max_cycles is None else max(0, max_cycles - machine.cycles)


def boot(machine, enter_basic: bool, max_cycles: int | None = None) -> str:
    """Power up to the monitor's prompt; then, for BASIC, key 5 (the cold start), with
    the display stream starting at BASIC's entry. Returns "keywait", or "limit" if
    max_cycles (from power-up) came first."""
    budget = BOOT_CYCLES if max_cycles is None else min(BOOT_CYCLES, _budget(machine, max_cycles))
    reason = machine.run(budget)
    if reason == "limit" and max_cycles is not None and machine.cycles >= max_cycles:
        return reason
    if reason != "keywait":
        raise BootError(f"the monitor did not reach its prompt ({reason} after {machine.cycles} cycles)")
    if enter_basic:
        enter_basic_cold(machine)
    return reason


def enter_basic_cold(machine) -> None:
    """Type key 5 at the monitor's prompt; the display stream restarts when BASIC's cold
    start is entered."""
    def started(pc):
        machine.clear_transcript()
        machine.remove_fetch_hook(BASIC_COLD, started)
        return False
    machine.add_fetch_hook(BASIC_COLD, started)
    machine.type("5")


def split_dialogue(keys: str) -> tuple[str, str]:
    """The first two lines (MEMORY SIZE?, WIDTH?) and the rest."""
    parts = keys.split("\n", 2)
    if len(parts) < 3:
        return keys, ""
    return parts[0] + "\n" + parts[1] + "\n", parts[2]


def run_keys(machine, keys: str, max_cycles: int | None = None, load=None) -> str:
    """Type raw keys (BASIC entered or not) until a key wait with none left; the stop reason.

    max_cycles counts from power-up. load(machine), if given, places a program in
    memory once the cold start dialogue (the first two lines) has been answered.
    """
    if load is not None:
        dialogue, keys = split_dialogue(keys)
        machine.type(dialogue)
        reason = machine.run(_budget(machine, max_cycles))
        if reason != "keywait":
            return reason
        load(machine)
    machine.type(keys)
    return machine.run(_budget(machine, max_cycles))


def end_label(reason: str) -> str:
    """How the display section writes the end of a run."""
    if reason == "keywait":
        return "(end)"
    if reason == "limit":
        return "(cycle limit)"
    return f"({reason})"


def monitor_sections(machine, reason: str) -> str:
    """The three sections of a monitor transcript (conformance-monitor README)."""
    printed = machine.printer.text()
    display = "".join(line + "\n" for line in machine.typist.lines)
    display += f"|{machine.display.transcript_text}| {end_label(reason)}\n"
    return f"{machine.transcript}\n=== printer ===\n{printed}=== display ===\n{display}"


def run_monitor_keys(machine, notation: str, max_cycles: int | None = MONITOR_CYCLES) -> str:
    """Type a monitor key script from power-up; the stop reason."""
    machine.set_stop_on_open_bus(True)
    machine.type_keys(notation)
    return machine.run(max_cycles)


def monitor_transcript(keys: str, config=None, max_cycles: int | None = MONITOR_CYCLES) -> str:
    """The three-section transcript of a monitor key script on a fresh machine."""
    from aim65.machine import Machine
    machine = Machine(config)
    reason = run_monitor_keys(machine, keys, max_cycles)
    return monitor_sections(machine, reason)


def run(machine, keys: str, enter_basic: bool, max_cycles: int | None = None, load=None,
        out=None, err=None) -> int:
    """The `--keys` front end: prints the transcript; 0 at a key wait, 1 otherwise."""
    out = out or sys.stdout.buffer
    err = err or sys.stderr
    if not enter_basic:
        reason = run_monitor_keys(machine, keys, max_cycles)
        out.write(monitor_sections(machine, reason).encode("latin-1"))
        out.flush()
        return _status(machine, reason, max_cycles, err, ends=("keywait", "end of tape"))
    machine.set_stop_on_open_bus(True)
    try:
        reason = boot(machine, enter_basic, max_cycles)
    except BootError as exc:
        print(f"aim65: {exc}", file=err)
        return 1
    if reason == "keywait":
        reason = run_keys(machine, keys, max_cycles=max_cycles, load=load)
    out.write(machine.transcript.encode("latin-1"))
    out.flush()
    return _status(machine, reason, max_cycles, err, ends=("keywait",))


def _status(machine, reason, max_cycles, err, ends) -> int:
    if reason in ends or reason.startswith("no memory"):
        return 0
    if reason == "limit":
        print(f"aim65: stopped by --max-cycles {max_cycles} at PC=${machine.cpu.pc:04X}: "
              "the program was still running", file=err)
        return 1
    print(f"aim65: stopped: {reason} at PC=${machine.cpu.pc:04X} after {machine.cycles} cycles", file=err)
    return 1
