"""Check our BASIC against the conformance transcripts in ../shared/conformance.

    python -m basic.conformance [NAME ...]          # trap harness (no firmware)
    python -m basic.conformance --machine [NAME ...] # the whole machine, via `aim65 basic --keys`
"""
from __future__ import annotations

import difflib
import os
import subprocess
import sys
from pathlib import Path


def conformance_dir() -> Path:
    env = os.environ.get("AIM65_CONFORMANCE")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[2] / "shared" / "conformance"


def cases(names=None) -> list[str]:
    d = conformance_dir()
    found = sorted(p.stem for p in d.glob("*.keys"))
    return [n for n in found if not names or n in names]


def run_case(name: str, machine: bool) -> tuple[str, str]:
    d = conformance_dir()
    keys = (d / f"{name}.keys").read_bytes().decode("latin-1")
    want = (d / f"{name}.out").read_bytes().decode("latin-1")
    if machine:
        proc = subprocess.run([sys.executable, "-m", "cli", "basic", "--keys", str(d / f"{name}.keys")],
                              capture_output=True)
        got = proc.stdout.decode("latin-1")
    else:
        from basic.build import basic_rom
        from basic.trapharness import run_keys
        got = run_keys(basic_rom().image, keys)
    return got, want


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    machine = "--machine" in argv
    names = [a for a in argv if not a.startswith("--")]
    failed = 0
    for name in cases(names):
        got, want = run_case(name, machine)
        if got == want:
            print(f"PASS {name}")
        else:
            failed += 1
            print(f"FAIL {name}")
            for line in difflib.unified_diff(want.splitlines(), got.splitlines(), "expected", "got",
                                             lineterm="", n=1):
                print("   ", repr(line))
    total = len(cases(names))
    print(f"{total - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
