"""`aim65 thesis` on the front panel: the program runs live, the person types poses at its
prompt (any way BASIC takes them: on one line, in parts at `??`, with extra values), and
after every move the panel's terminal shows the leg table of the thesis session."""
from __future__ import annotations

import re

from cli.frontend import run_interactive

NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:E[-+]?\d+)?", re.IGNORECASE)


def replies_pose(replies: list[str]):
    """The six numbers BASIC's INPUT takes from the replies (the first six; None if fewer)."""
    numbers = [float(n) for reply in replies for n in NUMBER.findall(reply)]
    return tuple(numbers[:6]) if len(numbers) >= 6 else None


class PoseWatcher:
    """Runs in the machine's thread after every step: notes the replies typed at the
    program's prompt, and once the program is done with them (it asks again, or it
    stopped) gives the leg table."""

    def __init__(self, session, prompt: str) -> None:
        self.session = session
        self.machine = session.machine
        self.prompt = prompt
        transcript = self.machine.transcript
        self.mark = len(transcript) - len(transcript.rsplit("\n", 1)[-1])   # the prompt's line
        self.start_cycle = self.machine.cycles
        self.outcomes: list = []

    def pending(self) -> tuple[list[str], str]:
        """(the replies typed since the last table, what the program printed since)."""
        text = self.machine.transcript[self.mark:]
        replies, output = [], []
        for line in text.split("\n")[:-1]:          # the last line is still being written
            for head in (self.prompt, "?? "):
                if line.startswith(head):
                    replies.append(line[len(head):])
                    break
            else:
                output.append(line)
        return replies, "\n".join(output)

    def __call__(self, live) -> str | None:
        if not live.waiting:
            return None
        tail = self.machine.transcript.rsplit("\n", 1)[-1]
        if tail.startswith("??"):
            return None                             # BASIC wants the rest of the pose
        return self.table("")

    def table(self, note: str, reason: str = "keywait") -> str | None:
        replies, output = self.pending()
        if not replies:
            return None
        transcript = self.machine.transcript
        self.mark = len(transcript) - len(transcript.rsplit("\n", 1)[-1])
        cycles, self.start_cycle = self.machine.cycles - self.start_cycle, self.machine.cycles
        pose = replies_pose(replies)
        if pose is None:
            return f"(reply {', '.join(replies)!r}: fewer than six numbers, no table){note}"
        outcome = self.session.outcome(pose, output, reason, cycles)
        self.outcomes.append(outcome)
        return f"{outcome.table()}\n{summary(pose, outcome)}{note}"


def summary(pose, outcome) -> str:
    """Two short lines under the table (a narrow panel shows the table's lines cut)."""
    diffs = [length - ref for length, ref in zip(outcome.report["lengths_in"], outcome.reference_in)]
    worst = max(range(len(diffs)), key=lambda k: abs(diffs[k]))
    head = f"pose {','.join(f'{v:g}' for v in pose)}: {outcome.message or 'no message'}"
    return f"{head}\nlegs - reference: at most {diffs[worst]:+.4f} in (leg {worst})"


def run_thesis_panel(session, args, prompt: str) -> tuple[int, list]:
    """The panel until the person quits; (the exit status, the outcomes). A move cut short
    by Ctrl-C gets its table too, of where the legs stopped."""
    watcher = PoseWatcher(session, prompt)
    status = run_interactive(session.machine, args, enter_basic=True, observers=[watcher], boot=False,
                             title=f"AIM 65: thesis, the {session.listing} listing")
    last = watcher.table(" (Ctrl-C: the legs stopped where they were)", reason="interrupted")
    if last:
        print(last)
    return status, watcher.outcomes
