"""Pages of the docs generated from the code at build time (``docs/generated/``).

* :func:`configuration_page`: every key of the run configuration and the study file
  (:func:`schema_adapter.schema_keys`) with its type, unit, range, default and meaning;
* :func:`rules_page`: the error rules, found in the code (every ``InputError`` and
  ``Problem`` raised with a ``rule``), described where
  :mod:`moorfat.inputs.validation` lists them, and examples of the one line each gives,
  made by running the command line on wrong values;
* :func:`verification_page`: the checks of :mod:`moorfat.studies.verification` as the
  tutorials' studies ran them (their ``verification.json``), and the test suite's
  comparisons with independent references;
* :func:`model_versions_page`: ``MODEL_VERSION`` and what changed at each version (the
  ``#:`` notes above it in :mod:`moorfat.sim.record`), with the commit that set it.
"""

from __future__ import annotations

import ast
import contextlib
import importlib
import inspect
import io
import json
import math
import os
import re
import subprocess
import tempfile
from pathlib import Path

import moorfat_api
import schema_adapter

REPO = Path(__file__).resolve().parents[2]


def _esc(text: str) -> str:
    """Plain text safe in reStructuredText (no markup, no references)."""
    return re.sub(r"([\\`*_|<>\[\]])", r"\\\1", str(text))


def _cell(text: str) -> str:
    return " ".join(str(text).split()) or " "


def _table(header: list[str], rows: list[list[str]], widths: str | None = None) -> list[str]:
    out = [".. list-table::", "   :header-rows: 1", "   :class: moorfat-table"]
    if widths:
        out.append(f"   :widths: {widths}")
    out.append("")
    for row in [header, *rows]:
        out.append(f"   * - {_cell(row[0])}")
        out += [f"     - {_cell(c)}" for c in row[1:]]
    return out + [""]


def _write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


# ============================================================================ configuration
_SECTION_TITLE = {
    ("run", "device"): "``[device]``: floater, tether, power unit, end stops, control",
    ("run", "hydrodynamics"): "``[hydrodynamics]``: moorfat's BEM, or coefficients from a file",
    ("run", "waves"): "``[waves]``: calm, regular, irregular or a measured record",
    ("run", "simulation"): "``[simulation]``: the time domain",
    ("run", "fatigue"): "``[fatigue]``: the record's fatigue",
    ("run", "fatigue.components"): "``[[fatigue.components]]``: one per component",
    ("study", "study"): "``[study]``: site, seeds, tides, criteria",
    ("study", "sweep"): "``[sweep]``: the configurations, full factorial",
    ("study", "configurations"): "``[[configurations]]``: or an explicit list",
    ("study", "extremes"): "``[extremes]``: extreme loads",
    ("study", "uls"): "``[uls]``: the ULS check",
    ("study", "sizing"): "``[sizing]``: how a compliant line is sized",
}


def configuration_page(path: Path) -> None:
    """The configuration and study-file reference."""
    lines = [".. _configuration-keys:", "", "Configuration and study-file keys", "=" * 33, "",
             "Every key a run configuration (``moorfat simulate``, the base of a study) and a study file",
             "(``moorfat study``) accept, generated from the schema the validation checks them against.",
             "Units are SI; ``-`` is a dimensionless number. A range is the interval a number must lie",
             "in (``x`` the value); a default left empty means the key is required or its value is",
             "derived (the meaning says how). Unknown keys are refused with the nearest allowed one.", ""]
    current = None
    for (file, section), keys in schema_adapter.schema_sections().items():
        if file != current:
            title = "Run configuration" if file == "run" else "Study file"
            lines += [title, "-" * len(title), ""]
            if file == "study":
                lines += ["A study file also takes the run configuration's tables inline (``[device]``,",
                          "``[hydrodynamics]``, ``[waves]``, ``[simulation]``, ``[fatigue]``), which override the",
                          "base file's keys.", ""]
            current = file
        title = _SECTION_TITLE.get((file, section), f"``[{section}]``")
        lines += [title, "~" * len(title), ""]
        rows = []
        for k in keys:
            name = f"``{k.key}``" + (" (required)" if k.required else "")
            rows.append([name, k.kind, (_esc(k.unit) if k.unit != "-" else "\\-") if k.unit else " ", _range(k.range),
                         f"``{k.default}``" if k.default else " ", k.meaning])
        lines += _table(["key", "type", "unit", "range", "default", "meaning"], rows, "14 7 7 20 10 42")
    _write(path, "\n".join(lines) + "\n")


