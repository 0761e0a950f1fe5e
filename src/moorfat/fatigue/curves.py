"""S-N / T-N fatigue curves and the mooring components that carry them.

Layers (as in pvlib): small frozen dataclasses (:class:`SNCurve`, :class:`Component`)
over plain data files. Every number taken from a standard lives in a data file under the
top-level ``sn_curves/`` folder (header citing the standard, edition and table, every
field with a unit; provenance in ``sn_curves/README.md``) and is read by one validating
loader, :func:`load_curve`, by short name (``"dnv-studless-chain"``) or by path.

Conventions
-----------
* Curves are written for **ranges**, never amplitudes: ``s`` is the nominal stress
  *range* [MPa] (peak to trough) for ``variable == "stress"``; ``R`` is the tension
  *range* divided by the minimum breaking strength [-] for ``variable == "tension_ratio"``
  (API RP 2SK form ``N R**M = K``).
* A curve has one or two slopes. With two (DNV-RP-C203 bilinear curves) the first slope
  ``m1`` holds for ``N <= n_switch`` and the second for ``N > n_switch``.
* Tension-ratio curves may let ``K`` depend on the mean load ratio
  ``Lm = mean tension / MBS``: ``log10 K = log10_K - mean_load_slope * Lm`` (the form API
  RP 2SK uses for wire rope). No such coefficients ship with moorfat (see the user guide,
  "Sites, spectra and fatigue").
* Chain nominal stress uses the two-leg cross-section ``A = 2 * pi * d**2 / 4``; the
  diameter may be reduced by a fraction of the corrosion allowance.

File formats
------------
TOML (``[meta]`` with ``family``, ``standard``, ``edition``, ``table``, ``form``, a
``[meta.units]`` table naming the unit of every parameter, and ``[curves.<key>]``) or CSV
(comment header, a ``# family=... form=... component=...`` line, a header row and a units
row in brackets). Forms: ``stress`` (``m``, ``a_D``), ``linear`` (``m1``, ``log10_a1``),
``bilinear`` (``m1``, ``log10_a1``, ``m2``, ``log10_a2``, ``n_switch``), ``tension_ratio``
(``M`` and ``K`` or ``log10_K``; optional ``mean_load_slope``).
"""

from __future__ import annotations

import csv
import functools
import io
import logging
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

import numpy as np

from ..datafiles import data_folder
from ..errors import InputError
from .factors import (  # noqa: F401 (re-exported: the grade factors and DFFs live in moorfat.fatigue.factors)
    chain_mbs,
    check_number,
    design_fatigue_factor,
    load_chain_grades,
    load_design_fatigue_factors,
)

logger = logging.getLogger(__name__)

__all__ = [
    "SNCurve",
    "Component",
    "available_curves",
    "load_curve",
    "load_curve_file",
    "load_chain_grades",
    "chain_mbs",
    "make_component",
    "load_design_fatigue_factors",
    "design_fatigue_factor",
]

#: Allowed relative disagreement between a stated chain MBS and its grade formula.
MBS_TOLERANCE: float = 0.01
#: Allowed relative mismatch of the two segments of a bilinear curve at ``n_switch``.
CONTINUITY_TOLERANCE: float = 0.02

_FORMS = {
    "stress": ("m", "a_D"),
    "linear": ("m1", "log10_a1"),
    "bilinear": ("m1", "log10_a1", "m2", "log10_a2", "n_switch"),
    "tension_ratio": ("M",),
}
_VARIABLE = {"stress": "stress", "linear": "stress", "bilinear": "stress", "tension_ratio": "tension_ratio"}
# parameters that may be zero or negative (log10 intercepts, mean-load slope >= 0)
_ANY_SIGN = {"log10_a1", "log10_a2", "log10_K"}
_NON_NEGATIVE = {"mean_load_slope"}
#: Ranges of the parameters, far beyond published curves (inverse slopes 3 to 5,
#: intercepts of 10 to 20 decades); they keep a typo from overflowing the formulas.
_PARAMETER_RANGES = {"m": (0.1, 100.0), "m1": (0.1, 100.0), "m2": (0.1, 100.0), "M": (0.1, 100.0),
                     "log10_a1": (-1000.0, 1000.0), "log10_a2": (-1000.0, 1000.0), "log10_K": (-1000.0, 1000.0),
                     "a_D": (1e-300, 1e300), "K": (1e-300, 1e300), "n_switch": (1.0, 1e30),
                     "mean_load_slope": (0.0, 1000.0)}


