"""The manual cites only what exists: every relative link and every repository path in README.md and
docs/*.md names a file or folder of the repository, and a `path::name` a function in it.

A backticked path is checked when it starts at a top-level entry of the repository (`fmu/gann/src/x.rs`,
`tests/test_y.py`, `studies/`), with `*` and `<placeholder>` matching any name; a partial path (`src/lib.rs`,
`kernel/avx2.rs`) or a bare source file name (`negative_control.rs`) must be the end of some repository
path. Outside backticks, the paths that start at a top-level folder (docs/model.md) are checked too. Paths
below `build/`, `target/` and `results/` are outputs, and `/absolute` ones are not the repository's.
"""

from __future__ import annotations

import fnmatch
import re
import subprocess
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
OUTPUTS = ("build/", "target/", "results/", "./")
SOURCE_SUFFIXES = (".rs", ".py", ".c", ".h", ".toml", ".sh", ".def")
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
CODE = re.compile(r"`([^`\s]+)`")


@cache
def repository_files() -> tuple[str, ...]:
    """The repository's files (tracked, and new ones not ignored), relative to its root."""
    out = subprocess.run(["git", "-C", str(ROOT), "ls-files", "--cached", "--others", "--exclude-standard"],
                         capture_output=True, text=True, check=True).stdout
    return tuple(sorted({line for line in out.splitlines() if (ROOT / line).exists()}))


@cache
def repository_paths() -> frozenset[str]:
    """Every file and folder of the repository."""
    found = set()
    for f in repository_files():
        parts = f.split("/")
        found.update("/".join(parts[:k]) for k in range(1, len(parts) + 1))
    return frozenset(found)


def top_level() -> set[str]:
    return {p for p in repository_paths() if "/" not in p}


def is_repository_path(path: str) -> bool:
    """Whether a backticked `path` (without `::name`) names a path of the repository (see the module docstring)."""
    first = path.split("/")[0]
    if not path or path.startswith((*OUTPUTS, "/")):
        return False
    if first in top_level():
        return "/" in path or path.endswith(SOURCE_SUFFIXES)
    if "/" in path:
        folders = {part for p in repository_paths() for part in p.split("/")[:-1]}
        return first in folders and re.fullmatch(r"[\w./*<>-]+", path) is not None
    return path.endswith(SOURCE_SUFFIXES) and re.fullmatch(r"[\w.-]+", path) is not None


def cited_paths(text: str) -> list[str]:
    """The repository paths that `text` cites: backticked, or outside backticks from a top-level folder on."""
    out = [token for token in CODE.findall(text) if is_repository_path(token.split("::")[0].rstrip("/"))]
    folders = "|".join(re.escape(p) for p in sorted(top_level()) if (ROOT / p).is_dir())
    out += re.findall(rf"(?<![\w/.`-])(?:{folders})/[\w./*<>-]*[\w*>]", CODE.sub(" ", text))
    return out


def missing_path(token: str) -> str | None:
    """Why the cited `token` (`path` or `path::name`) does not exist, or None."""
    path, _, name = token.partition("::")
    path = path.rstrip("/")
    pattern = re.sub(r"<[^>]+>", "*", path)
    anchored = path.split("/")[0] in top_level()
    candidates = [p for p in repository_paths()
                  if fnmatch.fnmatchcase(p, pattern) or (not anchored and fnmatch.fnmatchcase(p, f"*/{pattern}"))]
    if not candidates:
        return "no such file or folder"
    if name:
        definition = re.compile(rf"^\s*(?:pub(?:\([\w:]+\))?\s+)?(?:(?:const|async|unsafe|extern \"C\")\s+)*(?:def|fn|class|struct|enum|trait)\s+{re.escape(name)}\b", re.MULTILINE)
        if not any((ROOT / c).is_file() and definition.search((ROOT / c).read_text(errors="replace"))
                   for c in candidates):
            return f"no definition of {name} in {', '.join(sorted(candidates))}"
    return None


def links(doc: Path) -> list[str]:
    """The relative link targets of the markdown file `doc`, without their #fragment."""
    targets = []
    for target in LINK.findall(doc.read_text()):
        if re.match(r"[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
            continue
        targets.append(target.split("#")[0])
    return targets


@pytest.mark.parametrize("doc", DOCS, ids=[d.name for d in DOCS])
def test_every_relative_link_names_a_file(doc):
    broken = [t for t in links(doc) if not (doc.parent / t).exists()]
    assert not broken, f"{doc.relative_to(ROOT)} links to what does not exist: {broken}"


@pytest.mark.parametrize("doc", DOCS, ids=[d.name for d in DOCS])
def test_every_cited_repository_path_exists(doc):
    broken = {t: why for t in cited_paths(doc.read_text()) if (why := missing_path(t))}
    assert not broken, f"{doc.relative_to(ROOT)} cites what does not exist: {broken}"


def test_the_checks_find_what_is_missing():
    text = "`bench/cli.py` `fmu/gann/src/rbf.rs` `tests/test_cli.py::test_nothing_like_it` `kernel/avx2.rs` `src/x.rs`"
    assert cited_paths(text) == ["bench/cli.py", "fmu/gann/src/rbf.rs", "tests/test_cli.py::test_nothing_like_it",
                                 "kernel/avx2.rs", "src/x.rs"]
    assert [missing_path(t) is None for t in cited_paths(text)] == [True, False, False, True, False]
    assert cited_paths("`./results` `build/fmus/x.fmu` `/usr/lib/x.so` `object.x/y/theta` `fmpy/ssp/simulation.py`") == []
    assert cited_paths("see docs/model.md §6 and docs/nothing.md.") == ["docs/model.md", "docs/nothing.md"]
    assert missing_path("modeldescription/<Model>.xml") is None and missing_path("studies/uncertainty_*.toml") is None
