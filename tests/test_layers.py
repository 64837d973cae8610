"""The layers: packages import downward only, and no module imports itself round a cycle.

    aim65        the machine (core, devices, firmware, board, machine, front ends, debugger)
    basic        our BASIC's host side           -> aim65
    peripherals  the robot's hardware             -> aim65
    thesis       the thesis application           -> aim65, basic, peripherals
    cli          the `aim65` command              -> everything

Imports are read from the source (inside functions too), so a lazy import counts.
"""
import ast
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PACKAGES = ("aim65", "basic", "peripherals", "thesis", "cli")
ALLOWED = {
    "aim65": set(),
    "basic": {"aim65"},
    "peripherals": {"aim65"},
    "thesis": {"aim65", "basic", "peripherals"},
    "cli": {"aim65", "basic", "peripherals", "thesis"},
}


def modules() -> dict[str, Path]:
    found = {}
    for package in PACKAGES:
        for path in (REPO / package).rglob("*.py"):
            parts = path.relative_to(REPO).with_suffix("").parts
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            found[name] = path
    return found


def imports_of(path: Path, name: str, known: dict) -> set[str]:
    """The project modules a module imports (the most specific known name of each)."""
    tree = ast.parse(path.read_text(), str(path))
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    wanted = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            wanted.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[:len(parts) - node.level + 1] + [base]).strip(".")
            for alias in node.names:
                wanted.add(f"{base}.{alias.name}" if f"{base}.{alias.name}" in known else base)
    result = set()
    for target in wanted:
        while target and target not in known:
            target = target.rpartition(".")[0]
        if target and target != name:
            result.add(target)
    return result


def graph() -> dict[str, set[str]]:
    known = modules()
    return {name: imports_of(path, name, known) for name, path in known.items()}


def test_packages_import_downward_only():
    wrong = []
    for module, targets in graph().items():
        top = module.split(".")[0]
        for target in targets:
            other = target.split(".")[0]
            if other != top and other not in ALLOWED[top]:
                wrong.append(f"{module} -> {target}")
    assert not wrong


def test_no_module_imports_itself_round_a_cycle():
    edges = graph()
    state: dict[str, int] = {}
    cycles = []

    def visit(module, path):
        state[module] = 1
        for target in sorted(edges.get(module, ())):
            if state.get(target) == 1:
                cycles.append(" -> ".join(path[path.index(target):] + [target]))
            elif target not in state:
                visit(target, path + [target])
        state[module] = 2

    for module in sorted(edges):
        if module not in state:
            visit(module, [module])
    # a package's __init__ that re-exports a submodule is not a cycle of behaviour
    cycles = [c for c in cycles if not all(part.count(".") == 0 or part.endswith("__init__") for part in
                                           c.split(" -> "))]
    assert not cycles


def test_the_machine_imports_without_the_robot_the_thesis_basic_or_plotting():
    code = ("import sys, aim65.machine, aim65.frontend.scripted, aim65.debugger.console; "
            "print(sorted({m.split('.')[0] for m in sys.modules} & "
            "{'peripherals', 'thesis', 'basic', 'cli', 'matplotlib'}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, check=True)
    assert out.stdout.strip() == "[]"