@dataclass(frozen=True)
class SNCurve:
    """A one- or two-slope fatigue curve ``N = 10**log10_a * x**(-m)``.

    Parameters
    ----------
    name : str
        Short name (``"dnv-studless-chain"``).
    variable : {"stress", "tension_ratio"}
        What ``x`` is: nominal stress *range* [MPa], or tension *range* / MBS [-].
    slopes : tuple of float
        Inverse slopes ``(m1,)`` or ``(m1, m2)`` [-].
    log10_intercepts : tuple of float
        ``log10`` of the intercepts ``(a1,)`` or ``(a1, a2)`` [log10(cycles * unit**m)].
    n_switch : float or None
        Number of cycles where the slope changes (bilinear curves only) [cycles].
    mean_load_slope : float
        ``b`` in ``log10 K = log10_a1 - b * Lm`` (tension-ratio curves only) [-].
    component : str or None
        Component kind the curve is for (``"chain"``, ``"rope"``, ``"structural"``).
    source : str
        Standard, edition and table the numbers come from, and the file.
    description : str
        Human-readable description.
    """

    name: str
    variable: str
    slopes: tuple[float, ...]
    log10_intercepts: tuple[float, ...]
    n_switch: float | None = None
    mean_load_slope: float = 0.0
    component: str | None = None
    source: str = ""
    description: str = ""

    @property
    def m(self) -> float:
        """First (high-stress) inverse slope ``m1`` [-]."""
        return self.slopes[0]

    @property
    def switch_range(self) -> float | None:
        """Range ``x`` at which a bilinear curve changes slope, or None [MPa or -]."""
        if self.n_switch is None or len(self.slopes) < 2:
            return None
        with np.errstate(over="ignore"):
            return float(np.power(10.0, (self.log10_intercepts[0] - math.log10(self.n_switch)) / self.slopes[0]))

    def cycles_to_failure(self, x, *, mean_load_ratio=None) -> np.ndarray:
        """Number of cycles to failure at range ``x``.

        Parameters
        ----------
        x : array_like
            Stress range [MPa] or tension-range ratio [-] (a *range*, not an amplitude),
            any shape.
        mean_load_ratio : array_like, optional
            Mean tension / MBS [-], broadcastable to ``x``; used only by curves with a
            ``mean_load_slope`` (required there).

        Returns
        -------
        numpy.ndarray
            Cycles to failure, shape of ``x``; ``inf`` where ``x <= 0``.
        """
        x = np.asarray(x, dtype=float)
        log10_a1 = self.log10_intercepts[0]
        if self.mean_load_slope:
            if mean_load_ratio is None:
                raise InputError("this curve's K depends on the mean load: give mean_load_ratio", key=self.name)
            log10_a1 = log10_a1 - self.mean_load_slope * np.asarray(mean_load_ratio, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            logx = np.log10(np.where(x > 0, x, np.nan))
            log_n = log10_a1 - self.slopes[0] * logx
            if len(self.slopes) > 1 and self.n_switch is not None:
                log_n2 = self.log10_intercepts[1] - self.slopes[1] * logx
                log_n = np.where(log_n > math.log10(self.n_switch), log_n2, log_n)
            n = np.power(10.0, log_n)
        return np.where(x > 0, n, np.inf)

    def __call__(self, x, *, mean_load_ratio=None) -> np.ndarray:
        return self.cycles_to_failure(x, mean_load_ratio=mean_load_ratio)


@dataclass(frozen=True)
class Component:
    """A mooring component (chain segment, rope, tether) with its fatigue curve.

    Build it with :func:`make_component`, which checks the MBS against the grade formula.

    Parameters
    ----------
    name : str
        Label (``"tether"``, ``"chain near anchor"``).
    curve : SNCurve
        Fatigue curve.
    diameter : float
        Nominal diameter [m].
    kind : str
        ``"chain"`` (two-leg area ``2 pi d^2 / 4``), ``"rope"`` or ``"structural"``
        (area ``pi d^2 / 4``).
    grade : str or None
        Chain grade (``"R4"``) or None.
    mbs : float or None
        Minimum breaking strength [N].
    corrosion_allowance : float
        Diameter reduction over the service life [m].
    corroded_fraction : float
        Fraction of the corrosion allowance removed for the fatigue check [-] (0 = new).
    area : float or None
        Explicit nominal cross-section overriding the diameter formula [m^2].
    """

    name: str
    curve: SNCurve
    diameter: float
    kind: str = "chain"
    grade: str | None = None
    mbs: float | None = None
    corrosion_allowance: float = 0.0
    corroded_fraction: float = 0.0
    area: float | None = None

    @property
    def effective_diameter(self) -> float:
        """Diameter used for the stress: nominal minus the corroded allowance [m]."""
        return self.diameter - self.corroded_fraction * self.corrosion_allowance

    @property
    def nominal_area(self) -> float:
        """Nominal cross-section carrying the tension [m^2]."""
        if self.area is not None:
            return self.area
        legs = 2.0 if self.kind == "chain" else 1.0
        return legs * math.pi * self.effective_diameter**2 / 4.0

    def curve_variable(self, tension_range) -> np.ndarray:
        """Convert tension ranges [N] into the curve's variable (MPa or ratio to MBS)."""
        tension_range = np.asarray(tension_range, dtype=float)
        if self.curve.variable == "stress":
            return tension_range / self.nominal_area / 1.0e6
        if self.mbs is None:
            raise InputError("a tension-ratio curve needs the component's MBS", key=f"{self.name}.mbs")
        return tension_range / self.mbs

    def cycles_to_failure(self, tension_range, *, mean_tension=None) -> np.ndarray:
        """Cycles to failure for tension ranges [N] (ranges, not amplitudes).

        Parameters
        ----------
        tension_range : array_like
            Tension ranges [N], any shape.
        mean_tension : array_like, optional
            Cycle mean tensions [N], for curves whose K depends on the mean load.

        Returns
        -------
        numpy.ndarray
            Cycles to failure, shape of ``tension_range``.
        """
        lm = None
        if self.curve.mean_load_slope:
            if mean_tension is None or self.mbs is None:
                raise InputError("mean tension and MBS needed for this curve", key=f"{self.name}.mean_tension")
            lm = np.asarray(mean_tension, dtype=float) / self.mbs
        return self.curve.cycles_to_failure(self.curve_variable(tension_range), mean_load_ratio=lm)

    def __call__(self, tension_range, *, mean_tension=None) -> np.ndarray:
        return self.cycles_to_failure(tension_range, mean_tension=mean_tension)


# ----------------------------------------------------------------------------- loading
def _folder() -> Path:
    return data_folder("sn_curves")


def _build_curve(name: str, params: Mapping, *, form: str, component: str | None, source: str, key: str,
                 cite: str = "", description: str = "") -> SNCurve:
    if form not in _FORMS:
        raise InputError(f"unknown curve form; allowed: {sorted(_FORMS)}", source=source, key="form", value=form)
    required = list(_FORMS[form])
    if form == "tension_ratio" and "K" not in params and "log10_K" not in params:
        required.append("K")
    values: dict[str, float] = {}
    for p in required + [q for q in ("K", "log10_K", "mean_load_slope") if q in params and form == "tension_ratio"]:
        if p not in params or params[p] in (None, ""):
            raise InputError(f"missing parameter {p!r}; required for form {form!r}: {required}",
                             source=source, key=f"{key}.{p}")
        allow = "any" if p in _ANY_SIGN else "non-negative" if p in _NON_NEGATIVE else "positive"
        raw = params[p]
        if isinstance(raw, str):
            try:
                raw = float(raw)
            except ValueError:
                raise InputError("must be a number", source=source, key=f"{key}.{p}", value=params[p]) from None
        values[p] = check_number(raw, source=source, key=f"{key}.{p}", allow=allow)
        low, high = _PARAMETER_RANGES.get(p, (None, None))
        if (low is not None and values[p] < low) or (high is not None and values[p] > high):
            raise InputError(f"out of range: allowed {low:g} <= {p} <= {high:g}", source=source, key=f"{key}.{p}",
                             value=values[p], rule="range")
    common = dict(name=name, variable=_VARIABLE[form], component=component, source=cite or source,
                  description=description)
    if form == "stress":
        return SNCurve(slopes=(values["m"],), log10_intercepts=(math.log10(values["a_D"]),), **common)
    if form == "linear":
        return SNCurve(slopes=(values["m1"],), log10_intercepts=(values["log10_a1"],), **common)
    if form == "bilinear":
        curve = SNCurve(slopes=(values["m1"], values["m2"]), log10_intercepts=(values["log10_a1"], values["log10_a2"]),
                        n_switch=values["n_switch"], **common)
        # continuity in log space (no overflow for extreme parameters)
        log_s = (values["log10_a1"] - math.log10(values["n_switch"])) / values["m1"]
        diff = values["log10_a2"] - values["m2"] * log_s - math.log10(values["n_switch"])
        if not (abs(diff) < 1.0 and abs(10.0**diff - 1.0) <= CONTINUITY_TOLERANCE):
            n2 = f"10^{diff + math.log10(values['n_switch']):.4g}"
            raise InputError(
                f"the two segments disagree at n_switch (second gives {n2} cycles); "
                f"allowed mismatch {CONTINUITY_TOLERANCE:.0%}", source=source, key=f"{key}.log10_a2",
                value=values["log10_a2"])
        return curve
    log10_k = values["log10_K"] if "log10_K" in values else math.log10(values["K"])
    return SNCurve(slopes=(values["M"],), log10_intercepts=(log10_k,),
                   mean_load_slope=values.get("mean_load_slope", 0.0), **common)


def _read_toml(path: Path) -> dict[str, SNCurve]:
    src = str(path)
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"not valid TOML: {exc}", source=src) from None
    meta = data.get("meta")
    if not isinstance(meta, dict):
        raise InputError("missing [meta] table (family, standard, edition, table, form, units)", source=src, key="meta")
    for k in ("family", "standard", "edition", "table", "form"):
        if not meta.get(k):
            raise InputError("missing metadata field", source=src, key=f"meta.{k}")
    form = meta["form"]
    units = meta.get("units", {})
    curves = data.get("curves")
    if not isinstance(curves, dict) or not curves:
        raise InputError("no [curves.<name>] tables", source=src, key="curves")
    out = {}
    cite = f"{meta['standard']}, {meta['edition']}, {meta['table']} ({path.name})"
    for key, params in curves.items():
        if not isinstance(params, dict):
            raise InputError("must be a table of parameters", source=src, key=f"curves.{key}")
        for p in params:
            if p not in ("description", "component") and p not in units:
                raise InputError("parameter has no unit in [meta.units]", source=src, key=f"curves.{key}.{p}")
        name = f"{meta['family']}-{key}".lower()
        out[name] = _build_curve(name, params, form=form, component=params.get("component", meta.get("component")),
                                 source=src, cite=cite,
                                 key=f"curves.{key}", description=str(params.get("description", "")))
    return out


