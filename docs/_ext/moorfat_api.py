"""The API reference of moorfat, generated from the package at build time.

One page per package of the pipeline (``model``, ``hydro``, ... ``cli``; the top-level
modules on a page of their own). A module's public names are its ``__all__`` where it
has one, otherwise the names its source defines at top level without a leading
underscore (:func:`public_names`); each is documented where it is defined (autodoc) and
listed as "also importable from" where another module re-exports it. A reference to a
re-exported path (``moorfat.fatigue.miner_damage``) or to an old flat module name
(``moorfat.batch.simulate_batch``) resolves to the definition (:func:`resolve_alias`).

The old flat module names are aliases of the moved modules (``sys.modules``) and get no
page; ``moorfat.examples`` holds scripts, not API.

The same functions feed ``docs/check_site.py``, which compares these public names with
the objects the built site documents (its ``objects.inv``).
"""

from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
from pathlib import Path

PACKAGE = "moorfat"
#: Packages in the order of the pipeline (a package not listed here is appended).
ORDER = ("model", "hydro", "waves", "sim", "lines", "fatigue", "extremes", "inputs", "studies", "report", "bench",
         "cli")
#: Modules that are not API: the bundled example recipes (scripts) and ``python -m``.
SKIP = ("moorfat.examples", "moorfat.cli.__main__")

TITLES = {
    "core": "Package, constants, errors, data files, output",
    "model": "model: hardware, water and the operating point",
    "hydro": "hydro: BEM, radiation, coefficient files",
    "waves": "waves: spectra, synthesis, sites",
    "sim": "sim: the record and the time domain",
    "lines": "lines: line materials and MoorDyn",
    "fatigue": "fatigue: counting, curves, damage",
    "extremes": "extremes: short term, long term, ULS",
    "inputs": "inputs: configuration, validation, budget",
    "studies": "studies: sweeps, runner, store, post-processing",
    "report": "report: the study report",
    "bench": "bench: speed figures",
    "cli": "cli: the command line (Python side)",
}


def _skipped(name: str) -> bool:
    return any(name == s or name.startswith(s + ".") for s in SKIP)


def package_modules() -> list[str]:
    """Every module of the package that is its own (not an alias of a moved one), sorted."""
    root = importlib.import_module(PACKAGE)
    names = [PACKAGE]
    for info in pkgutil.walk_packages(root.__path__, PACKAGE + "."):
        if _skipped(info.name):
            continue
        module = importlib.import_module(info.name)
        if module.__name__ != info.name:  # an old flat name: sys.modules holds the moved module
            continue
        names.append(info.name)
    return sorted(set(names))


def _top_level_names(module) -> list[str]:
    """Names the module's source binds at top level (def, class, assignment), in order."""
    path = getattr(module, "__file__", None)
    if not path or not path.endswith(".py"):
        return []
    tree = ast.parse(Path(path).read_text(encoding="utf-8"))
    out: list[str] = []
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            out.append(node.name)
        elif isinstance(node, ast.Assign):
            out.extend(t.id for t in node.targets if isinstance(t, ast.Name))
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out.append(node.target.id)
    seen: list[str] = []
    for n in out:
        if n not in seen:
            seen.append(n)
    return seen


def modules_without_definitions() -> list[str]:
    """The modules whose source defines no function or class (packages that only re-export)."""
    out = []
    for modname in package_modules():
        path = getattr(importlib.import_module(modname), "__file__", None) or ""
        if path.endswith(".py") and not any(isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef))
                                            for n in ast.walk(ast.parse(Path(path).read_text(encoding="utf-8")))):
            out.append(modname)
    return out


def public_names(modname: str) -> list[str]:
    """The public names of a module: its ``__all__``, else its top-level names without ``_``."""
    module = importlib.import_module(modname)
    names = getattr(module, "__all__", None)
    if names is None:
        names = [n for n in _top_level_names(module) if not n.startswith("_") and hasattr(module, n)]
    return [n for n in names if not n.startswith("__")]


def kind_of(obj) -> str:
    """``"exception"``, ``"class"``, ``"function"`` or ``"data"``."""
    if inspect.isclass(obj):
        return "exception" if issubclass(obj, BaseException) else "class"
    if inspect.isroutine(obj) or hasattr(obj, "py_func"):  # numba dispatchers keep the Python function
        return "function"
    return "data"


