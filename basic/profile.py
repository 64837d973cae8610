"""Cycle profiler for our BASIC: where do a program's emulated 6502 cycles go?

    python -m basic.profile ../shared/bench/bm3.bas [--top 25] [--fine] [--src DIR]

The program is typed into the ROM on basic/trapharness.py's TrapHarness and RUN.
The measured window is the one of benchmarks/basic_cycles.py: it starts when BASIC
has read the RETURN that ends `RUN` and stops when the final `E` goes to the
monitor's OUTPUT (for programs that print no E: when BASIC waits for a key again).
Every executed instruction's cycles go to the ROM routine it belongs to: the
nearest global label at or below the PC (zero-page aliases, `.alias` constants,
anonymous `*` and scope-local `_x` labels ignored; with --fine, local labels count
as `ROUTINE/_x`). CHRGET/CHRGOT run in zero page and count under their names; the
6 cycles of each trapped monitor call count as `(monitor)`. Per routine: exclusive
cycles, JSR calls into it, and inclusive cycles (a shadow call stack: from the JSR
to the RTS that pops its return address, outermost activation only).
"""
from __future__ import annotations

import argparse
import re
from bisect import bisect_right
from dataclasses import dataclass, field
from pathlib import Path

from aim65.firmware.assemble import _source_hash, assemble, cache_dir
from basic.build import ORIGIN, SIZE
from basic.size import SUBSYSTEMS
from basic.trapharness import WindowHarness

SRC = Path(__file__).resolve().parent / "src"
ZP_CODE = {"CHRGET": (0xBF, 0xC5), "CHRGOT": (0xC5, 0xD7)}
# source file -> subsystem, from the one table (basic/size.py)
SUBSYSTEM = {stem + ".oph": name for name, stems in SUBSYSTEMS.items() for stem in stems}


@dataclass
class Routine:
    name: str
    file: str
    addr: int
    cycles: int = 0
    calls: int = 0
    entries: int = 0
    inclusive: int = 0
    instructions: int = 0


@dataclass
class Profile:
    total: int
    routines: list[Routine]
    output: str
    by_file: dict[str, int] = field(default_factory=dict)
    edges: dict[tuple[str, str], int] = field(default_factory=dict)    # (caller, callee) -> JSRs

    def by_subsystem(self) -> dict[str, int]:
        out: dict[str, int] = {}
        for f, c in self.by_file.items():
            p = SUBSYSTEM.get(f, "-")
            out[p] = out.get(p, 0) + c
        return out


def load_rom(src: Path = SRC):
    """Assemble src/basic.oph (cached); return (image, [(addr, name, file, line)] of the map)."""
    src = Path(src)
    rom = assemble(src, "basic.oph", ORIGIN, SIZE, "basic")
    mapf = cache_dir() / f"basic-{_source_hash(src, 'basic.oph')}.map"
    entries = []
    for line in mapf.read_text().splitlines():
        p = [x.strip() for x in line.split("|")]
        if len(p) < 3 or not p[0].startswith("$"):
            continue
        where, _, lineno = p[2].rpartition(":")
        entries.append((int(p[0][1:], 16), p[1], where, int(lineno or 0)))
    return rom.image, entries


_ALIAS = re.compile(r"^\s*\.alias\b|^\s*[A-Za-z_][\w]*\s*=", re.IGNORECASE)


