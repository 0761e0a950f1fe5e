"""Generated input files and command-line options (hypothesis): scatter tables, S-N curve
files, measured wave records, and the options of ``site``, ``spectrum``, ``fatigue`` and
``site-fatigue``. Allowed: a correct result (finite numbers, whole output files) or one
InputError (exit 2, one line)."""

from __future__ import annotations

import io
import math
import tempfile
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import numpy as np
import pytest
from generated import (assert_allowed_exit, assert_json_finite, assert_no_partial_files, number_texts, profile,
                       short_text, time_limit)
from hypothesis import event, given
from hypothesis import strategies as st

from moorfat.cli import main
from moorfat.datafiles import examples_folder
from moorfat.errors import InputError


def _main(argv: list[str]) -> tuple[int, str]:
    err, out = io.StringIO(), io.StringIO()
    with time_limit(), redirect_stderr(err), redirect_stdout(out):
        code = main(argv)
    return code, err.getvalue()


def _folder(root: Path) -> Path:
    return Path(tempfile.mkdtemp(dir=root))


# ===================================================================== scatter tables
HEADER = {"site": "Generated", "source": "hypothesis", "period": "te", "height": "hm0", "units": "m, s",
          "values": "percent", "directions": "merged", "rows": "period", "tide": "-0.8 0.5; 0.8 0.5"}
HEADER_CHOICES = {"period": ["te", "tp", "tz", "t02", "T_e", "x", ""], "height": ["hm0", "hs", "h13", ""],
                  "units": ["m, s", "s, m", "ft, s", "m;s", ""], "values": ["percent", "probability", "counts", "?"],
                  "rows": ["period", "height", "diagonal"], "tide": ["0 1", "-0.8 0.5; 0.8 0.5", "1 0.4", "a b",
                                                                     "nan 1", "0 1; 0 0", ""]}
cell_text = st.one_of(
    st.floats(min_value=0, max_value=20, allow_nan=False).map(lambda v: f"{v:.3g}"),
    st.sampled_from(["0", "", " ", "nan", "inf", "-1", "1e309", "x", "1,5", "-0", "1e-300", "100"]),
    number_texts,
)


@st.composite
def scatter_text(draw) -> str:
    header = dict(HEADER)
    for key in draw(st.lists(st.sampled_from(sorted(HEADER)), max_size=3)):
        op = draw(st.sampled_from(["drop", "choice", "text"]))
        if op == "drop":
            header.pop(key, None)
        elif op == "choice" and key in HEADER_CHOICES:
            header[key] = draw(st.sampled_from(HEADER_CHOICES[key]))
        else:
            header[key] = draw(short_text)
    n_rows, n_cols = draw(st.integers(0, 5)), draw(st.integers(0, 5))
    cols = draw(st.one_of(
        st.just([f"{0.5 + j:g}" for j in range(n_cols)]),
        st.lists(st.one_of(number_texts, st.sampled_from(["1", "1", "2"])), min_size=n_cols, max_size=n_cols)))
    rows = draw(st.one_of(
        st.just([f"{4 + 2 * i:g}" for i in range(n_rows)]),
        st.lists(number_texts, min_size=n_rows, max_size=n_rows)))
    values = [[draw(cell_text) for _ in cols] for _ in rows]
    if rows and cols and header.get("values") == "percent" and draw(st.booleans()):
        # a table that can add up: percent cells of a random split of 100
        w = np.asarray(draw(st.lists(st.floats(0, 1), min_size=len(rows) * len(cols),
                                     max_size=len(rows) * len(cols))))
        w = 100 * w / w.sum() if w.sum() > 0 else np.full(w.shape, 100 / w.size)
        values = [[f"{w[i * len(cols) + j]:.6f}" for j in range(len(cols))] for i in range(len(rows))]
    if values and draw(st.booleans()):  # a ragged row
        values[draw(st.integers(0, len(values) - 1))].append("1")
    lines = [f"# {k}: {v}" for k, v in header.items()]
    if draw(st.booleans()):
        lines.insert(draw(st.integers(0, len(lines))), "# " + draw(short_text))
    lines.append(",".join(["Te_s", *cols]))
    lines += [",".join([r, *v]) for r, v in zip(rows, values)]
    text = "\n".join(lines) + "\n"
    if draw(st.integers(0, 9)) == 0:
        text = "\ufeff" + text.replace("\n", "\r\n")
    return text


