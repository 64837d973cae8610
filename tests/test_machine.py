"""The machine: wiring, the run loop, IRQs, stop reasons, and step() matching run()."""
import pytest
from rigs import KEY_ECHO, assemble_monitor

from aim65.config import MachineConfig
from aim65.machine import Machine

# T1 free-running every 258 cycles with its IRQ enabled; the handler counts in $11
T1_IRQ = """
    ldx #$ff
    txs
    lda #$40
    sta VIA+$0b
    lda #$c0
    sta VIA+$0e
    lda #$00
    sta VIA+$04
    lda #$01
    sta VIA+$05
    cli
spin:
    inc $10
    jmp spin
irq:
    pha
    lda VIA+$04          ; clears IFR6: the line drops
    inc $11
    pla
    rti
"""

# T1 one-shot times out while I = 1; the IRQ must still be taken after CLI
HELD_IRQ = """
    ldx #$ff
    txs
    sei
    lda #$c0
    sta VIA+$0e
    lda #$05
    sta VIA+$04
    lda #$00
    sta VIA+$05
    ldy #$00
delay:
    dey
    bne delay
    cli
spin:
    inc $10
    jmp spin
irq:
    pha
    lda VIA+$04
    inc $11
    pla
    rti
"""


def machine_with(code, irq=False):
    return Machine(MachineConfig().with_rom('Z23+Z22', assemble_monitor(code, irq=irq)))


def test_reset_enters_through_the_vector_and_runs_to_a_key_wait():
    m = machine_with(KEY_ECHO)
    assert m.cpu.pc == 0xE000
    assert m.run(100_000) == "keywait"
    m.type("AB")
    assert m.run(1_000_000) == "keywait"
    assert m.transcript == "AB"


def test_cycle_limit_stops_at_the_first_instruction_boundary_past_it():
    m = machine_with(T1_IRQ, irq=True)
    start = m.cycles
    assert m.run(5000) == "limit"
    assert start + 5000 <= m.cycles < start + 5000 + 7


def test_free_running_timer_interrupts_are_taken():
    m = machine_with(T1_IRQ, irq=True)
    m.run(18_000)
    assert 18_000 // 258 - 2 <= m.peek(0x11) <= 18_000 // 258
    assert m.peek(0x10) != 0                # the main loop runs too


def test_irq_held_while_masked_is_taken_after_cli():
    m = machine_with(HELD_IRQ, irq=True)
    m.run(50_000)
    assert m.peek(0x11) == 1


def test_step_reaches_the_same_state_as_run():
    a = machine_with(T1_IRQ, irq=True)
    b = machine_with(T1_IRQ, irq=True)
    limit = a.cycles + 20_000
    a.run(20_000)
    while b.cycles < limit:
        b.step()
    assert a.cycles == b.cycles
    for reg in ("pc", "a", "x", "y", "sp", "p"):
        assert getattr(a.cpu, reg) == getattr(b.cpu, reg), reg
    assert a.bus.ram[:0x200] == b.bus.ram[:0x200]


def test_step_reports_a_key_wait():
    m = machine_with(KEY_ECHO)
    reasons = {m.step() for _ in range(40)}
    assert "keywait" in reasons


def test_breakpoint_stops_the_run():
    m = machine_with(T1_IRQ, irq=True)
    spin = 0xE018                           # after 24 bytes of set-up
    m.breakpoints.add(spin)
    assert m.run(10_000) == "breakpoint"
    assert m.cpu.pc == spin
    assert m.run(10_000) == "breakpoint"    # once round the loop
    assert m.cpu.pc == spin


def test_undefined_opcodes_still_move_time_on():
    m = machine_with("    jmp $0300\n")
    m.poke(0x0300, 0x02)                    # a KIL opcode; py65 skips it
    m.poke(0x0301, 0x4C)
    m.poke(0x0302, 0x00)
    m.poke(0x0303, 0x03)                    # JMP $0300
    assert m.run(1000) == "limit"


def test_memory_map_and_device_mirrors():
    m = machine_with(KEY_ECHO)
    assert m.bus[0x2000] == 0xFF            # open bus above 4 KiB
    assert m.bus[0xD123] == 0xFF            # the empty socket
    m.bus[0x2000] = 0x12                    # writes there are lost
    assert m.peek(0x2000) == 0xFF
    m.bus[0xA3F3] = 0xFF                    # user VIA DDRA through its last mirror
    assert m.user_via.state()["DDRA"] == 0xFF
    assert m.bus[0xA800] & 0x48 == 0x48     # system VIA: PB3 (keyboard) and PB6 (TTY idle) high
    m.bus[0xA400] = 0x5A                    # RIOT RAM
    assert m.peek(0xA400) == 0x5A and m.bus.ram[0xA400] == 0x5A
    assert m.bus[0xA4A0] == 0xFF            # nothing between the RIOT and the host port
    assert m.bus[0xA5FF] == 0xFF
    m.bus[0xE000] = 0x12                    # ROM is write-protected
    assert m.peek(0xE000) == 0xA2


