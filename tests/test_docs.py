"""The docs say what the code does: the memory map in docs/machine.md is MEMORY_MAP."""
import re
from pathlib import Path

from aim65.board import MEMORY_MAP

DOCS = Path(__file__).resolve().parents[1] / "docs"
ROW = re.compile(r"^\| \$([0-9A-F]{4})-\$([0-9A-F]{4}) \| (\w+) \|")


def test_the_memory_map_in_the_docs_is_the_table_the_bus_is_built_from():
    text = (DOCS / "machine.md").read_text()
    section = text.split("## Memory map", 1)[1].split("\n## ", 1)[0]
    rows = [(int(m[1], 16), int(m[2], 16), m[3]) for m in map(ROW.match, section.splitlines()) if m]
    assert rows == [(e.start, e.end, e.what) for e in MEMORY_MAP]


def test_every_doc_page_the_readme_names_exists():
    readme = (DOCS.parent / "README.md").read_text()
    for name in re.findall(r"docs/([\w-]+\.md)", readme):
        assert (DOCS / name).is_file(), name