@profile(max_examples=450)
@given(scatter_text(), st.sampled_from([b"", b"\xff\xfe\x00", None]))
def test_generated_scatter_tables_load_or_raise(tmp_path_factory, text, raw):
    from moorfat.waves.scatter import annual_energy, energy_per_cell, load_scatter_table

    folder = _folder(tmp_path_factory.getbasetemp())
    path = folder / "table.csv"
    if raw is None:
        path.write_text(text, encoding="utf-8")
    else:
        path.write_bytes(raw + text.encode("utf-8"))
    with time_limit(10.0):
        try:
            table = load_scatter_table(path)
        except InputError as exc:
            event(f"refused: {exc.key}".split(",")[0][:40])
            assert "\n" not in str(exc)
            return
        event("accepted")
        assert np.all(np.isfinite(table.probability)) and table.probability.sum() == pytest.approx(1.0)
        try:
            energy = energy_per_cell(table)
            total = annual_energy(table)
        except InputError as exc:  # e.g. a Te cell no spectrum shape can reach
            assert "\n" not in str(exc)
            return
        assert np.all(np.isfinite(energy)) and math.isfinite(total) and total >= 0


@profile(max_examples=60)
@given(scatter_text(), st.lists(st.sampled_from(["--list", "--json", "--min-probability", "--depth",
                                                 "--energy-fraction", "--kind"]), max_size=3, unique=True),
       st.lists(number_texts, min_size=3, max_size=3), st.sampled_from(["jonswap", "pm", "torsethaugen", "x"]))
def test_generated_site_command(tmp_path_factory, text, options, numbers, kind):
    folder = _folder(tmp_path_factory.getbasetemp())
    path = folder / "table.csv"
    path.write_text(text)
    argv = ["site", str(path)]
    for opt, num in zip(options, numbers + numbers):
        if opt == "--list":
            argv.append(opt)
        elif opt == "--json":
            argv += [opt, str(folder / "out.json")]
        elif opt == "--kind":
            argv += [opt, kind]
        else:
            argv += [opt, num]
    code, err = _main(argv)
    assert_allowed_exit(code, err, " ".join(argv))
    if code == 0 and "--json" in options:
        assert_json_finite(folder / "out.json")
    assert_no_partial_files(folder)


# ====================================================================== curve files
FORMS = {"stress": {"m": 3.0, "a_D": 1.0e12}, "linear": {"m1": 3.0, "log10_a1": 12.164},
         "bilinear": {"m1": 3.0, "log10_a1": 12.164, "m2": 5.0, "log10_a2": 15.606, "n_switch": 1.0e7},
         "tension_ratio": {"M": 3.0, "K": 1000.0}}
param_values = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                         st.sampled_from([0.0, -1.0, 1e-300, 1e300, 1e308, 3.0, "3", "x", True]),
                         st.integers(-(2**63), 2**63 - 1))


@st.composite
def curve_toml(draw) -> str:
    form = draw(st.sampled_from([*FORMS, "cubic"]))
    params = dict(FORMS.get(form, FORMS["linear"]))
    for key in draw(st.lists(st.sampled_from([*params, "K", "log10_K", "mean_load_slope", "extra"]), max_size=3)):
        if draw(st.booleans()):
            params[key] = draw(param_values)
        else:
            params.pop(key, None)
    meta = {"family": "gen", "standard": "hypothesis", "edition": "1", "table": "1", "form": form}
    for key in draw(st.lists(st.sampled_from(sorted(meta)), max_size=2)):
        meta.pop(key, None)
    units = {p: "-" for p in params}
    if draw(st.integers(0, 5)) == 0 and units:
        units.pop(next(iter(units)))
    from generated import _toml_value

    lines = ["[meta]"] + [f"{k} = {_toml_value(v)}" for k, v in meta.items()]
    lines += ["[meta.units]"] + [f'"{k}" = "{v}"' for k, v in units.items()]
    lines += ["[curves.c]"] + [f'"{k}" = {_toml_value(v)}' for k, v in params.items()]
    return "\n".join(lines) + "\n"