def test_riot_ram_keeps_its_bytes_through_a_reset_and_beside_the_registers():
    m = machine_with(KEY_ECHO)
    for i in range(128):
        m.bus[0xA400 + i] = i ^ 0x5A
    m.bus[0xA480] = 0x12                    # the RIOT's registers do not touch its RAM
    m.reset()
    assert [m.bus[0xA400 + i] for i in range(128)] == [i ^ 0x5A for i in range(128)]


def test_ram_and_riot_ram_hold_zero_at_power_up():
    m = machine_with(KEY_ECHO)
    assert all(m.peek(a) == 0 for a in range(0x0000, 0x1000, 0x55))
    assert all(m.peek(a) == 0 for a in range(0xA400, 0xA480))


# a routine built in RIOT RAM and called there, as the genuine monitor does ($A427)
RIOT_RAM_CODE = """
    ldx #$ff
    txs
    ldx #$05
copy:
    lda routine,x
    sta $a427,x
    dex
    bpl copy
    jsr $a427
    sta $10
hang:
    jmp hang
routine:
    lda $0300           ; 3 bytes: the operand must be fetched from RIOT RAM too
    eor #$ff
    rts
"""


def test_code_runs_from_riot_ram_with_its_operands():
    m = machine_with(RIOT_RAM_CODE)
    m.poke(0x0300, 0x3C)
    m.run(2_000)
    assert m.peek(0x10) == 0xC3


# the NMI handler counts the instructions traced below $A000 while the switch is on STEP
STEP_COUNTER = """
    ldx #$ff
    txs
    ldx #$02
copy:
    lda user,x
    sta $0300,x
    dex
    bpl copy
    jmp $0300
user:
    inx                 ; $0300
    jmp $0300           ; (3 bytes, copied only the first: overwritten below)
nmi:
    inc $10
    rti
"""


def test_the_step_switch_gives_an_nmi_after_every_instruction_below_a000():
    m = Machine(MachineConfig().with_rom("Z23+Z22", assemble_monitor(STEP_COUNTER, nmi=True)))
    for addr, byte in zip(range(0x0300, 0x0304), (0xE8, 0x4C, 0x00, 0x03)):    # INX; JMP $0300
        m.poke(addr, byte)
    m.run(500)
    assert m.peek(0x10) == 0                 # RUN: no NMI
    m.step_switch = True
    x_before = m.cpu.x
    m.run(2_000)
    counted = m.peek(0x10)
    assert counted > 50
    # each NMI follows exactly one user instruction: INX and JMP alternate
    assert abs(counted - 2 * ((m.cpu.x - x_before) & 0xFF)) <= 1


# a BRK below $A000 on STEP goes through the NMI vector, with B set in the pushed status
STEP_BRK = """
    ldx #$ff
    txs
    lda #$00
    sta $0300           ; BRK at $0300
    jmp $0300
nmi:
    pla
    sta $10             ; the pushed P
    pla
    sta $11             ; the pushed PC, low
    pla
    sta $12
hang:
    jmp hang
irq:
    lda #$ee
    sta $13
    jmp irq
"""


def test_a_brk_on_step_is_taken_through_the_nmi_vector():
    m = Machine(MachineConfig(step=True).with_rom("Z23+Z22", assemble_monitor(STEP_BRK, nmi=True, irq=True)))
    m.run(1_000)
    assert m.peek(0x13) == 0                 # not the IRQ vector
    assert m.peek(0x10) & 0x10               # B set
    assert m.peek(0x11) | m.peek(0x12) << 8 == 0x0302


def test_a_fetch_from_open_bus_stops_a_scripted_run():
    m = machine_with("    jmp $d000\n")
    m.set_stop_on_open_bus(True)
    assert m.run(1_000) == "no memory at D000"
    assert m.cpu.pc == 0xD000


