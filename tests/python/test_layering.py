# SPDX-License-Identifier: MIT
"""The Python package imports downwards only: no module imports, even inside a function, one that
imports it back (an import circle), and the layers keep their order (README, "Layers")."""

import ast
from pathlib import Path

import ussr

PACKAGE = Path(ussr.__file__).resolve().parent


def import_graph(root: Path, missing: list = None) -> dict[str, set[str]]:
    """Module -> the package's modules it imports (typing-only imports under TYPE_CHECKING left out,
    and a module's own parent packages, which Python has imported before it anyway). Relative imports
    of modules that do not exist are added to `missing` (a lazy import is only tried when it runs)."""
    modules = {}
    for p in root.rglob("*.py"):
        parts = list(p.relative_to(root.parent).with_suffix("").parts)
        package = parts[-1] == "__init__"
        modules[".".join(parts[:-1] if package else parts)] = (p, package)
    # compiled extensions (ussr._core): leaves that can be imported, with nothing to read
    leaves = {
        ".".join([*p.relative_to(root.parent).parts[:-1], p.name.split(".")[0]])
        for p in [*root.rglob("*.so"), *root.rglob("*.pyd")]
    }
    graph = {m: set() for m in modules}
    for name, (path, package) in modules.items():
        tree = ast.parse(path.read_text())
        typing_only = {
            id(n)
            for b in ast.walk(tree)
            if isinstance(b, ast.If) and "TYPE_CHECKING" in ast.dump(b.test)
            for n in ast.walk(b)
        }
        for node in ast.walk(tree):
            if id(node) in typing_only:
                continue
            targets = []
            if isinstance(node, ast.ImportFrom):
                base = name.split(".")[: None if package else -1]
                if node.level > 1:
                    base = base[: len(base) - (node.level - 1)]
                where = ".".join(base + [node.module] if node.module else base) if node.level else node.module
                targets = [where] + [f"{where}.{a.name}" for a in node.names]
                if node.level and where not in modules and where not in leaves and missing is not None:
                    missing.append(f"{name}: from {'.' * node.level}{node.module or ''} import ...")
            elif isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            graph[name] |= {t for t in targets if t in modules and t != name and not name.startswith(t + ".")}
    return graph


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while not comp or comp[-1] != v:
                comp.append(stack.pop())
                on.discard(comp[-1])
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def reaches(graph, start: str, prefix: str) -> list[str]:
    """Modules under `prefix` that `start` imports, directly or not."""
    seen, todo = set(), [start]
    while todo:
        for w in graph[todo.pop()] - seen:
            seen.add(w)
            todo.append(w)
    return sorted(m for m in seen if m == prefix or m.startswith(prefix + "."))


def test_there_is_no_import_circle():
    missing = []
    assert circles(import_graph(PACKAGE, missing)) == []
    assert missing == []


def test_the_layers_import_downwards():
    graph = import_graph(PACKAGE)
    # the learner's trials and their store, below the sweeps (Dask), below the paper's experiments
    for low, high in (
        ("ussr.learning", "ussr.sweeps"),
        ("ussr.learning", "ussr.experiments"),
        ("ussr.sweeps", "ussr.experiments"),
        ("ussr.toolchain", "ussr.controllers"),
        ("ussr.toolchain", "ussr.firmware"),
        ("ussr.firmware", "ussr.controllers"),
        # Eq. 5 below both the trials and the Gymnasium environment, which runs no trial
        ("ussr.reward", "ussr.learning.trial"),
        ("ussr.reward", "ussr.gym"),
        ("ussr.learning", "ussr.gym"),
        ("ussr.gym", "ussr.learning.trial"),
        # the recorder takes a world, a host and a scheduler, not a Simulation
        ("ussr.recording", "ussr.sim"),
    ):
        for m in [m for m in graph if m == low or m.startswith(low + ".")]:
            assert reaches(graph, m, high) == [], f"{m} imports {high}"


def test_the_checker_finds_a_circle(tmp_path):
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from . import b\n")
    (pkg / "b.py").write_text("def f():\n    from .a import x\n")  # hidden in a function: still a circle
    (pkg / "c.py").write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .a import y\n")
    assert circles(import_graph(pkg)) == [["pkg.a", "pkg.b"]]
