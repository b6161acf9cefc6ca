"""The packages of oisi_verif import each other without a cycle.

The graph is built from the sources (``ast``), over every module and every ``import``
statement, at module level or inside a function (``TYPE_CHECKING`` blocks included):
what a module could import at some point, not only what it imports when loaded.
A node is a package: the first sub-package under ``oisi_verif`` (``cosim``,
``verification``, ``evidence``, ``interface``, ...); the top-level modules
(``errors.py``, ``rotations.py``, ``quantities.py``, ...) are ``core``; the package's
entry points, ``oisi_verif/__init__.py`` (lazy ``simulate``/``verify``) and ``cli.py``,
are ``app``, the layer above every other. A plug-in found by name at run time
(``importlib.import_module`` of a string, an entry point) is not an import.
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "oisi_verif"
APP_MODULES = {"oisi_verif", "oisi_verif.cli"}

#: Package edges known to close a cycle, each with the importing file(s) and why it is
#: still here. Edges listed here are left out of the graph; the test below fails
#: when one of them is gone (then delete it from this list).
KNOWN_CYCLE_EDGES: dict[tuple[str, str], str] = {}


def _modules() -> dict[str, tuple[Path, bool]]:
    mods = {}
    for p in PACKAGE.rglob("*.py"):
        parts = list(p.relative_to(PACKAGE.parent).with_suffix("").parts)
        is_pkg = parts[-1] == "__init__"
        if is_pkg:
            parts = parts[:-1]
        mods[".".join(parts)] = (p, is_pkg)
    return mods


def package_of(module: str, mods: dict[str, tuple[Path, bool]]) -> str:
    if module in APP_MODULES:
        return "app"
    parts = module.split(".")
    if len(parts) == 2 and not mods.get(module, (None, False))[1]:
        return "core"  # a top-level module of oisi_verif
    return parts[1]


def import_edges() -> dict[tuple[str, str], list[str]]:
    """``{(package, imported package): ["module -> module (line N)", ...]}``."""
    mods = _modules()
    edges: dict[tuple[str, str], list[str]] = {}
    for name, (path, is_pkg) in sorted(mods.items()):
        here = name.split(".") if is_pkg else name.split(".")[:-1]
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = here[: len(here) - (node.level - 1)]
                    mod = ".".join(base + ([node.module] if node.module else []))
                else:
                    mod = node.module or ""
                for a in node.names:  # ``from pkg import submodule`` imports the submodule
                    sub = f"{mod}.{a.name}"
                    targets.append(sub if sub in mods else mod)
            for t in targets:
                if t != "oisi_verif" and not t.startswith("oisi_verif."):
                    continue
                while t not in mods and "." in t:
                    t = t.rsplit(".", 1)[0]
                a, b = package_of(name, mods), package_of(t, mods)
                if a != b:
                    edges.setdefault((a, b), []).append(f"{name} -> {t} (line {node.lineno})")
    return edges


def cycles(edges) -> list[list[str]]:
    """The strongly connected components with more than one package (Tarjan)."""
    graph: dict[str, set[str]] = {}
    for a, b in edges:
        graph.setdefault(a, set()).add(b)
        graph.setdefault(b, set())
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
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
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def _describe(comp: list[str], edges) -> str:
    lines = [" <-> ".join(comp)]
    for (a, b), where in sorted(edges.items()):
        if a in comp and b in comp:
            lines.append(
                f"  {a} -> {b}: "
                + "; ".join(where[:4])
                + (f"; ... ({len(where)} imports)" if len(where) > 4 else "")
            )
    return "\n".join(lines)


def test_no_cycle_between_packages():
    edges = {e: w for e, w in import_edges().items() if e not in KNOWN_CYCLE_EDGES}
    found = cycles(edges)
    assert not found, "import cycles between packages:\n" + "\n".join(
        _describe(c, edges) for c in found
    )


#: Imports of the app layer from below it (each would close a cycle as soon as the app
#: imports that package): none; the commands' helpers are in ``cosim/commands.py``.
KNOWN_APP_IMPORTS: set[str] = set()


def test_nothing_below_the_app_imports_it():
    found = {
        w.split(" (line")[0]
        for (a, b), where in import_edges().items()
        if b == "app"
        for w in where
    }
    assert found <= KNOWN_APP_IMPORTS, sorted(found - KNOWN_APP_IMPORTS)


def test_known_cycle_edges_still_exist():
    edges = import_edges()
    gone = [e for e in KNOWN_CYCLE_EDGES if e not in edges]
    assert not gone, f"no longer imported, remove from KNOWN_CYCLE_EDGES: {gone}"


def test_the_graph_sees_function_level_and_relative_imports():
    edges = import_edges()
    # evidence reads verification's results (module level) and its runner (in functions)
    assert any(
        "oisi_verif.evidence.policy -> oisi_verif.verification.runner" in w
        for w in edges[("evidence", "verification")]
    )
    assert ("verification", "evidence") not in edges
    # the lazy exports of the package are imports of the app layer
    assert ("app", "verification") in edges and ("app", "cosim") in edges
    assert cycles({("a", "b"): [], ("b", "c"): [], ("c", "a"): [], ("c", "d"): []}) == [
        ["a", "b", "c"]
    ]


def test_import_oisi_verif_is_light_and_exports_the_entry_points(tmp_path):
    import os
    import subprocess
    import sys

    code = (
        "import os, sys\n"
        "import oisi_verif as ov\n"
        "assert not os.listdir(os.environ['NUMBA_CACHE_DIR']), 'cache work at import'\n"
        "heavy = [m for m in ('numba', 'pinocchio', 'oisi_verif.cosim', "
        "'oisi_verif.verification') if m in sys.modules]\n"
        "assert not heavy, heavy\n"
        "assert callable(ov.verify) and callable(ov.simulate)\n"
        "from oisi_verif.verification.api import verify\n"
        "from oisi_verif.cosim.simulate import simulate\n"
        "assert ov.verify is verify and ov.simulate is simulate\n"
        "assert os.listdir(os.environ['NUMBA_CACHE_DIR']), 'cache not refreshed on use'\n"
    )
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    r = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, cwd=PACKAGE.parent
    )
    assert r.returncode == 0, r.stderr
