"""The debugger: 6502-level and BASIC-level stepping, checkpoints and events on a Machine.

    from aim65.machine import Machine
    from aim65.debugger import Debugger
    dbg = Debugger(Machine())
    dbg.break_at(0xE97A)          # OUTPUT
    stop = dbg.cont()             # -> Stop(reason="break", ...)

The parts, one concern each (as VICE's monitor is split):
expressions.py  the one expression language (conditions, print, value arguments)
checkpoints.py  checkpoints (exec/load/store), event points, BASIC line points
engine.py       run control: step, next, finish, until, continue, bstep
disasm.py       disassembly with the documented names and our ROMs' labels
registers.py    the CPU registers shown and set
memory.py       memory dumps and fills, what decodes at an address
(basic/debugview.py: the BASIC view, BASIC's program, current line and variables read from RAM)
console.py      the command prompt (cmd.Cmd): commands, help, completion
"""
from aim65.debugger.checkpoints import Checkpoint, EventPoint, LinePoint
from aim65.debugger.engine import Debugger, Stop
from aim65.debugger.expressions import Expression, ExpressionError

__all__ = ["Checkpoint", "Debugger", "EventPoint", "Expression", "ExpressionError", "LinePoint", "Stop"]