@st.composite
def curve_csv(draw) -> str:
    form = draw(st.sampled_from([*FORMS, "cubic"]))
    params = dict(FORMS.get(form, FORMS["linear"]))
    names = list(params)
    header = ["name", *names]
    units = ["[-]"] + [draw(st.sampled_from(["[-]", "[MPa]", "-", ""])) for _ in names]
    rows = [["c", *[draw(st.one_of(st.just(repr(params[n])), number_texts)) for n in names]]]
    if draw(st.booleans()):
        rows.append(["d", *[draw(number_texts) for _ in names[: draw(st.integers(0, len(names)))]]])
    lines = [f"# generated curve, form {form}", f"# family=gen form={form} component=chain"]
    if draw(st.integers(0, 5)) == 0:
        lines = lines[:1]
    lines += [",".join(header), ",".join(units)] + [",".join(r) for r in rows]
    return "\n".join(lines) + "\n"


@profile(max_examples=350)
@given(st.one_of(curve_toml().map(lambda t: ("toml", t)), curve_csv().map(lambda t: ("csv", t))))
def test_generated_curve_files_load_or_raise(tmp_path_factory, case):
    from moorfat.fatigue.curves import load_curve_file

    suffix, text = case
    path = _folder(tmp_path_factory.getbasetemp()) / f"curve.{suffix}"
    path.write_text(text)
    with time_limit(10.0):
        try:
            curves = load_curve_file(path)
        except InputError as exc:
            event("refused")
            assert "\n" not in str(exc)
            return
        event("accepted")
        for curve in curves.values():
            x = np.array([1e-3, 0.1, 1.0, 10.0, 100.0, 1e3])
            kw = {"mean_load_ratio": 0.2} if curve.mean_load_slope else {}
            n = curve.cycles_to_failure(x, **kw)
            assert not np.any(np.isnan(n)) and np.all(n >= 0), (curve, n)


@pytest.fixture(scope="module")
def tension_csv(tmp_path_factory):
    t = np.arange(0.0, 600.0, 0.2)
    rng = np.random.default_rng(3)
    tension = 1e6 + 2e5 * np.sin(0.8 * t) + 5e4 * rng.standard_normal(len(t))
    path = tmp_path_factory.mktemp("tension") / "tension.csv"
    path.write_text("time,tension_fairlead\n" + "\n".join(f"{a:.2f},{b:.3f}" for a, b in zip(t, tension)))
    return path


@profile(max_examples=220)
@given(st.one_of(curve_toml().map(lambda t: ("toml", t)), st.sampled_from([("name", "dnv-studless-chain"),
                                                                          ("name", "api-studless-chain"),
                                                                          ("name", "dnv-no-such")])),
       st.dictionaries(st.sampled_from(["--diameter", "--mbs", "--skip", "--corrosion-allowance",
                                        "--corroded-fraction", "--m", "--n-ref"]), number_texts, max_size=4),
       st.sampled_from([None, "R4", "R3S", "R9", "r5"]),
       st.sampled_from(["tension_fairlead", "tension_pto", "eta"]), st.booleans())
def test_generated_fatigue_command(tmp_path_factory, tension_csv, curve, options, grade, signal, json_out):
    folder = _folder(tmp_path_factory.getbasetemp())
    kind, text = curve
    if kind == "toml":
        (folder / "c.toml").write_text(text)
        text = str(folder / "c.toml")
    argv = ["fatigue", str(tension_csv), "--curve", text, "--signal", signal]
    options.setdefault("--diameter", "0.076")
    for opt, value in options.items():
        argv += [f"{opt}={value}"]
    if grade:
        argv += ["--grade", grade]
    if json_out:
        argv += ["--json", str(folder / "f.json")]
    code, err = _main(argv)
    assert_allowed_exit(code, err, " ".join(argv))
    if code == 0 and json_out:
        assert_json_finite(folder / "f.json")
    assert_no_partial_files(folder)