def _read_csv(path: Path) -> dict[str, SNCurve]:
    src = str(path)
    lines = path.read_text().splitlines()
    comments = [ln[1:].strip() for ln in lines if ln.startswith("#")]
    body = [ln for ln in lines if ln.strip() and not ln.startswith("#")]
    meta: dict[str, str] = {}
    for c in comments:
        for tok in c.split():
            if "=" in tok:
                k, v = tok.split("=", 1)
                meta[k.strip()] = v.strip()
    for k in ("family", "form"):
        if k not in meta:
            raise InputError(f"missing '# {k}=...' header line", source=src, key=k)
    if not comments:
        raise InputError("missing header comment citing the source", source=src)
    rows = list(csv.reader(io.StringIO("\n".join(body))))
    if len(rows) < 3:
        raise InputError("needs a header row, a units row and at least one curve", source=src)
    header, unit_row = [h.strip() for h in rows[0]], [u.strip() for u in rows[1]]
    if len(unit_row) != len(header) or not all(u.startswith("[") and u.endswith("]") for u in unit_row):
        raise InputError("second row must give a [unit] for every column", source=src, key="units", value=unit_row)
    if "name" not in header:
        raise InputError("missing 'name' column", source=src, key="name")
    cite = f"{' '.join(comments[:2])} ({path.name})"
    out = {}
    for i, row in enumerate(rows[2:], start=3):
        rec = dict(zip(header, (c.strip() for c in row)))
        if len(row) != len(header):
            raise InputError(f"row {i} has {len(row)} fields, header has {len(header)}", source=src, key=f"row {i}")
        name = f"{meta['family']}-{rec['name']}".lower()
        out[name] = _build_curve(name, rec, form=meta["form"], component=meta.get("component"), source=src, cite=cite,
                                 key=f"row {i} ({rec['name']})")
    return out


