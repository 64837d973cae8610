"""Our AIM 65 monitor firmware: Ophis sources and their build (monitor_rom())."""
from aim65.firmware.build import monitor_rom

__all__ = ["monitor_rom"]
