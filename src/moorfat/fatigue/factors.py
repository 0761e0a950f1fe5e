"""Cited values of the fatigue check other than the curves: the chain grade factors of the
MBS formula and the design fatigue factors.

Both come from data files under ``sn_curves/`` (``chain_grades.toml``,
``design_fatigue_factors.toml``), each value with its source; :func:`check_number` is the
number check of every fatigue data file (curves included, :mod:`moorfat.fatigue.curves`).
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

from ..datafiles import data_folder
from ..errors import InputError

__all__ = ["check_number", "load_chain_grades", "chain_mbs", "load_design_fatigue_factors", "design_fatigue_factor"]


def _folder() -> Path:
    return data_folder("sn_curves")


def check_number(value, *, source: str | None, key: str, allow: str = "positive") -> float:
    """A number of a fatigue data file (or an argument) as a finite float.

    Parameters
    ----------
    value : object
        The value read (a bool or a string is refused).
    source, key : str
        File and key named in the error.
    allow : str
        ``"positive"`` (> 0), ``"non-negative"`` (>= 0) or ``"any"`` (finite).

    Returns
    -------
    float

    Raises
    ------
    moorfat.errors.InputError
        Naming the file, the key, the value and what is allowed.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(float(value)):
        raise InputError("must be a finite number", source=source, key=key, value=value)
    value = float(value)
    if allow == "positive" and value <= 0:
        raise InputError("must be > 0", source=source, key=key, value=value)
    if allow == "non-negative" and value < 0:
        raise InputError("must be >= 0", source=source, key=key, value=value)
    return value


# ----------------------------------------------------------------------------- chain MBS
def load_chain_grades(path: str | Path | None = None) -> dict[str, float]:
    """Grade factors ``c`` of the chain MBS formula [kN/mm^2], by grade name.

    Parameters
    ----------
    path : str or pathlib.Path, optional
        Grades file; default the bundled ``sn_curves/chain_grades.toml``.

    Returns
    -------
    dict of str to float
        ``{"R3": c, ...}``; the formula coefficients under the key ``"_formula"`` as a
        tuple ``(a, b)`` of ``MBS = c d^2 (a - b d)``.
    """
    path = Path(path) if path is not None else _folder() / "chain_grades.toml"
    src = str(path)
    data = tomllib.loads(path.read_text())
    formula = data.get("formula", {})
    a = check_number(formula.get("a"), source=src, key="formula.a")
    b = check_number(formula.get("b"), source=src, key="formula.b", allow="non-negative")
    grades = data.get("grades")
    if not isinstance(grades, dict) or not grades:
        raise InputError("no [grades.<name>] tables", source=src, key="grades")
    out: dict = {g: check_number(v.get("c"), source=src, key=f"grades.{g}.c") for g, v in grades.items()}
    out["_formula"] = (a, b)
    return out


def chain_mbs(*, diameter: float, grade: str, grades_file: str | Path | None = None) -> float:
    """Minimum breaking strength of a chain from its grade formula [N].

    ``MBS = c d^2 (44 - 0.08 d)`` in kN with ``d`` in mm (DNV-OS-E302; the factors ``c``
    and the formula coefficients come from ``sn_curves/chain_grades.toml``).

    Parameters
    ----------
    diameter : float
        Nominal chain diameter [m].
    grade : str
        Grade name, e.g. ``"R4"``.
    grades_file : str or pathlib.Path, optional
        Alternative grades file.

    Returns
    -------
    float
        MBS [N].
    """
    grades = load_chain_grades(grades_file)
    a, b = grades.pop("_formula")
    key = str(grade).upper()
    if key not in grades:
        raise InputError(f"unknown chain grade; allowed: {sorted(grades)}", key="grade", value=grade)
    d = float(diameter) * 1000.0
    mbs = grades[key] * d**2 * (a - b * d) * 1000.0 if math.isfinite(d) and 0 < d < 1e7 else math.nan
    if not (math.isfinite(mbs) and mbs > 0):
        raise InputError(f"outside the range of the grade formula (MBS = c d^2 ({a:g} - {b:g} d) is positive only for "
                         f"d < {a / b:g} mm)", key="diameter", value=diameter, rule="range")
    return mbs


# ----------------------------------------------------------------------------- DFF
def load_design_fatigue_factors(path: str | Path | None = None) -> dict[str, dict]:
    """Design fatigue factors from a cited data file.

    Parameters
    ----------
    path : str or pathlib.Path, optional
        DFF file (schema in ``sn_curves/design_fatigue_factors.toml``); default the
        bundled file, which is empty because no value could be sourced.

    Returns
    -------
    dict of str to dict
        ``{key: {"dff": float, "consequence_class": str, "inspectable": bool,
        "source": str}}``.
    """
    path = Path(path) if path is not None else _folder() / "design_fatigue_factors.toml"
    src = str(path)
    data = tomllib.loads(path.read_text())
    out = {}
    for key, entry in (data.get("factors") or {}).items():
        if not isinstance(entry, dict):
            raise InputError("must be a table", source=src, key=f"factors.{key}")
        if not entry.get("source"):
            raise InputError("every factor must cite its source", source=src, key=f"factors.{key}.source")
        out[key] = dict(entry, dff=check_number(entry.get("dff"), source=src, key=f"factors.{key}.dff"))
    return out


def design_fatigue_factor(key: str, *, path: str | Path | None = None) -> float:
    """One design fatigue factor by key from a DFF file [-] (see :func:`load_design_fatigue_factors`)."""
    table = load_design_fatigue_factors(path)
    if key not in table:
        raise InputError(f"no such design fatigue factor; available: {sorted(table) or 'none (bundled file is empty: no sourced value)'}",
                         source=str(path or "sn_curves/design_fatigue_factors.toml"), key=key)
    return table[key]["dff"]