def code_labels(entries, src: Path = SRC, fine: bool = False):
    """The labels that start routines: (addr, name, file), sorted by address."""
    lines: dict[str, list[str]] = {}
    order = {}
    master = (Path(src) / "basic.oph").read_text()
    for i, m in enumerate(re.finditer(r'\.include\s+"([^"]+)"', master)):
        order[m.group(1)] = i
    chosen: dict[int, tuple] = {}
    globals_by_file: dict[str, list[tuple[int, str]]] = {}
    for addr, name, where, lineno in entries:
        if name == "*" or not ORIGIN <= addr < ORIGIN + SIZE or where.startswith("zeropage"):
            continue
        if where not in lines:
            try:
                lines[where] = (Path(src) / where).read_text().splitlines()
            except OSError:
                lines[where] = []
        text = lines[where][lineno - 1] if 0 < lineno <= len(lines[where]) else ""
        if _ALIAS.match(text):
            continue
        if not name.startswith("_"):
            globals_by_file.setdefault(where, []).append((lineno, name.upper()))
    for f in globals_by_file.values():
        f.sort()
    for addr, name, where, lineno in entries:
        if name == "*" or not ORIGIN <= addr < ORIGIN + SIZE or where.startswith("zeropage"):
            continue
        text = lines[where][lineno - 1] if 0 < lineno <= len(lines[where]) else ""
        if _ALIAS.match(text):
            continue
        if name.startswith("_"):
            if not fine:
                continue
            owners = globals_by_file.get(where, [])
            k = bisect_right(owners, (lineno, "\uffff")) - 1
            name = (owners[k][1] if k >= 0 else "?") + "/" + name
        else:
            name = name.upper()
        rank = (order.get(where, -1), lineno)
        if addr not in chosen or rank > chosen[addr][0]:
            chosen[addr] = (rank, name, where)
    return sorted((a, n, w) for a, (_, n, w) in chosen.items())


class ProfilingHarness(WindowHarness):
    """The benchmark's window harness, attributing every instruction's cycles inside the window."""

    def __init__(self, rom: bytes, labels, keys: str, stop_char: str | None = "E") -> None:
        super().__init__(rom, keys, stop_char)
        self.routines = [Routine("(RAM)", "-", 0), Routine("(monitor)", "-", 0)]
        owner = [0] * 0x10000
        for name, (lo, hi) in ZP_CODE.items():
            self.routines.append(Routine(name, "chrget.oph", lo))
            for a in range(lo, hi):
                owner[a] = len(self.routines) - 1
        spans = list(labels) + [(ORIGIN + SIZE, None, None)]
        for (addr, name, where), (nxt, _, _) in zip(spans, spans[1:]):
            self.routines.append(Routine(name, where, addr))
            idx = len(self.routines) - 1
            for a in range(addr, nxt):
                owner[a] = idx
        self.owner = owner

    def run(self, max_cycles: int = 400_000_000) -> str:
        cpu, traps, data, owner, routines = self.cpu, self.traps, self.mem.data, self.owner, self.routines
        n = len(routines)
        cyc = [0] * n
        calls = [0] * n
        ins = [0] * n
        incl = [0] * n
        ent = [0] * n
        edges: dict[tuple[int, int], int] = {}
        starts = {rt.addr: i for i, rt in enumerate(routines) if i >= 2}
        prev = 0
        active = [0] * n
        frames: list[tuple[int, int, int]] = []     # (SP before the JSR, routine, cycles at the JSR)
        step = cpu.step
        measuring = False
        while cpu.processorCycles < max_cycles:
            pc = cpu.pc
            handler = traps.get(pc)
            if handler is not None:
                was = self.start is not None
                handler()
                if self.start is not None and not was:
                    measuring = True
                    cyc, calls, ins, incl, ent = [0] * n, [0] * n, [0] * n, [0] * n, [0] * n
                    active = [0] * n
                    frames = []
                    edges = {}
                if self.waiting:
                    break
                self.return_from_trap()
                if measuring:
                    cyc[1] += 6
                    ins[1] += 1
                    self._pop(frames, active, incl, cpu.sp, cpu.processorCycles)
                continue
            if not measuring:
                step()
                continue
            op = data[pc]
            c0 = cpu.processorCycles
            sp0 = cpu.sp
            step()
            r = owner[pc]
            cyc[r] += cpu.processorCycles - c0
            ins[r] += 1
            if r != prev and pc in starts:
                ent[r] += 1
            prev = r
            if op == 0x20:                                   # JSR
                t = owner[data[(pc + 1) & 0xFFFF] | (data[(pc + 2) & 0xFFFF] << 8)]
                calls[t] += 1
                edges[r, t] = edges.get((r, t), 0) + 1
                frames.append((sp0, t, c0))
                active[t] += 1
            elif op == 0x60 or op == 0x9A or op == 0x40:     # RTS, TXS, RTI: frames may end
                self._pop(frames, active, incl, cpu.sp, cpu.processorCycles)
        if self.end is None and self.start is not None:
            self.end = cpu.processorCycles
        for frame_sp, t, c in reversed(frames):                 # still open at the end
            active[t] -= 1
            if active[t] == 0:
                incl[t] += cpu.processorCycles - c
        for i, rt in enumerate(routines):
            rt.cycles, rt.calls, rt.instructions, rt.inclusive = cyc[i], calls[i], ins[i], incl[i]
            rt.entries = ent[i]
        self.edges = {(routines[a].name, routines[b].name): k for (a, b), k in edges.items()}
        return "".join(self.out)

    @staticmethod
    def _pop(frames, active, incl, sp, now):
        # a frame ends once its return address is off the stack: SP back to (or above) its SP
        while frames and frames[-1][0] <= sp:
            _, t, c = frames.pop()
            active[t] -= 1
            if active[t] == 0:
                incl[t] += now - c


