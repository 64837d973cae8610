"""Assemble a 6502 ROM from Ophis source, caching the result by source hash.

Ophis keeps global state between runs of its Python entry point, so every
assembly runs in its own process. The cache key covers every source file the
ROM includes, so an edit to any of them rebuilds it on next use.
"""
from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

OPHIS_SHIM = "import sys; from Ophis.Main import run_ophis; sys.exit(run_ophis(sys.argv[1:]))"


class RomBuildError(Exception):
    """The assembler rejected a source, or produced an image of the wrong size."""


@dataclass
class Rom:
    """An assembled ROM image and its label map (name -> address)."""

    image: bytes
    origin: int
    labels: dict[str, int]
    listing: str



def cache_dir() -> Path:
    base = os.environ.get("AIM65_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "aim65")
    path = Path(base)
    path.mkdir(parents=True, exist_ok=True)
    return path


def _source_hash(src_dir: Path, main: str) -> str:
    h = hashlib.sha256()
    h.update(main.encode())
    for p in sorted(src_dir.glob("*.oph")):
        h.update(p.name.encode())
        h.update(p.read_bytes())
    return h.hexdigest()[:24]


def parse_map(text: str) -> dict[str, int]:
    labels: dict[str, int] = {}
    for line in text.splitlines():
        parts = [p.strip() for p in line.split("|")]
        if len(parts) >= 2 and parts[0].startswith("$"):
            labels[parts[1].upper()] = int(parts[0][1:], 16)
    return labels


def run_ophis(src_dir: Path, main: str, binary: Path, map_file: Path, listing: Path | None = None) -> None:
    """Run Ophis on src_dir/main in a process of its own (its entry point keeps global state);
    RomBuildError with the assembler's messages if it fails."""
    cmd = [sys.executable, "-c", OPHIS_SHIM, "-q", "-o", str(binary), "-m", str(map_file)]
    if listing is not None:
        cmd += ["-l", str(listing)]
    proc = subprocess.run(cmd + [main], cwd=src_dir, capture_output=True, text=True)
    if proc.returncode != 0 or not Path(binary).exists():
        raise RomBuildError(f"assembling {Path(src_dir) / main} failed:\n{proc.stdout}{proc.stderr}")


def assemble(src_dir: Path, main: str, origin: int, size: int, name: str) -> Rom:
    """Assemble src_dir/main (which may .include its siblings) into a ROM of `size` bytes."""
    src_dir = Path(src_dir)
    key = _source_hash(src_dir, main)
    out = cache_dir() / f"{name}-{key}"
    binf, mapf, lstf = out.with_suffix(".bin"), out.with_suffix(".map"), out.with_suffix(".lst")
    if not (binf.exists() and mapf.exists() and lstf.exists()):
        tmp = out.with_name(out.name + f".tmp{os.getpid()}")
        run_ophis(src_dir, main, tmp.with_suffix(".bin"), tmp.with_suffix(".map"), tmp.with_suffix(".lst"))
        for suffix in (".map", ".lst", ".bin"):
            os.replace(tmp.with_suffix(suffix), out.with_suffix(suffix))
    image = binf.read_bytes()
    if len(image) != size:
        raise RomBuildError(f"{name} ROM is {len(image)} bytes, expected {size} "
                            f"(origin ${origin:04X}); pad with .advance")
    return Rom(image, origin, parse_map(mapf.read_text()), lstf.read_text())