# =================================================================== wave records
@st.composite
def wave_record_text(draw) -> tuple[str, float]:
    n = draw(st.integers(0, 400))
    dt = draw(st.sampled_from([0.1, 0.25, 0.5, 1e-9, 1e6]))
    t = np.arange(n) * dt + draw(st.sampled_from([0.0, 100.0, -5.0]))
    eta = draw(st.sampled_from([0.0, 0.5, 2.0, 1e300])) * np.sin(draw(st.sampled_from([0.3, 0.8, 2.5, 20.0])) * t)
    rows = [[repr(float(a)), repr(float(b))] for a, b in zip(t, eta)]
    for _ in range(draw(st.integers(0, 3))):
        if rows:
            i, j = draw(st.integers(0, len(rows) - 1)), draw(st.integers(0, 1))
            rows[i][j] = draw(number_texts)
    head = draw(st.sampled_from(["time,eta", "t,eta", "time", "eta,time", ""]))
    sep = draw(st.sampled_from([",", ";"]))
    text = (head + "\n" if head else "") + "\n".join(sep.join(r) for r in rows) + "\n"
    return text, float(n * dt)


@profile(max_examples=220)
@given(wave_record_text(), st.sampled_from([60.0, 150.0, 1e5]))
def test_generated_wave_records_read_and_check_or_raise(tmp_path_factory, sphere_device, case, duration):
    from moorfat.inputs.validation import check_record
    from moorfat.model.environment import Environment
    from moorfat.sim.record import RecordSpec
    from moorfat.sim.simulation import SimulationSettings
    from moorfat.waves import read_wave_record
    from moorfat.waves.specs import MeasuredRecord

    text, _ = case
    path = _folder(tmp_path_factory.getbasetemp()) / "eta.csv"
    path.write_text(text)
    with time_limit(10.0):
        try:
            record = read_wave_record(path)
        except InputError as exc:
            event("refused by the reader")
            assert "\n" not in str(exc)
            return
        assert np.all(np.isfinite(record.eta)) and record.dt > 0
        spec = RecordSpec(device=sphere_device, environment=Environment(water_depth=60.0),
                          waves=MeasuredRecord(file=str(path)), settings=SimulationSettings(duration=duration, dt=0.1),
                          source="gen.toml")
        problems = check_record(spec)
        event("refused by the rules" if problems else "accepted")
        for p in problems:
            assert "\n" not in p.to_error().args[0]
        if not problems:
            assert record.duration >= duration - 1e-6


def test_accepted_wave_record_runs_finite(tmp_path, sphere_hydro):
    """A record the checks accept runs to finite outputs (one real run: the impulse response is costly)."""
    text = (examples_folder() / "sphere-irregular.toml").read_text()
    t = np.arange(0, 160.05, 0.1)
    (tmp_path / "eta.csv").write_text("time,eta\n" + "\n".join(f"{a:.2f},{0.5 * np.sin(0.8 * a):.6f}" for a in t))
    text = text.replace('kind = "irregular"', 'kind = "record"\nfile = "eta.csv"').replace("duration = 1800.0",
                                                                                           "duration = 150.0")
    for line in ('spectrum = "jonswap"\n', "seed = 1\n"):
        text = text.replace(line, "")
    text = "\n".join(ln for ln in text.splitlines() if not ln.startswith(("hs =", "tp =")))
    (tmp_path / "rec.toml").write_text(text)
    from moorfat.inputs import config as config

    cfg = config.load(tmp_path / "rec.toml")
    ds = config.run(cfg, hydro=sphere_hydro)
    assert np.all(np.isfinite(ds.heave.values)) and float(ds.heave.std()) > 0.05
    with pytest.raises(InputError) as info:  # longer than the record: calm after it
        config.load(tmp_path / "rec.toml", ["simulation.duration=300"])
    assert info.value.rule == "record-length"
    (tmp_path / "fast.csv").write_text("time,eta\n" + "\n".join(f"{a:.2f},{0.5 * np.sin(6.0 * a):.6f}" for a in t))
    with pytest.raises(InputError) as info:  # all its energy above the BEM range
        config.load(tmp_path / "rec.toml", ['waves.file="fast.csv"'])
    assert info.value.rule == "record-bem-band"