def load_curve_file(path: str | Path) -> dict[str, SNCurve]:
    """Read and validate every curve of one data file.

    Parameters
    ----------
    path : str or pathlib.Path
        ``.toml`` or ``.csv`` file in the format described in the module docstring.

    Returns
    -------
    dict of str to SNCurve
        Curves by short name (``family-key``, lower case).

    Raises
    ------
    moorfat.errors.InputError
        Missing or non-positive parameter, missing unit or metadata, discontinuous
        bilinear curve; the message names the file, the field, the value and what is
        allowed.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("curve file not found", source=str(path), rule="file")
    if path.suffix.lower() == ".toml":
        return _read_toml(path)
    if path.suffix.lower() == ".csv":
        return _read_csv(path)
    raise InputError("curve files must be .toml or .csv", source=str(path), value=path.suffix)


_NON_CURVE_FILES = {"chain_grades.toml", "design_fatigue_factors.toml", "uls_factors.toml", "line_materials.toml",
                    "end_stops.toml"}


def _bundled() -> dict[str, SNCurve]:
    return dict(_bundled_curves())


@functools.lru_cache(maxsize=1)
def _bundled_curves() -> dict[str, SNCurve]:
    """The bundled curves, read once per process (package data; the curves are frozen)."""
    out: dict[str, SNCurve] = {}
    for p in sorted(_folder().iterdir()):
        if p.suffix in (".toml", ".csv") and p.name not in _NON_CURVE_FILES:
            out.update(load_curve_file(p))
    return out


def available_curves() -> list[str]:
    """Short names of the bundled curves (sorted)."""
    return sorted(_bundled())


def load_curve(name_or_path: str | Path | SNCurve) -> SNCurve:
    """Return a curve by bundled short name, by ``path`` or by ``path#key``.

    Parameters
    ----------
    name_or_path : str, pathlib.Path or SNCurve
        ``"dnv-studless-chain"``, ``"dnv-c203-cp-d"``, ``"my_curves.toml#tether"``
        (``#key`` picks one curve of a multi-curve file; a one-curve file needs none).
        An :class:`SNCurve` is returned unchanged.

    Returns
    -------
    SNCurve

    Raises
    ------
    moorfat.errors.InputError
        Unknown name (the message lists the bundled ones) or invalid file.
    """
    if isinstance(name_or_path, SNCurve):
        return name_or_path
    text = str(name_or_path)
    file_part, _, key = text.partition("#")
    p = Path(file_part)
    if p.suffix.lower() in (".toml", ".csv") and p.is_file():
        curves = load_curve_file(p)
        if key:
            matches = [c for n, c in curves.items() if n == key.lower() or n.endswith("-" + key.lower())]
            if not matches:
                raise InputError(f"no curve {key!r} in file; available: {sorted(curves)}", source=str(p), key=key)
            return matches[0]
        if len(curves) != 1:
            raise InputError(f"file holds several curves, pick one with '#name': {sorted(curves)}", source=str(p))
        return next(iter(curves.values()))
    bundled = _bundled()
    if text.lower() in bundled:
        return bundled[text.lower()]
    raise InputError(f"unknown curve; bundled curves: {sorted(bundled)} (or give a .toml/.csv path)",
                     key="curve", value=text)


def make_component(*, curve: str | Path | SNCurve, diameter: float, grade: str | None = None,
                   mbs: float | None = None, name: str | None = None, kind: str | None = None,
                   corrosion_allowance: float = 0.0, corroded_fraction: float = 0.0, area: float | None = None,
                   grades_file: str | Path | None = None, mbs_tolerance: float = MBS_TOLERANCE,
                   source: str | None = None) -> Component:
    """Build and validate a :class:`Component`.

    Parameters
    ----------
    curve : str, pathlib.Path or SNCurve
        Curve name or file (see :func:`load_curve`).
    diameter : float
        Nominal diameter [m].
    grade : str, optional
        Chain grade (``"R3"``, ``"R3S"``, ``"R4"``, ``"R4S"``, ``"R5"``): fills the MBS
        from the grade formula, or checks a given ``mbs`` against it.
    mbs : float, optional
        Minimum breaking strength [N].
    name : str, optional
        Label; default the curve name.
    kind : str, optional
        ``"chain"``, ``"rope"`` or ``"structural"``; default from the curve file.
    corrosion_allowance : float
        Diameter reduction over the service life [m].
    corroded_fraction : float
        Share of the allowance removed for the fatigue check, 0..1 [-].
    area : float, optional
        Explicit nominal area [m^2].
    grades_file : str or pathlib.Path, optional
        Alternative chain grades file.
    mbs_tolerance : float
        Largest allowed relative disagreement of ``mbs`` with the grade formula [-].
    source : str, optional
        Where the values came from (config file), for error messages.

    Returns
    -------
    Component

    Raises
    ------
    moorfat.errors.InputError
        Non-positive diameter, MBS disagreeing with the grade formula by more than
        ``mbs_tolerance``, corroded fraction outside 0..1.
    """
    if not isinstance(curve, (str, Path, SNCurve)):
        raise InputError("must be a curve name or file", source=source, key="curve", value=curve, rule="type")
    for key, text in (("name", name), ("grade", grade), ("kind", kind)):
        if text is not None and not isinstance(text, str):
            raise InputError("must be a string", source=source, key=key, value=text, rule="type")
    c = load_curve(curve)
    label = name or c.name
    diameter = check_number(diameter, source=source, key=f"{label}.diameter")
    if mbs is not None:
        mbs = check_number(mbs, source=source, key=f"{label}.mbs")
    if area is not None:
        area = check_number(area, source=source, key=f"{label}.area")
    corroded_fraction = check_number(corroded_fraction, source=source, key=f"{label}.corroded_fraction",
                                      allow="non-negative")
    if not 0.0 <= corroded_fraction <= 1.0:
        raise InputError("must be within 0..1", source=source, key=f"{label}.corroded_fraction", value=corroded_fraction)
    corrosion_allowance = check_number(corrosion_allowance, source=source, key=f"{label}.corrosion_allowance",
                                        allow="non-negative")
    if corroded_fraction * corrosion_allowance >= diameter:
        raise InputError("corroded allowance consumes the whole diameter", source=source,
                         key=f"{label}.corrosion_allowance", value=corrosion_allowance)
    kind = kind or c.component or "structural"
    if grade is not None:
        try:
            formula = chain_mbs(diameter=diameter, grade=grade, grades_file=grades_file)
        except InputError as exc:
            raise InputError(exc.reason, source=source, key=f"{label}.{exc.key}", value=exc.value,
                             rule=exc.rule) from None
        if mbs is None:
            mbs = formula
        elif abs(mbs / formula - 1.0) > mbs_tolerance:
            raise InputError(
                f"disagrees with the grade {grade} formula MBS = {formula:.6g} N by {mbs / formula - 1.0:+.2%}; "
                f"allowed within +-{mbs_tolerance:.0%}", source=source, key=f"{label}.mbs", value=mbs)
    if c.variable == "tension_ratio" and mbs is None:
        raise InputError("a tension-ratio (T-N) curve needs mbs or a chain grade", source=source, key=f"{label}.mbs")
    return Component(name=label, curve=c, diameter=diameter, kind=kind, grade=grade, mbs=mbs,
                     corrosion_allowance=corrosion_allowance, corroded_fraction=corroded_fraction, area=area)
