"""Build our AIM 65 monitor ROM ($E000-$FFFF) from aim65/firmware/*.oph with Ophis (cached)."""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from aim65.firmware.assemble import Rom, assemble

SRC = Path(__file__).resolve().parent
NEW_SRC = SRC / "monitor"
ORIGIN = 0xE000
SIZE = 0x2000


@lru_cache(maxsize=1)
def monitor_rom() -> Rom:
    """The assembled monitor ROM and its label map."""
    return assemble(SRC, "monitor.oph", ORIGIN, SIZE, "monitor")


@lru_cache(maxsize=1)
def new_monitor_rom() -> Rom:
    """The monitor being rewritten to the genuine command set (aim65/firmware/monitor/)."""
    return assemble(NEW_SRC, "monitor.oph", ORIGIN, SIZE, "newmonitor")


if __name__ == "__main__":
    rom = monitor_rom()
    free = rom.labels["CUREAD"] - rom.labels["CODE_END"] if "CODE_END" in rom.labels else 0
    print(f"monitor ROM: {len(rom.image)} bytes at ${ORIGIN:04X}, {free} bytes free before CUREAD")