def _range(text: str) -> str:
    """A range: ``0 < x <= 1000`` as code, choices as given, an allowed text escaped."""
    if "``" in text:
        return text
    if re.fullmatch(r"[-+0-9.e ]*(<=?|>=?) ?x( (<=?) [-+0-9.e]+)?|[-+0-9.e ]+(<=?) x", text.strip()):
        return f"``{text}``"
    return _esc(text)


# ============================================================================ rules
def _template(node: ast.AST) -> str | None:
    """A message argument as text, ``…`` for each formatted value."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return node.value
    if isinstance(node, ast.JoinedStr):
        return "".join(v.value if isinstance(v, ast.Constant) else "…" for v in node.values)
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add):
        a, b = _template(node.left), _template(node.right)
        return None if a is None or b is None else a + b
    return None


def rules_in_code() -> dict[str, dict]:
    """``rule -> {"modules": [...], "messages": [...]}`` of every rule raised in the package."""
    found: dict[str, dict] = {}
    for modname in moorfat_api.package_modules():
        module = importlib.import_module(modname)
        path = getattr(module, "__file__", "")
        if not path.endswith(".py"):
            continue
        tree = ast.parse(Path(path).read_text(encoding="utf-8"))
        assigned: dict[str, list[ast.Assign]] = {}  # name -> its assignments (a message held in a variable)
        for node in ast.walk(tree):
            if isinstance(node, ast.Assign):
                for t in node.targets:
                    if isinstance(t, ast.Name):
                        assigned.setdefault(t.id, []).append(node)
        for node in ast.walk(tree):
            if not isinstance(node, ast.Call):
                continue
            name = node.func.id if isinstance(node.func, ast.Name) else \
                node.func.attr if isinstance(node.func, ast.Attribute) else ""
            rule = None
            if name in ("InputError", "SimulationError", "Problem", "DirectoryBusy"):
                for kw in node.keywords:
                    if kw.arg == "rule" and isinstance(kw.value, ast.Constant):
                        rule = kw.value.value
                if name == "Problem" and rule is None and len(node.args) >= 4 \
                        and isinstance(node.args[3], ast.Constant):
                    rule = node.args[3].value
            if not isinstance(rule, str):
                continue
            entry = found.setdefault(rule, {"modules": [], "messages": []})
            if modname not in entry["modules"]:
                entry["modules"].append(modname)
            msgs = [_template(node.args[0])] if node.args else []
            if node.args and isinstance(node.args[0], ast.Name):  # a message chosen earlier: its texts
                msgs = [_template(a.value) for a in assigned.get(node.args[0].id, [])]
            for msg in msgs:
                if msg and msg not in entry["messages"]:
                    entry["messages"].append(msg)
    # rules given as defaults of the exception types themselves
    from moorfat import errors

    for cls in (errors.SimulationError,):
        rule = inspect.signature(cls).parameters["rule"].default
        entry = found.setdefault(rule, {"modules": [], "messages": []})
        entry["modules"].append(f"{cls.__module__}.{cls.__qualname__}")
        entry["messages"].append(" ".join((inspect.getdoc(cls) or "").split("\n\n")[0].split()))
    return found


def rules_described() -> dict[str, str]:
    """``rule -> description`` (reStructuredText) from the rule list of
    :mod:`moorfat.inputs.validation`'s docstring (a definition list: the rule names in
    literals, the description indented under them); its roles are made absolute."""
    from moorfat.inputs import validation

    out: dict[str, str] = {}
    names: list[str] = []
    for line in (inspect.getdoc(validation) or "").splitlines():
        term = re.fullmatch(r"  (``[^`]+``(?:, ``[^`]+``)*)\s*", line)
        if term:
            names = re.findall(r"``([^`]+)``", term.group(1))
            for n in names:
                out[n] = ""
        elif names and line.startswith("      ") and line.strip():
            for n in names:
                out[n] = (out[n] + " " + line.strip()).strip()
        else:
            names = []
    return {k: re.sub(r":(data|func|class|mod):`([A-Za-z_]\w*)`", r":\1:`~moorfat.inputs.validation.\2`", v)
            for k, v in out.items() if v}


#: Wrong values the command line is run on for the examples: (command line, expected rule).
EXAMPLES = [
    (["simulate", "{ex}/sphere-regular.toml", "--out", "{out}", "--set", "device.radius=-7.5"], "range"),
    (["simulate", "{ex}/sphere-irregular.toml", "--out", "{out}", "--set", "waves.tpp=10"], "unknown-key"),
    (["simulate", "{ex}/sphere-regular.toml", "--out", "{out}", "--set", "waves.kind='irregularr'"], "choice"),
    (["simulate", "{ex}/sphere-irregular.toml", "--out", "{out}", "--set", "simulation.duration=1e9"],
     "memory-budget"),
    (["simulate", "{ex}/sphere-irregular.toml", "--out", "{out}", "--set", "waves.tp=0.5"], "spectrum-band"),
    (["simulate", "{ex}/sphere-irregular.toml", "--out", "{out}", "--set", "simulation.dt=0.5"], "dt-waves"),
    (["simulate", "{ex}/cylinder-endstops.toml", "--out", "{out}", "--set", "device.end_stop_law='none'",
      "--set", "simulation.duration=300", "--set", "waves.omega_max=2.5",
      "--set", "simulation.dt=0.18"], "dt-stability"),
    (["simulate", "{ex}/cylinder-endstops.toml", "--out", "{out}", "--set", "device.contact_stiffness=1e10"],
     "contact-sampling"),
    (["simulate", "{ex}/sphere-irregular.toml", "--out", "{out}", "--set", "simulation.duration=40",
      "--set", "simulation.ramp_duration=40"], "record-window"),
    (["simulate", "{ex}/sphere-regular.toml", "--out", "{out}", "--set", "device.tether_length=50"],
     "tether-length"),
    (["simulate", "{ex}/sphere-regular.toml", "--out", "/dev/null/x"], "output-path"),
]


def run_examples() -> list[dict]:
    """Run :data:`EXAMPLES`: each must fail with its rule; returns command, rule, status, line."""
    from moorfat.cli.main import main
    from moorfat.datafiles import examples_folder
    from moorfat.errors import InputError

    out = []
    with tempfile.TemporaryDirectory() as tmp:
        ex = Path(tmp) / "ex"
        ex.mkdir()
        for f in examples_folder().iterdir():
            if f.suffix in (".toml", ".nc"):
                (ex / f.name).write_bytes(f.read_bytes())
        for i, (argv, rule) in enumerate(EXAMPLES):
            args = [a.format(ex=ex, out=Path(tmp) / f"out{i}") for a in argv]
            err = io.StringIO()
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
                status = main(args)
            try:
                with contextlib.redirect_stderr(io.StringIO()), contextlib.redirect_stdout(io.StringIO()):
                    main(["--debug", *args])
                got = None
            except InputError as exc:
                got = exc.rule
            if status != 2 or got != rule:
                raise RuntimeError(f"troubleshooting example {argv} gave exit {status} and rule {got!r}, "
                                   f"not 2 and {rule!r}: {err.getvalue()}")
            line = err.getvalue().strip().replace(str(ex) + "/", "").replace(str(Path(tmp)) + "/", "")
            shown = ["moorfat", *[a.replace(str(ex) + "/", "").replace(str(Path(tmp)) + "/", "") for a in args]]
            out.append({"command": " ".join(_quote(a) for a in shown), "rule": rule, "status": status,
                        "line": line})
    return out


def _quote(arg: str) -> str:
    import shlex

    return shlex.quote(arg)


def rules_page(path: Path) -> None:
    """The error rules and what each says."""
    found = rules_in_code()
    described = rules_described()
    generic = ["type", "finite", "range", "choice", "missing", "unknown-key"]
    order = [r for r in generic if r in found] + sorted(r for r in found if r not in generic)
    rows = []
    for rule in order:
        entry = found[rule]
        what = described.get(rule) or " / ".join(_esc(m) for m in entry["messages"][:2]) or " "
        where = ", ".join(f"``{m}``" for m in entry["modules"][:4]) + (" ..." if len(entry["modules"]) > 4 else "")
        rows.append([f"``{rule}``", what, where])
    lines = [".. _error-rules:", "", "Error rules", "-----------", "",
             "Every ``rule`` an :class:`~moorfat.errors.InputError` carries, as the code raises it",
             "(found in the source of every module; described where :mod:`moorfat.inputs.validation`",
             "lists its cross-field rules, otherwise by the message the code gives).", ""]
    lines += _table(["rule", "what it checks", "raised in"], rows, "16 56 28")
    lines += ["Examples", "--------", "",
              "Each command below is run by the documentation build on the bundled examples",
              "(``moorfat examples --copy .``); the line under it is what it printed on stderr, with",
              "exit status 2, before anything was computed.", ""]
    for e in run_examples():
        lines += [f"``{e['rule']}``", "", ".. code-block:: text", "", f"   $ {e['command']}",
                  f"   {e['line']}", ""]
    _write(path, "\n".join(lines) + "\n")


# ============================================================================ verification
def _num(v, units: str = "") -> str:
    if v is None:
        return "—"
    try:
        x = float(v)
    except (TypeError, ValueError):
        return str(v)
    if not math.isfinite(x):
        return str(x)
    return f"{x:.5g}"


#: The tutorials' studies (their directories under ``MOORFAT_DOCS_OUT``).
STUDIES = [("demo", "the demo study (the half-immersed 7.5 m sphere, no end stops)"),
           ("case-study-1", "campaign 1, reduced (the 7.5 m sphere)"),
           ("case-study-2", "campaign 2, reduced (the chamfered cylinder with the study's damper end stops)")]

_REFERENCE_WORDS = re.compile(r"Hulme|ASTM|DNV|closed form|closed-form|frequency domain|analytic|Haskind|"
                              r"MoorDyn|capytaine|qats|Rayleigh|Monte|energy balance|Ogilvie|published|"
                              r"MyMooring|virocon|scipy|brute|by hand|independent", re.I)


def test_checks() -> list[tuple[str, str, str]]:
    """``(file, test, first docstring sentence)`` of the tests that name an independent reference."""
    out = []
    for path in sorted((REPO / "tests").glob("test_*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in tree.body:
            if isinstance(node, ast.FunctionDef) and node.name.startswith("test_"):
                doc = ast.get_docstring(node) or ""
                if doc and _REFERENCE_WORDS.search(doc):
                    out.append((path.name, node.name, " ".join(doc.split("\n\n")[0].split())))
    return out


def verification_page(path: Path, studies_dir: Path) -> None:
    """Every verification check and its numbers."""
    lines = ["Verification", "============", "",
             "What moorfat's numbers are checked against. The first part is generated from the",
             "verification checks (:mod:`moorfat.studies.verification`) as the tutorials' studies ran",
             "them on this build (each study writes them to its ``verification.json``; the report shows",
             "them in its verification section): ``value`` is moorfat's number, ``expected`` the",
             "independent reference's, the relative error is ``|value - expected| / |expected|`` and a",
             "check passes when it is within the tolerance.", "",
             "The checks", "----------", "",
             ".. automodule:: moorfat.studies.verification", "   :no-index:", ""]
    for name, title in STUDIES:
        f = studies_dir / name / "verification.json"
        heading = f"{name}: {title}"
        lines += [heading, "-" * len(heading), ""]
        if not f.is_file():
            lines += [f"This build did not run the {name} tutorial (``plot_gallery`` off): no numbers.", ""]
            continue
        data = json.loads(f.read_text())
        rows = []
        for c in data["checks"]:
            rows.append([f"``{c['name']}``", _esc(c["what"]), _esc(c["reference"]),
                         f"{_num(c['value'])} {_esc(c['units'])}", f"{_num(c['expected'])} {_esc(c['units'])}",
                         _num(c["relative_error"]), _num(c["tolerance"]), "pass" if c["pass"] else "**fail**"])
        lines += _table(["check", "what", "reference", "value", "expected", "rel. error", "tolerance", "result"],
                        rows, "12 30 16 9 9 8 8 8")
        if data.get("skipped"):
            lines += ["Not run: " + "; ".join(f"``{s['name']}`` ({_esc(s['reason'])})" for s in data["skipped"])
                      + ".", ""]
        n_fail = sum(not c["pass"] for c in data["checks"])
        lines += [f"{len(data['checks'])} checks, {n_fail} outside their tolerance, in "
                  f"{data.get('wall_seconds', 0):.1f} s.", ""]
    tests = test_checks()
    lines += ["In the test suite", "-----------------", "",
              "The test suite (``pytest``, run in CI) holds the comparisons with published tables, closed",
              "forms and peer codes that are not part of a study's evidence; these are its tests whose",
              "docstring names the reference (listed from ``tests/``).", ""]
    lines += _table(["file", "test", "what it checks"],
                    [[f"``{f}``", f"``{t}``", _esc(d)] for f, t, d in tests], "18 30 52")
    _write(path, "\n".join(lines) + "\n")


# ============================================================================ model versions
def model_versions() -> list[dict]:
    """``MODEL_VERSION`` notes of :mod:`moorfat.sim.record`, with the commit that set each one."""
    from moorfat.sim import record

    source = Path(inspect.getsourcefile(record)).read_text(encoding="utf-8")
    block = source[:source.index("\nMODEL_VERSION =")].rsplit("\n\n", 1)[-1]
    notes = {int(m.group(1)): m.group(2).strip() for m in re.finditer(r"^#: (\d+): (.*)$", block, re.M)}
    out = []
    for v in range(1, record.MODEL_VERSION + 1):
        commit = _git("log", "--reverse", "--format=%h %ad", "--date=short", f"-G^MODEL_VERSION = {v}$", "--",
                      "src/moorfat/record.py", "src/moorfat/sim/record.py").splitlines()
        out.append({"version": v, "note": notes.get(v, ""), "commit": commit[0] if commit else ""})
    return out


def _git(*args: str) -> str:
    try:
        r = subprocess.run(["git", "-C", str(REPO), *args], capture_output=True, text=True, timeout=30, check=False)
    except (OSError, subprocess.SubprocessError):
        return ""
    return r.stdout.strip() if r.returncode == 0 else ""


def model_versions_page(path: Path) -> None:
    from moorfat.sim.record import MODEL_VERSION

    lines = [".. _model-versions:", "", "``MODEL_VERSION`` history", "-------------------------", "",
             f"A record's key (:func:`moorfat.sim.record.record_key`) holds ``MODEL_VERSION`` (now "
             f"**{MODEL_VERSION}**): it is raised when a change of the simulator, the counting or the reducers",
             "changes any number of an existing record, so stored results are recomputed instead of mixed",
             "with new ones. The notes are the ones above :data:`~moorfat.sim.record.MODEL_VERSION` in the",
             "code; the commit is the first whose ``sim/record.py`` (earlier ``record.py``) set the number.", ""]
    rows = [[str(v["version"]), _esc(v["note"]) if v["note"] else "the first versioned records (no note)",
             f"``{v['commit']}``" if v["commit"] else " "] for v in model_versions()]
    lines += _table(["version", "what changed the numbers", "commit"], rows, "10 70 20")
    _write(path, "\n".join(lines) + "\n")


# ============================================================================ all
def generate(srcdir: Path) -> None:
    out = srcdir / "generated"
    studies = Path(os.environ.get("MOORFAT_DOCS_OUT", srcdir / "_build" / "gallery-work"))
    configuration_page(out / "configuration-keys.rst")
    rules_page(out / "error-rules.inc")
    verification_page(out / "verification.rst", studies)
    model_versions_page(out / "model-versions.inc")
