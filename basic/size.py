"""Size of each BASIC source file in the assembled ROM, and the room left between the fixed entries.

    python -m basic.size

The ROM is the genuine 8 KiB at $B000-$CFFF. basic.oph puts a JMP stub at each of its
fixed addresses ($B27F, $BEFE, $BF87, $C0D1, $CEA3) and includes the files between two
stubs in the order given there, so each stretch between two stubs must hold its files:
the table shows what is left in each (works even if the code outgrows a stretch or 8 KiB).
"""
from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

from aim65.firmware.assemble import RomBuildError, run_ophis

SRC = Path(__file__).resolve().parent / "src"
ROM_START, ROM_END = 0xB000, 0xD000
STUB = 3                                        # each fixed entry is a 3-byte JMP
# the source files by subsystem (the profiler sums its cycles the same way)
SUBSYSTEMS = {
    "program and control": ["header", "tokens", "coldstart", "chrget", "output", "lineinput",
                            "crunch", "program", "list", "statements", "flow", "fornext", "memory",
                            "loadsave", "errors", "stubs"],
    "values": ["eval", "variables", "strings", "garbage", "print", "input", "let", "deffn",
               "functions", "strfuncs"],
    "float core": ["floatcore", "floatmuldiv", "floatmulbits", "floatcompare", "floatconv", "fin",
                   "fout", "floatconst"],
    "float functions": ["polynomial", "logexp", "power", "trig", "rnd"],
}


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
            try:
                run_ophis(SRC, main_file.name, Path(tmp) / "b.bin", mapf)
            except RomBuildError as exc:
                raise RuntimeError(str(exc)) from None
            starts: dict[str, int] = {}
            end = 0
            for line in mapf.read_text().splitlines():
                p = [x.strip() for x in line.split("|")]
                if len(p) < 3 or not p[0].startswith("$"):
                    continue
                addr, name, where = int(p[0][1:], 16), p[1], p[2].split(":")[0]
                if name.upper() == "_ROM_END":
                    end = addr
                elif where == main_file.name and addr >= ROM_START:
                    starts[f"stub {name}"] = addr       # basic.oph's JMP stubs at the fixed addresses
                elif addr >= ROM_START and not where.startswith("zeropage"):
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
    return sizes, end - ROM_START


def stretches() -> list[tuple[int, int, list[str]]]:
    """(first address, end address, files) of each stretch basic.oph fills between the stubs."""
    out, files, start = [], [], ROM_START
    for line in (SRC / "basic.oph").read_text().splitlines():
        if m := re.match(r'\s*\.include "(\w+)\.oph"', line):
            if m.group(1) != "zeropage":
                files.append(m.group(1))
        elif m := re.match(r"\s*\.advance \$(\w+)", line):
            end = int(m.group(1), 16)
            out.append((start, end, files))
            files, start = [], end + STUB
    return out


def main() -> int:
    try:
        sizes, total = measure()
    except RuntimeError as exc:
        print(exc)
        return 1
    for start, end, files in stretches():
        used = sum(sizes.get(f, 0) for f in files)
        flag = "OVER" if used > end - start else "free"
        room = end - start
        print(f"${start:04X}-${end - 1:04X}: {used:5d} of {room:5d} bytes, {room - used:4d} {flag}")
        for f in files:
            print(f"    {f:<14}{sizes.get(f, 0):5d}")
    for name, stems in SUBSYSTEMS.items():
        print(f"{name}: {sum(sizes.get(s, 0) for s in stems)} bytes")
    print(f"total {total} bytes of {ROM_END - ROM_START} "
          f"({'OVER by ' + str(total - 0x2000) if total > 0x2000 else f'{0x2000 - total} free'})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
