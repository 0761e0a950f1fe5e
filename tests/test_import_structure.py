"""The package's structure: folders in pipeline order, no import circle, no arrow up.

Read from the source (the import statements' syntax trees, the imports inside functions
included), nothing imported. The layers, lowest first; a module may import modules of its
own layer and of the layers below, never above:

0. ``constants errors datafiles output _version``
1. ``model fatigue extremes lines`` and ``waves``: hardware and plain functions on arrays
2. ``hydro``: the BEM, radiation and the model library
3. ``sim``: one record (its spec, the simulator, the reducers run in the workers)
4. ``studies``: sweeps, the runner, the store, executors, folds and post-processing
5. ``inputs``: TOML files and their checks, turned into the typed objects above
6. ``report bench cli`` and the study orchestrator (``studies.study``,
   ``studies.site_fatigue``, ``studies.spec``, ``studies.checks``), which read files

and the workers (``sim``, ``hydro``, ``studies.pool``, ``runner``, ``store``, ``executors``)
never import ``inputs``.
"""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "src" / "moorfat"

LAYERS = {
    "constants": 0, "errors": 0, "datafiles": 0, "output": 0, "_version": 0, "_moved": 0, "__init__": 0,
    "model": 1, "fatigue": 1, "extremes": 1, "lines": 1, "waves": 1,
    "hydro": 2,
    "sim": 3,
    "studies": 4,
    "inputs": 5,
    "report": 6, "bench": 6, "cli": 6,
}
#: modules of ``studies`` that read files (study files, the site-fatigue command's inputs): layer 6
ORCHESTRATORS = ("studies.study", "studies.optimise", "studies.site_fatigue", "studies.spec", "studies.checks", "studies.__init__")
WORKERS = ("sim", "hydro", "model", "waves", "lines", "fatigue", "extremes", "studies.pool", "studies.runner",
           "studies.store", "studies.executors")


def _modules() -> dict[str, Path]:
    out = {}
    for path in ROOT.rglob("*.py"):
        rel = path.relative_to(ROOT).with_suffix("")
        if rel.parts[0] in ("examples",):
            continue
        out[".".join(rel.parts)] = path
    return out


def _imports(name: str, path: Path, modules: dict[str, Path]) -> set[str]:
    """The package modules ``name`` imports (``from .x import y`` resolved to ``x.y`` when a module)."""
    tree = ast.parse(path.read_text())
    package = name.split(".")[:-1] if not name.endswith("__init__") else name.split(".")[:-1]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = package[: len(package) - (node.level - 1)]
            target = base + (node.module.split(".") if node.module else [])
            for alias in node.names:
                full = ".".join(target + [alias.name])
                if full in modules:
                    out.add(full)
                elif ".".join(target) in modules:
                    out.add(".".join(target))
                elif ".".join(target + ["__init__"]) in modules:
                    out.add(".".join(target + ["__init__"]))
        elif isinstance(node, (ast.Import, ast.ImportFrom)) and not getattr(node, "level", 0):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module or ""]
            for n in names:
                if n.startswith("moorfat."):
                    rel = n[len("moorfat."):]
                    if rel in modules:
                        out.add(rel)
                    elif f"{rel}.__init__" in modules:
                        out.add(f"{rel}.__init__")
    out.discard(name)
    return out


def _graph() -> dict[str, set[str]]:
    modules = _modules()
    return {name: _imports(name, path, modules) for name, path in modules.items()}


def _layer(name: str) -> int:
    if name.startswith(ORCHESTRATORS):
        return 6
    return LAYERS[name.split(".")[0]]


def test_no_import_circle():
    graph = _graph()
    # Tarjan's strongly connected components
    index, low, stack, on, sccs, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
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
                sccs.append(sorted(comp))

    import sys

    sys.setrecursionlimit(10000)
    for v in sorted(graph):
        if v not in index:
            visit(v)
    assert not sccs, f"import circles: {sccs}"


def test_no_arrow_up():
    graph = _graph()
    up = sorted(f"{a} -> {b}" for a, targets in graph.items() for b in targets
                if _layer(b) > _layer(a) and not b.endswith("__init__"))
    assert not up, "imports that run up the pipeline:\n" + "\n".join(up)


def test_workers_never_import_the_toml_layer():
    graph = _graph()
    bad = sorted(f"{a} -> {b}" for a, targets in graph.items() if a.startswith(WORKERS)
                 for b in targets if b.startswith("inputs"))
    assert not bad, "workers importing the TOML layer:\n" + "\n".join(bad)


def test_no_module_is_much_past_600_lines():
    long = sorted((len(p.read_text().splitlines()), n) for n, p in _modules().items()
                  if len(p.read_text().splitlines()) > 650)
    assert not long, f"modules past 650 lines: {long}"


@pytest.mark.parametrize("old, new", [
    ("moorfat.hydrodynamics", "moorfat.hydro.bem"), ("moorfat.batch", "moorfat.studies.pool"),
    ("moorfat.config", "moorfat.inputs.config"), ("moorfat.sites", "moorfat.waves.scatter"),
    ("moorfat.simulation", "moorfat.sim.simulation"), ("moorfat.record", "moorfat.sim.record"),
    ("moorfat.devices", "moorfat.model.devices"), ("moorfat.curves", "moorfat.fatigue.curves"),
])
def test_old_flat_names_still_import_for_one_release(old, new):
    assert importlib.import_module(old) is importlib.import_module(new)


def test_every_old_name_is_its_moved_module_and_the_top_level_shows_only_layer_0():
    """The old names resolve through one finder (moorfat._moved), not a file each: the
    package's folder lists the pipeline's folders and the layer-0 modules only; the moved
    module keeps its own name and spec."""
    from moorfat._moved import MOVED

    for old, new in MOVED.items():
        module = importlib.import_module(f"moorfat.{old}")
        assert module is importlib.import_module(f"moorfat.{new}"), old
        assert module.__name__ == module.__spec__.name == f"moorfat.{new}"
        assert not (ROOT / f"{old}.py").exists(), old
    exec(f"from moorfat import {next(iter(MOVED))} as first", {})  # the from-import form too
    top = sorted(p.stem for p in ROOT.glob("*.py"))
    assert top == sorted(["__init__", "_moved", "_version", "constants", "datafiles", "errors", "output"]), top
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module("moorfat.no_such_module")
