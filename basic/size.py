"""Size of each BASIC source file and part in the assembled ROM (it works even if the code outgrows 8 KiB).

    python -m basic.size
"""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from pathlib import Path

from aim65.firmware.assemble import OPHIS_SHIM

SRC = Path(__file__).resolve().parent / "src"
PARTS = {
    "A": ["header", "tokens", "coldstart", "chrget", "output", "lineinput", "crunch", "program", "list",
          "statements", "flow", "fornext", "memory", "loadsave", "errors", "stubs"],
    "B": ["eval", "variables", "strings", "garbage", "print", "input", "let", "deffn", "functions",
          "strfuncs"],
    "C": ["floatcore", "floatmuldiv", "floatcompare", "floatconv", "fin", "fout", "floatconst"],
    "D": ["polynomial", "logexp", "power", "trig", "rnd"],
}
BUDGET = {"A": 2650, "B": 3200, "C": 1580, "D": 740}   # sum 8170 of the 8192


def measure() -> tuple[dict[str, int], int]:
    """Bytes of code and data per source file (stubs: basic.oph's fixed entries) and in all,
    without the padding before the fixed addresses. Raises RuntimeError if Ophis fails."""
    master = (SRC / "basic.oph").read_text()
    unpadded = "\n".join(line for line in master.splitlines() if not line.strip().startswith(".advance"))
    with tempfile.TemporaryDirectory() as tmp:
        main_file = SRC / f"_size_probe_{os.getpid()}.oph"   # one per process: people run this at once
        main_file.write_text(unpadded + "\n_rom_end:\n")
        try:
            mapf = Path(tmp) / "b.map"
            proc = subprocess.run([sys.executable, "-c", OPHIS_SHIM, "-q", "-o", str(Path(tmp) / "b.bin"),
                                   "-m", str(mapf), main_file.name], cwd=SRC, capture_output=True, text=True)
            if proc.returncode != 0:
                raise RuntimeError(proc.stdout + proc.stderr)
            starts: dict[str, int] = {}
            end = 0
            for line in mapf.read_text().splitlines():
                p = [x.strip() for x in line.split("|")]
                if len(p) < 3 or not p[0].startswith("$"):
                    continue
                addr, name, where = int(p[0][1:], 16), p[1], p[2].split(":")[0]
                if name.upper() == "_ROM_END":
                    end = addr
                elif where == main_file.name and addr >= 0xB000:
                    starts[f"stub {name}"] = addr       # basic.oph's JMP stubs at the fixed addresses
                elif addr >= 0xB000 and not where.startswith("zeropage"):
                    stem = where.removesuffix(".oph")
                    starts[stem] = min(starts.get(stem, 0xFFFF), addr)
        finally:
            main_file.unlink()
    order = sorted(starts.items(), key=lambda kv: kv[1])
    sizes = {}
    for i, (stem, lo) in enumerate(order):
        hi = order[i + 1][1] if i + 1 < len(order) else end
        key = "stubs" if stem.startswith("stub ") else stem
        sizes[key] = sizes.get(key, 0) + hi - lo
    return sizes, end - 0xB000


def main() -> int:
    try:
        sizes, total = measure()
    except RuntimeError as exc:
        print(exc)
        return 1
    for part, stems in PARTS.items():
        got = sum(sizes.get(s, 0) for s in stems)
        flag = "OVER" if got > BUDGET[part] else "ok"
        print(f"part {part}: {got:5d} bytes (budget {BUDGET[part]}) {flag}")
        for s in stems:
            if s in sizes:
                print(f"    {s:<14}{sizes[s]:5d}")
    others = {s: n for s, n in sizes.items() if not any(s in v for v in PARTS.values())}
    for s, n in others.items():
        print(f"    (other) {s:<10}{n:5d}")
    print(f"total {total} bytes of 8192 ({'OVER by ' + str(total - 8192) if total > 8192 else 'fits'})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