# ================================================================ command options
SPECTRUM_OPTIONS = ["--hs", "--tp", "--te", "--tz", "--t01", "--gamma", "--ratio", "--omega-max"]


@profile(max_examples=250)
@given(st.dictionaries(st.sampled_from(SPECTRUM_OPTIONS), number_texts, max_size=4),
       st.sampled_from(["jonswap", "pm", "torsethaugen", "tabulated", "JONSWAP", "x", ""]),
       st.sampled_from(["moments", "ratio", "other"]), st.sampled_from(["exact", "dnv", "other"]))
def test_generated_spectrum_options(options, kind, method, normalisation):
    argv = ["spectrum", "--kind", kind, "--tp-method", method, "--normalisation", normalisation]
    for opt, value in options.items():
        argv.append(f"{opt}={value}")
    code, err = _main(argv)
    assert_allowed_exit(code, err, " ".join(argv))


@profile(max_examples=120)
@given(st.lists(st.one_of(st.sampled_from(["simulate", "site", "fatigue", "spectrum", "site-fatigue", "examples",
                                           "--out", "--set", "--max-memory", "--debug", "--help", "-x", "--plot"]),
                          number_texts, short_text), max_size=6))
def test_generated_argument_lists(tmp_path_factory, argv):
    """Arbitrary argument lists: usage errors are one line too (argparse's own message)."""
    if "--debug" in argv:
        argv = [a for a in argv if a != "--debug"]
    if "--help" in argv or "-h" in argv:
        return  # help prints many lines on stdout and exits 0
    folder = _folder(tmp_path_factory.getbasetemp())
    argv = [str(folder / "x") if a == "--out-dir" else a for a in argv]
    code, err = _main(argv)
    if code == 2 and not err.strip():  # bare `moorfat` prints the help
        return
    assert_allowed_exit(code, err, repr(argv))


@pytest.fixture(scope="module")
def tiny_site(tmp_path_factory):
    folder = tmp_path_factory.mktemp("site")
    (folder / "one.csv").write_text(
        "# site: one cell\n# source: generated\n# period: tp\n# height: hm0\n# units: m, s\n# values: percent\n"
        "# directions: merged\n# rows: period\nTp_s,1.5\n8,100\n")
    cfg = (examples_folder() / "sphere-irregular.toml").read_text().replace("duration = 1800.0", "duration = 120.0")
    (folder / "case.toml").write_text(cfg)
    return folder


@profile(max_examples=25)
@given(st.dictionaries(st.sampled_from(["--min-probability", "--n-seeds", "--dff", "--workers", "--max-memory"]),
                       st.one_of(number_texts, st.sampled_from(["1", "2", "0.5", "2G", "1k"])), max_size=3),
       st.booleans())
def test_generated_site_fatigue_options(tmp_path_factory, tiny_site, options, plot):
    """``site-fatigue`` with generated options over a one-cell site (one 120 s record)."""
    options = dict(options)
    if "--workers" in options:
        options["--workers"] = options["--workers"] if options["--workers"] in ("0", "-1", "x", "nan") else "1"
    else:
        options["--workers"] = "1"
    if options.get("--n-seeds") not in (None, "0", "-1", "x", "nan", "1", "2"):
        options["--n-seeds"] = "2"
    folder = _folder(tmp_path_factory.getbasetemp())
    argv = ["site-fatigue", str(tiny_site / "case.toml"), "--site", str(tiny_site / "one.csv"), "--out",
            str(folder / "out")] + [f"{k}={v}" for k, v in options.items()]
    if plot:
        argv += ["--plot", str(folder / "damage.png")]
    code, err = _main(argv)
    assert_allowed_exit(code, err, " ".join(argv))
    if code == 0:
        assert_json_finite(folder / "out" / "site_fatigue.json")
    assert_no_partial_files(folder)
