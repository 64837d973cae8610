"""A person's typist on the whole machine (our monitor and BASIC, the printer on): keys go
down when the firmware looks for one, in the order typed; F1 breaks a program whatever
it is doing."""
from aim65.machine import Machine
from aim65.typist import HUMAN_HOLD, HumanTypist
from basic.session import boot_basic, machine_with_basic


def run_until(machine, done, limit=60_000_000, slice_cycles=200_000):
    start = machine.cycles
    while machine.cycles - start < limit:
        machine.run(slice_cycles)
        if done():
            return True
    return False


def basic_with_a_person(program: str):
    m = machine_with_basic()
    boot_basic(m, program=program)
    typist = HumanTypist(m, stop_at_keywait=False)
    m.use_typist(typist)
    return m, typist


def test_f1_stops_a_program_that_prints_on_the_printer_every_statement():
    m, typist = basic_with_a_person("10 I=I+1:PRINT I:GOTO 10\n")
    m.type("RUN\n")
    assert run_until(m, lambda: m.transcript.count("\n") > 12)      # a few lines printed
    assert m.printer.lines                                           # on the printer too
    m.type("[")
    assert run_until(m, lambda: "BREAK IN  10" in m.transcript, limit=5_000_000)
    # the break took F1 itself: the next key typed is not swallowed
    m.type("PRINT 7\n")
    assert run_until(m, lambda: m.transcript.endswith("PRINT 7\n 7 \n\n"), limit=10_000_000)


def test_f1_stops_a_two_line_loop_at_the_first_press():
    m, typist = basic_with_a_person("10 I=I+1:PRINT I\n20 GOTO 10\n")
    m.type("RUN\n")
    assert run_until(m, lambda: m.transcript.count("\n") > 8)
    m.type("[")
    assert run_until(m, lambda: "\n BREAK IN  " in m.transcript, limit=5_000_000)
    assert m.transcript.count("BREAK") == 1


def test_keys_typed_fast_go_in_in_the_order_typed():
    m, typist = basic_with_a_person("")
    m.type('PRINT "[X]"\n')
    assert run_until(m, lambda: m.transcript.endswith('PRINT "[X]"\n[X]\n\n'), limit=20_000_000)


def test_a_program_reading_the_matrix_itself_sees_a_key_typed_while_it_runs():
    m = Machine()
    assert m.run(5_000_000) == "keywait"
    typist = HumanTypist(m, stop_at_keywait=False)
    m.use_typist(typist)
    # at $0200: PA7 low alone, read the rows until PB7 (F1) is low, count at $10
    program = [0xA9, 0xFF, 0x8D, 0x81, 0xA4,             # lda #$ff / sta DDRA2
               0xA9, 0x7F, 0x8D, 0x80, 0xA4,             # poll: lda #$7f / sta DRA2
               0xAD, 0x82, 0xA4, 0x30, 0xF6,             # lda DRB2 / bmi poll
               0xE6, 0x10, 0x4C, 0x05, 0x02]             # inc $10 / jmp poll
    for i, b in enumerate(program):
        m.poke(0x200 + i, b)
    m.poke(0x10, 0)
    m.jump(0x200)
    m.run(100_000)
    m.type("[")
    m.run(10_000)
    assert m.peek(0x10) > 0 and m.keyboard.pressed              # down at the program's first look
    m.run(HUMAN_HOLD)
    assert not m.keyboard.pressed                                # and up again after a person's hold