def kind_at(modname: str, name: str) -> str:
    """:func:`kind_of` the object ``modname.name``; a class or function bound under another
    name than its own (``IrregularSea = SeaState``, an old name) is ``"data"``: an alias."""
    obj = getattr(importlib.import_module(modname), name)
    kind = kind_of(obj)
    if kind != "data" and getattr(obj, "__name__", name) != name:
        return "data"
    return kind


def definition(modname: str, name: str) -> str:
    """Dotted path where ``modname.name`` is defined (itself for data and for local objects)."""
    obj = getattr(importlib.import_module(modname), name)
    if kind_of(obj) == "data":
        return f"{modname}.{name}"
    home = getattr(obj, "__module__", None) or modname
    if home == "__main__" or not home.startswith(PACKAGE):
        return f"{modname}.{name}"
    home_mod = importlib.import_module(home)
    if importlib.import_module(home_mod.__name__) is not home_mod or getattr(home_mod, name, None) is not obj:
        return f"{modname}.{name}"
    return f"{home_mod.__name__}.{name}"


def documented_objects() -> dict[str, str]:
    """``dotted path -> kind`` of every object the API pages document (at its definition)."""
    out: dict[str, str] = {}
    for modname in package_modules():
        module = importlib.import_module(modname)
        for name in public_names(modname):
            path = definition(modname, name)
            if path == f"{modname}.{name}":
                out[path] = kind_at(modname, name)
    return out


def group_of(modname: str) -> str:
    parts = modname.split(".")
    if len(parts) == 1:
        return "core"
    module = importlib.import_module(modname)
    if len(parts) == 2 and not hasattr(module, "__path__"):
        return "core"
    return parts[1]


def groups() -> dict[str, list[str]]:
    """Page name -> modules, in the pipeline's order."""
    found: dict[str, list[str]] = {}
    for modname in package_modules():
        found.setdefault(group_of(modname), []).append(modname)
    order = ["core", *[g for g in ORDER if g in found], *sorted(g for g in found if g not in ORDER and g != "core")]
    return {g: found[g] for g in order if g in found}


def _first_line(modname: str) -> str:
    """The first paragraph of a module's docstring, its roles as plain code."""
    import re

    doc = inspect.getdoc(importlib.import_module(modname)) or ""
    text = " ".join(doc.split("\n\n", 1)[0].split())
    return re.sub(r":[a-z]+:`~?\.?([^`]+)`", r"``\1``", text)


def _module_block(modname: str) -> list[str]:
    module = importlib.import_module(modname)
    lines = [modname, "-" * len(modname), "", f".. automodule:: {modname}", ""]
    elsewhere = []
    for name in public_names(modname):
        path = definition(modname, name)
        if path != f"{modname}.{name}":
            elsewhere.append((name, path))
            continue
        obj = getattr(module, name)
        kind = kind_at(modname, name)
        if kind in ("class", "exception"):
            lines += [f".. auto{kind}:: {path}", "   :members:", "   :undoc-members:", "   :show-inheritance:", ""]
        elif kind == "function":
            lines += [f".. autofunction:: {path}", ""]
        else:
            lines += [f".. autodata:: {path}"]
            if len(repr(obj)) > 70:
                lines += ["   :no-value:"]
            lines += [""]
    if elsewhere:
        lines += ["Also importable from here: " + ", ".join(
            f":{'class' if kind_of(getattr(module, n)) in ('class', 'exception') else 'obj'}:`~{p}`" for n, p in elsewhere) + ".", ""]
    return lines


def write_api_pages(outdir: Path) -> list[Path]:
    """Write ``index.rst`` and one page per group into ``outdir``; returns the files written."""
    outdir.mkdir(parents=True, exist_ok=True)
    written = []
    index = ["API reference", "=============", "",
             "Generated from the docstrings of the installed package: every public function, class",
             "and constant of every module (a module's ``__all__``, or its top-level names without a",
             "leading underscore), documented where it is defined.", "",
             ".. toctree::", "   :maxdepth: 1", ""]
    for group, modules in groups().items():
        index.append(f"   {group}")
        title = TITLES.get(group, f"{group}")
        page = [title, "=" * len(title), ""]
        page += [".. list-table::", "   :header-rows: 0", ""]
        for m in modules:
            page += [f"   * - :mod:`{m}`", f"     - {_first_line(m) or ' '}"]
        page += [""]
        for m in modules:
            page += _module_block(m)
        path = outdir / f"{group}.rst"
        _write(path, "\n".join(page) + "\n")
        written.append(path)
    path = outdir / "index.rst"
    _write(path, "\n".join(index) + "\n")
    written.append(path)
    return written


