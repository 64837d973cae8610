"""The sweep's table on disk: a CSV that grows row by row, read back to resume.

Rows are appended (and flushed) as results arrive, so an interrupted sweep
leaves every finished row in the file; a torn last line (the process killed in
the middle of a write) is cut off when the table is opened again. Opening an
existing table gives the keys (listing, pose as typed) already there, which a
resumed sweep leaves out, and checks that it was made with the same settings.
The Parquet copy is written from the whole CSV at the end (needs pyarrow).
"""
from __future__ import annotations

import csv
import os
from pathlib import Path

from thesis.sweep import COLUMN_TYPES, COLUMNS, SweepSettings

SETTING_COLUMNS = ("pps", "max_cycles", "engine", "printer")
class TableError(ValueError):
    """A path that cannot be the sweep's table (one line for the user)."""


def check_output_path(path: str) -> Path:
    """A writable place for the table: its folder exists; an existing file is a sweep table."""
    out = Path(path)
    if out.is_dir():
        raise TableError(f"{path} is a folder, not a table file")
    folder = out.parent if str(out.parent) else Path(".")
    if not folder.is_dir():
        raise TableError(f"no folder {folder} for the table {path}")
    if not os.access(folder, os.W_OK) or (out.exists() and not os.access(out, os.W_OK)):
        raise TableError(f"cannot write {path}")
    if out.exists() and out.stat().st_size:
        with open(out, newline="", encoding="utf-8") as f:
            header = f.readline().rstrip("\r\n").split(",")
        if header != list(COLUMNS):
            raise TableError(f"{path} exists and is not a sweep table of this version (use another --out)")
    return out


def _settings(values: dict) -> str:
    return (f"--pps {values['pps']:g} --max-cycles {values['max_cycles']} --engine {values['engine']}"
            + (" --printer" if values["printer"] else ""))


class SweepTable:
    """Open (or create) the table; `done` holds the keys already in it."""

    def __init__(self, path: str, settings: SweepSettings) -> None:
        self.path = check_output_path(path)
        self.settings = settings
        self.done: set = set()
        self.counts: dict = {}
        if self.path.exists() and self.path.stat().st_size:
            self._repair()
            self._read_existing()
            self._file = open(self.path, "a", newline="", encoding="utf-8")
            self._writer = csv.DictWriter(self._file, COLUMNS)
        else:
            self._file = open(self.path, "w", newline="", encoding="utf-8")
            self._writer = csv.DictWriter(self._file, COLUMNS)
            self._writer.writeheader()
            self._file.flush()

    def _repair(self) -> None:
        """Cut a torn last line (no newline at the end of the file)."""
        data = self.path.read_bytes()
        if not data.endswith(b"\n"):
            with open(self.path, "r+b") as f:
                f.truncate(data.rfind(b"\n") + 1)

    def _read_existing(self) -> None:
        wanted = {"pps": float(self.settings.pps), "max_cycles": self.settings.cycle_limit(),
                  "engine": self.settings.engine, "printer": self.settings.printer}
        for number, raw in enumerate(read_rows(self.path, convert=False), 2):
            try:
                if None in raw or None in raw.values():
                    raise ValueError("wrong number of fields")
                row = _convert(raw)
            except ValueError as exc:
                raise TableError(f"{self.path}:{number}: not a row of a sweep table ({exc})") from None
            made = {k: row[k] for k in SETTING_COLUMNS}
            if made != wanted:
                raise TableError(f"{self.path} was made with {_settings(made)}, not {_settings(wanted)}: "
                                 "resume with the same settings, or use another --out")
            self.done.add((row["program"], row["typed"]))
            self.counts[row["outcome"]] = self.counts.get(row["outcome"], 0) + 1

    def add(self, rows) -> None:
        for row in rows:
            self._writer.writerow(row)
            self.done.add((row["program"], row["typed"]))
            self.counts[row["outcome"]] = self.counts.get(row["outcome"], 0) + 1
        self._file.flush()
        os.fsync(self._file.fileno())

    def close(self) -> None:
        self._file.close()


def _convert(row: dict) -> dict:
    out = {}
    for key, value in row.items():
        kind = COLUMN_TYPES.get(key, str)
        if kind is str:
            out[key] = value
        elif value == "" or value is None:
            out[key] = None
        elif kind is bool:
            out[key] = value == "True"
        else:
            out[key] = kind(value)
    return out


def read_rows(path, convert: bool = True) -> list[dict]:
    """The table's rows (numbers as numbers with convert)."""
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    return [_convert(r) for r in rows] if convert else rows


def write_parquet(csv_path, parquet_path) -> bool:
    """The whole table as Parquet; False when pyarrow is not installed."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return False
    rows = read_rows(csv_path)
    kinds = {str: pa.string(), float: pa.float64(), int: pa.int64(), bool: pa.bool_()}
    columns = {name: pa.array([r[name] for r in rows], type=kinds[kind])
               for name, kind in COLUMN_TYPES.items()}
    pq.write_table(pa.table(columns), parquet_path)
    return True
