"""The debugger: 6502-level and BASIC-level stepping, breakpoints and watches on a Machine.

    from aim65.machine import Machine
    from aim65.debugger import Debugger
    dbg = Debugger(Machine())
    dbg.break_at(0xE97A)          # OUTPUT
    stop = dbg.cont()             # -> Stop(reason="break", ...)
"""
from aim65.debugger.core import Breakpoint, Debugger, Stop, Watch

__all__ = ["Breakpoint", "Debugger", "Stop", "Watch"]
