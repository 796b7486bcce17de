"""The bench's modules import one another without a cycle, counting the imports inside functions too
(a deferred import hides a cycle from Python, not from the reader)."""

from __future__ import annotations

import ast
from pathlib import Path

BENCH = Path(__file__).resolve().parent.parent / "bench"


def bench_imports(path: Path, modules: set[str]) -> set[str]:
    """The bench modules that the source of `path` imports anywhere in it."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.ImportFrom) and (node.level == 1 or (node.module or "").split(".")[0] == "bench"):
            parts = (node.module or "").split(".")[0 if node.level == 1 else 1:]
            found |= {parts[0]} if parts and parts[0] else {alias.name for alias in node.names}
        elif isinstance(node, ast.Import):
            found |= {alias.name.split(".")[1] for alias in node.names if alias.name.startswith("bench.")}
    return found & modules


def import_graph() -> dict[str, set[str]]:
    modules = {p.stem for p in BENCH.glob("*.py")}
    return {p.stem: bench_imports(p, modules) for p in BENCH.glob("*.py")}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """One cycle through each module that lies on a cycle (depth-first search), each as the path back to its start."""
    found, state = [], {}

    def visit(module: str, path: list[str]) -> None:
        state[module] = "open"
        for target in sorted(graph[module]):
            if state.get(target) == "open":
                found.append([*path[path.index(target):], target])
            elif target not in state:
                visit(target, [*path, target])
        state[module] = "done"

    for module in sorted(graph):
        if module not in state:
            visit(module, [module])
    return found


def test_the_bench_has_no_import_cycle():
    assert cycles(import_graph()) == []


def test_the_cycle_search_finds_a_cycle():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c", "a"]]
    assert cycles({"a": {"a"}}) == [["a", "a"]]


def test_the_leaf_modules_import_no_bench_module():
    """The FMU registry and the paths: every module may import them."""
    graph = import_graph()
    assert graph["models"] == set() and graph["paths"] == set()
