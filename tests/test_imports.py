"""The bench's modules import one another without a cycle, counting the imports inside functions too
(a deferred import hides a cycle from Python, not from the reader); so do the modules of each Rust
crate, where a module may use its ancestors (a parent holds what its children share) but two modules
never use each other through any path."""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BENCH = ROOT / "bench"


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


# --- Rust modules -------------------------------------------------------------------------------

PATH = re.compile(r"\b((?:crate|super|self)(?:::(?:\w+|\{[^;]*?\}))+)")
"""A path that starts at the crate, a parent or the module itself, braces of a `use` tree included."""


def rust_modules(src: Path) -> dict[tuple[str, ...], Path]:
    """The file modules of a crate's `src`: `lib.rs` is `()`, `a/b.rs` and `a/b/mod.rs` are `("a", "b")`."""
    modules = {}
    for path in src.rglob("*.rs"):
        parts = path.relative_to(src).with_suffix("").parts
        if parts[-1] in ("lib", "mod", "main"):
            parts = parts[:-1]
        modules[parts] = path
    return modules


def expand(path: str) -> list[list[str]]:
    """The paths of a `use` tree, `super::{a::b, c}` → `[super, a, b]`, `[super, c]`."""
    head, _, rest = path.partition("{")
    prefix = [p for p in head.split("::") if p]
    if not rest:
        return [prefix]
    inner, depth, part, parts = rest[:-1], 0, "", []
    for ch in inner:
        depth += ch == "{"
        depth -= ch == "}"
        if ch == "," and depth == 0:
            parts.append(part)
            part = ""
        else:
            part += ch
    parts.append(part)
    return [prefix + sub for p in parts if p.strip() for sub in expand(p.strip())]


def without_tests_and_comments(text: str) -> str:
    """The source without `//` comments and without the inline `#[cfg(test)] mod tests { ... }`."""
    text = re.sub(r"//[^\n]*", "", text)
    cut = re.search(r"#\[cfg\(test\)\]\s*mod \w+ \{", text)
    return text[:cut.start()] if cut else text


def rust_graph(src: Path) -> dict[str, set[str]]:
    """For each file module of the crate, the other modules it uses that are not its ancestors."""
    modules = rust_modules(src)
    graph: dict[str, set[str]] = {}
    for module, path in modules.items():
        targets = set()
        for match in PATH.finditer(without_tests_and_comments(path.read_text())):
            for parts in expand(re.sub(r"\s+", "", match[1])):
                at = list(module)
                for i, part in enumerate(parts):
                    if part == "crate" and i == 0:
                        at = []
                    elif part == "super":
                        at = at[:-1]
                    elif part != "self":
                        at.append(part)
                while tuple(at) not in modules:
                    at.pop()
                target = tuple(at)
                if target != module and target != module[:len(target)]:
                    targets.add("::".join(target))
        graph["::".join(module)] = targets
    return graph


def test_no_rust_crate_has_a_module_cycle():
    crates = sorted(p.parent for p in (ROOT / "fmu").glob("*/src"))
    assert crates, "no crates found"
    found = {crate.name: cycles(rust_graph(crate / "src")) for crate in crates}
    assert {name: c for name, c in found.items() if c} == {}


def test_the_rust_graph_sees_a_use_tree_and_ignores_the_ancestors(tmp_path):
    src = tmp_path / "src"
    (src / "rbf" / "kernel").mkdir(parents=True)
    (src / "lib.rs").write_text("mod rbf;\n")
    (src / "rbf" / "mod.rs").write_text("pub use kernel::Kernel;\npub struct Factors;\n")
    (src / "rbf" / "deferred.rs").write_text("use super::{kernel::Kernel, Factors};\n")
    (src / "rbf" / "kernel" / "mod.rs").write_text("use super::{deferred::MAX, Factors};\n"
                                                   "#[cfg(test)]\nmod tests {\n    use crate::rbf::deferred;\n}\n")
    graph = rust_graph(src)
    assert graph == {"": set(), "rbf": set(), "rbf::deferred": {"rbf::kernel"}, "rbf::kernel": {"rbf::deferred"}}
    assert cycles(graph) == [["rbf::deferred", "rbf::kernel", "rbf::deferred"]]
