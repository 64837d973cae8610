"""The full-screen front panel (Textual): app.py the screen, widgets.py its parts,
model.py the machine's thread and the snapshots it publishes."""