def profile(program: str, src: Path = SRC, fine: bool = False, stop_char: str | None = "E",
            max_cycles: int = 400_000_000) -> Profile:
    image, entries = load_rom(src)
    labels = code_labels(entries, src, fine)
    h = ProfilingHarness(image, labels, "\n\n" + program.strip() + "\nRUN\n", stop_char)
    out = h.run(max_cycles)
    total = (h.end - h.start) if h.start is not None else 0
    by_file: dict[str, int] = {}
    for r in h.routines:
        if r.cycles:
            by_file[r.file] = by_file.get(r.file, 0) + r.cycles
    return Profile(total, h.routines, out, by_file, h.edges)


def report(p: Profile, top: int = 25, callers: int = 0) -> str:
    t = max(p.total, 1)
    rows = [f"total {p.total:,} cycles (measured window)",
            f"{'routine':<22}{'file':<18}{'excl':>12}{'%':>7}{'calls':>10}{'entries':>10}{'excl/ent':>9}"
            f"{'incl':>13}{'incl%':>7}{'incl/call':>10}"]
    for r in sorted(p.routines, key=lambda r: -r.cycles)[:top]:
        if not r.cycles:
            break
        pc = f"{r.cycles / r.entries:,.0f}" if r.entries else "-"
        ic = f"{r.inclusive / r.calls:,.0f}" if r.calls else "-"
        rows.append(f"{r.name:<22}{r.file:<18}{r.cycles:>12,}{100 * r.cycles / t:>6.1f}%{r.calls:>10,}"
                    f"{r.entries:>10,}{pc:>9}{r.inclusive:>13,}{100 * r.inclusive / t:>6.1f}%{ic:>10}")
    if callers:
        for r in sorted(p.routines, key=lambda r: -r.cycles)[:callers]:
            if not r.calls:
                continue
            who = sorted(((k, c) for (c, t), k in p.edges.items() if t == r.name), reverse=True)
            rows.append(f"  {r.name} called from: " + ", ".join(f"{c} {k:,}" for k, c in who[:8]))
    rows.append("by file: " + ", ".join(f"{f} {100 * c / t:.1f}%"
                                        for f, c in sorted(p.by_file.items(), key=lambda kv: -kv[1])))
    subsystems = sorted(p.by_subsystem().items(), key=lambda kv: -kv[1])
    rows.append("by subsystem: " + ", ".join(f"{k} {100 * c / t:.1f}%" for k, c in subsystems))
    return "\n".join(rows)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("program", help="BASIC program text file")
    ap.add_argument("--top", type=int, default=25)
    ap.add_argument("--fine", action="store_true", help="count scope-local labels as routines")
    ap.add_argument("--callers", type=int, default=0, metavar="N",
                    help="list the JSR callers of the N hottest routines")
    ap.add_argument("--src", default=str(SRC), help="source directory to assemble (default basic/src)")
    ap.add_argument("--stop", default="E", help="stop at the output of this char ('' = run to the end)")
    args = ap.parse_args(argv)
    p = profile(Path(args.program).read_text(), Path(args.src), args.fine, args.stop or None)
    print(report(p, args.top, args.callers))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
