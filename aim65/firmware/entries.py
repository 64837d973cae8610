"""The genuine AIM 65 monitor's documented entry points and RAM (monitor reference A11, A12).

Our monitor has every one of them at its genuine address with its genuine
contract, and so does a genuine monitor image: the front ends and the debugger
use these addresses to watch either firmware the same way (the key waits at
GETKY, the display stream at OUTDIS, the keyboard looks at RCHEK).
"""
from __future__ import annotations

ENTRY_POINTS: dict[str, int] = {
    "NMI": 0xE075, "IRQ": 0xE078, "NMIV3": 0xE07B, "RSET": 0xE0BF, "IRQV3": 0xE154,
    "START": 0xE182, "COMIN": 0xE1A1, "LOADTA": 0xE32F, "RBYTE": 0xE3FD, "DU11": 0xE50A,
    "DU13": 0xE520, "OUTCK": 0xE538, "OUTCK1": 0xE53B, "CHEKAR": 0xE54B, "CHEKA": 0xE54E,
    "DUMPTA": 0xE56F, "TOGTA1": 0xE6BD, "TOGTA2": 0xE6CB, "FROM": 0xE7A3, "TO": 0xE7A7,
    "KEP": 0xE7AF, "QM": 0xE7D4, "EQUAL": 0xE7D8, "PSLS": 0xE7DC, "PSL1": 0xE837,
    "BLANK2": 0xE83B, "BLANK": 0xE83E, "TTYTST": 0xE842, "WHEREI": 0xE848, "WHEREO": 0xE871,
    "INLOW": 0xE8F8, "LL": 0xE8FE, "OUTLOW": 0xE901, "RCHEK": 0xE907, "READ": 0xE93C,
    "RDRUB": 0xE95F, "KEPR": 0xE970, "REDOUT": 0xE973, "OUTPUT": 0xE97A, "INALL": 0xE993,
    "SEMI": 0xE9BA, "OUTALL": 0xE9BC, "CRLF": 0xE9F0, "CRLOW": 0xEA13, "CRCK": 0xEA24,
    "WRAX": 0xEA42, "NUMA": 0xEA46, "NOUT": 0xEA51, "RD2": 0xEA5D, "HEX": 0xEA7D,
    "PACK": 0xEA84, "ADDIN": 0xEAAE, "ADDNE": 0xEAB1, "MEMERR": 0xEB33, "CLR": 0xEB44,
    "CLRCK": 0xEB4D, "PCLLD": 0xEB56, "LDAY": 0xEB58, "SADDR": 0xEB78, "PHXY": 0xEB9E,
    "PLXY": 0xEBAC, "GETTTY": 0xEBDB, "DELAY": 0xEC0F, "DEHALF": 0xEC23, "GETKEY": 0xEC40,
    "GETKY": 0xEC43, "ROONEK": 0xECEF, "ONEKEY": 0xED05, "DEBKEY": 0xED2A, "TIBYTE": 0xED3B,
    "TIBY1": 0xED53, "TAISET": 0xEDEA, "GETTAP": 0xEE29, "OUTTTY": 0xEEA8, "OUTDP": 0xEEFC,
    "OUTDP1": 0xEF02, "OUTDIS": 0xEF05, "OUTPRI": 0xF000, "IPST": 0xF045, "IPSO": 0xF04A,
    "TOBYTE": 0xF18B, "TAOSET": 0xF21D, "OUTTAP": 0xF24A, "REGQ": 0xF461, "DISASM": 0xF46C,
    "EDIT": 0xF639, "REENTR": 0xF6CF, "TOPNO": 0xF8BC, "MREAD": 0xFAD0, "MNEENT": 0xFB9E,
    "CUREAD": 0xFE83, "RED1": 0xFE96,
}
"""Name -> address of every entry point programs may call (A11)."""

MONITOR_RAM: dict[str, int] = {
    "IRQV4": 0xA400, "NMIV2": 0xA402, "IRQV2": 0xA404, "DILINK": 0xA406, "TSPEED": 0xA408,
    "GAP": 0xA409, "NPUL": 0xA40A, "TIMG": 0xA40B, "REGF": 0xA40E, "DISFLG": 0xA40F,
    "BKFLG": 0xA410, "PRIFLG": 0xA411, "INFLG": 0xA412, "OUTFLG": 0xA413, "HISTP": 0xA414,
    "CURPO2": 0xA415, "CURPOS": 0xA416, "CNTH30": 0xA417, "CNTL30": 0xA418, "COUNT": 0xA419,
    "S1": 0xA41A, "ADDR": 0xA41C, "CKSUM": 0xA41E, "SAVPS": 0xA420, "SAVA": 0xA421,
    "SAVX": 0xA422, "SAVY": 0xA423, "SAVS": 0xA424, "SAVPC": 0xA425, "NAME": 0xA42E,
    "TAPIN": 0xA434, "TAPOUT": 0xA435, "TAPTR": 0xA436, "TAPTR2": 0xA437, "DIBUFF": 0xA438,
    "IBUFM": 0xA460, "ROLLFL": 0xA47F,
    "BKS": 0x0100, "UIN": 0x0108, "UOUT": 0x010A, "KEYF1": 0x010C, "KEYF2": 0x010F,
    "KEYF3": 0x0112,
}
"""Name -> address of the monitor's RAM variables (A12)."""

BASIC_COLD, BASIC_WARM, ASSEMBLER = 0xB000, 0xB003, 0xD000
MONITOR_ROM_START = 0xE000
PRIFLG_PRINTER_ON = 0x80

GETKY = ENTRY_POINTS["GETKY"]
RCHEK = ENTRY_POINTS["RCHEK"]
ROONEK = ENTRY_POINTS["ROONEK"]
DEBKEY = ENTRY_POINTS["DEBKEY"]
OUTDIS = ENTRY_POINTS["OUTDIS"]
PSLS = ENTRY_POINTS["PSLS"]