def test_a_fetch_hook_runs_before_the_instruction_and_can_hold_it():
    m = machine_with(KEY_ECHO)
    seen = []

    def hook(pc):
        seen.append((pc, m.cycles))
        return len(seen) == 1                # the first time: do not execute
    m.add_fetch_hook(0xE002, hook)
    m.run(50)
    assert seen[0][0] == 0xE002 and len(seen) == 2 and seen[0][1] == seen[1][1]
    m.remove_fetch_hook(0xE002, hook)
    assert 0xE002 not in m._hooks


def test_peek_has_no_side_effects_on_a_timer_flag():
    m = machine_with(HELD_IRQ.replace("    cli\n", "    nop\n"), irq=True)
    m.run(50_000)
    assert m.peek(0xA00D) & 0x40
    m.peek(0xA004)
    assert m.peek(0xA00D) & 0x40
    m.bus[0xA004]
    assert not m.peek(0xA00D) & 0x40


def test_rom_sizes_and_places_are_checked():
    from aim65.config import ConfigError
    with pytest.raises(ConfigError):
        MachineConfig().with_rom("Z26", bytes(100)).validate()
    with pytest.raises(ConfigError):
        MachineConfig().with_rom("Z24", bytes(0x1000)).with_rom("$D000", bytes(0x100)).validate()
    with pytest.raises(ConfigError):
        MachineConfig().with_rom("$0800", bytes(0x100)).validate()    # inside the RAM
    MachineConfig().with_rom("$4000", bytes(0x800)).validate()


def test_our_basic_fills_the_genuine_8k_rom_and_leaves_the_d000_socket_empty():
    from basic.build import basic_rom
    from basic.session import machine_with_basic
    image = basic_rom().image
    assert len(image) == 0x2000
    m = machine_with_basic()
    assert [m.peek(0xB000 + i) for i in range(0, 0x2000, 0x101)] == list(image[::0x101])
    assert m.peek(0xD000) == 0xFF and m.peek(0xDFFF) == 0xFF   # the empty socket: open bus


def test_our_monitor_boots_to_its_prompt():
    m = Machine()
    assert m.run(5_000_000) == "keywait"
    assert "ROCKWELL AIM 65" in m.transcript
    assert m.labels                         # the monitor's label map, for the debugger
    assert m.cpu.pc >= 0xE000


def test_cpu_fast_paths_match_py65_for_every_opcode():
    """Our CPU subclass against py65's own MPU on random states, one instruction each."""
    import random

    from py65.devices.mpu6502 import MPU

    from aim65.core.bus import Bus, Region
    from aim65.core.cpu import CPU

    rng = random.Random(6502)
    base = list(rng.randbytes(0x10000))
    opcodes = [op for op in range(256) if MPU.disassemble[op][0] != "???"]
    for plain in (False, True):
        for op in opcodes:
            for _ in range(4):
                image = base[:]
                pc = rng.randrange(0x0200, 0x9000)
                image[pc] = op
                ref_mem = image + [image[0]]
                ref = MPU(memory=ref_mem, pc=pc)
                bus = Bus()
                bus.map(Region(0, 0xFFFF, "ram"))
                bus.ram[:0x10000] = image
                ours = CPU(bus)
                ours.set_plain_access(plain)
                ours.pc = pc
                for cpu in (ref, ours):
                    cpu.a, cpu.x, cpu.y = rng.randrange(256), rng.randrange(256), rng.randrange(256)
                    cpu.sp, cpu.p = rng.randrange(256), rng.randrange(256) | 0x30
                    # same random registers on both
                    if cpu is ref:
                        regs = (cpu.a, cpu.x, cpu.y, cpu.sp, cpu.p)
                    else:
                        cpu.a, cpu.x, cpu.y, cpu.sp, cpu.p = regs
                ref.step()
                ours.step()
                name = f"{op:02X} {MPU.disassemble[op][0]} {MPU.disassemble[op][1]} plain={plain}"
                assert (ours.a, ours.x, ours.y, ours.sp, ours.p, ours.pc) == \
                    (ref.a, ref.x, ref.y, ref.sp, ref.p, ref.pc), name
                assert ours.processorCycles == ref.processorCycles, name
                assert bus.ram[:0x10000] == ref_mem[:0x10000], name


def test_hooks_on_page_zero_see_every_access():
    """A debugger's watch hooks page 0: the zero-page fast paths must step aside."""
    m = machine_with(T1_IRQ, irq=True)
    seen = []

    def writer(addr, value):
        seen.append(addr)
        m.bus.ram[addr] = value
    m.bus.writers[0] = writer
    m.run(2000)
    assert 0x10 in seen                     # INC $10 in the main loop
    m.bus.writers[0] = None
    seen.clear()
    m.run(2000)
    assert not seen
