"""The CPU's registers as the debugger shows and sets them."""
from __future__ import annotations

FLAG_LETTERS = "NV-BDIZC"
WIDTHS = {"A": 0xFF, "X": 0xFF, "Y": 0xFF, "SP": 0xFF, "P": 0xFF, "PC": 0xFFFF}


def flags_text(p: int) -> str:
    """P as letters, a dot for each clear flag: `N.-B.IZC`."""
    return "".join(f if p & (0x80 >> i) else "." for i, f in enumerate(FLAG_LETTERS))


def registers_line(cpu) -> str:
    return (f"PC={cpu.pc:04X} A={cpu.a:02X} X={cpu.x:02X} Y={cpu.y:02X} SP={cpu.sp:02X} "
            f"P={cpu.p:02X} {flags_text(cpu.p)}")


def set_register(cpu, name: str, value: int) -> None:
    """Set A X Y SP (or S) P or PC; a value too wide for the register is refused."""
    reg = name.upper()
    if reg == "S":
        reg = "SP"
    if reg not in WIDTHS:
        raise ValueError(f"unknown register {name!r}: A X Y SP P PC")
    if not 0 <= value <= WIDTHS[reg]:
        raise ValueError(f"{reg} takes ${WIDTHS[reg]:X} at most, not ${value:X}" if value >= 0
                         else f"{reg} cannot be negative")
    setattr(cpu, {"SP": "sp", "PC": "pc"}.get(reg, reg.lower()), value)