def _write(path: Path, text: str) -> None:
    """Write only when the text changed (Sphinx then rereads only what changed)."""
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


def _lookup(target: str):
    """The Python object a dotted path names (longest importable module, then attributes), or None."""
    parts = target.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for attr in parts[i:]:
            if not hasattr(obj, attr):
                return None
            obj = getattr(obj, attr)
        return obj
    return None


_INDEX: dict | None = None


def _index() -> dict:
    """``id(object) -> documented path`` of every documented function, class and method, and
    ``name -> [documented paths]`` of every documented object (built once)."""
    global _INDEX
    if _INDEX is None:
        by_id: dict[int, str] = {}
        by_name: dict[str, list[str]] = {}
        for path, kind in documented_objects().items():
            obj = _lookup(path)
            by_name.setdefault(path.rsplit(".", 1)[1], []).append(path)
            if kind == "data":
                continue
            by_id[id(obj)] = path
            if inspect.isclass(obj):
                for name, member in vars(obj).items():
                    if name.startswith("_"):
                        continue
                    by_id.setdefault(id(member), f"{path}.{name}")
                    by_name.setdefault(name, []).append(f"{path}.{name}")
                    fn = getattr(member, "fget", None) or getattr(member, "__func__", None)
                    if fn is not None:
                        by_id.setdefault(id(fn), f"{path}.{name}")
        _INDEX = {"id": by_id, "name": by_name}
    return _INDEX


def _candidates(node) -> list[str]:
    """Full paths a reference may mean: as written, in its class, in its module."""
    target = node.get("reftarget", "").lstrip(".~")
    module, cls = node.get("py:module"), node.get("py:class")
    out = []
    if module and cls:
        out.append(f"{module}.{cls}.{target}")
    if module:
        out.append(f"{module}.{target}")
    out.append(target)
    return out


def resolve_alias(app, env, node, contnode):
    """``missing-reference`` for moorfat's own objects (Python domain).

    A reference the domain did not find is looked up as Python: a re-exported path
    (``moorfat.fatigue.miner_damage``), an old flat module name, a name relative to the
    module or class of the docstring, or a name unique in the package, each resolving
    to where the object is documented. A reference to an object that exists but is not
    part of the API (a private helper, a module constant outside ``__all__``, an
    instance attribute described in its class's docstring) is shown as plain code. A
    reference to nothing that exists stays unresolved (a warning: ``-W`` fails).
    """
    from docutils import nodes

    if node.get("refdomain") != "py":
        return None
    domain = env.get_domain("py")
    index = _index()

    def link(path: str):
        for role in (node.get("reftype", "obj"), "obj"):
            found = domain.resolve_xref(env, node.get("refdoc"), app.builder, role, path, node, contnode)
            if found is not None:
                return found
        return None

    def literal():
        return nodes.literal(node.get("reftarget", ""), contnode.astext())

    for path in _candidates(node):
        if not path.startswith(PACKAGE):
            continue
        obj = _lookup(path)
        if obj is None:
            continue
        real = obj.__name__ if inspect.ismodule(obj) else index["id"].get(id(obj))
        if real is None:
            name = path.rsplit(".", 1)[1]
            same = [p for p in index["name"].get(name, []) if _lookup(p) is obj]
            real = same[0] if same else None
        if real is not None and real != path:
            found = link(real)
            if found is not None:
                return found
        return literal()  # exists, not documented as API
    target = node.get("reftarget", "").lstrip(".~")
    name = target.rsplit(".", 1)[-1]
    unique = [p for p in index["name"].get(name, []) if (p == target or p.endswith("." + target))
              and documented_objects_kind(p) != "data"]
    if len(unique) == 1:  # a name (or Class.method) unique in the package
        return link(unique[0])
    cls = node.get("py:class")
    module = node.get("py:module")
    if cls and module and node.get("reftype") == "attr":
        owner = _lookup(f"{module}.{cls}")
        doc = inspect.getdoc(owner) or ""
        if f"{target} :" in doc:  # an instance attribute of the class's Attributes section
            return literal()
    return None


def documented_objects_kind(path: str) -> str:
    """The kind of a documented path (``"data"`` for anything not a function or class)."""
    obj = _lookup(path)
    return "data" if obj is None else kind_of(obj)
