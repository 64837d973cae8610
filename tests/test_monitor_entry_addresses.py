"""Every documented entry point of the monitor (reference A11) is at its genuine address
in our ROM: the assembler's map has the label there. (The register contracts are tested
routine by routine in tests/test_monitor_core_entries.py, test_monitor_objects.py and the
other part tests.)"""
from aim65.firmware import monitor_rom
from aim65.firmware.entries import ENTRY_POINTS


def test_every_entry_point_is_at_its_genuine_address():
    labels = monitor_rom().labels
    misplaced = {name: (f"${addr:04X}", labels.get(name)) for name, addr in ENTRY_POINTS.items()
                 if labels.get(name) != addr}
    assert misplaced == {}


def test_the_vectors_lead_to_the_nmi_reset_and_irq_entries():
    rom = monitor_rom()
    image = rom.image
    vectors = [image[0x1FFA + 2 * i] | image[0x1FFB + 2 * i] << 8 for i in range(3)]
    assert vectors == [ENTRY_POINTS["NMI"], ENTRY_POINTS["RSET"], ENTRY_POINTS["IRQ"]]
