"""WAMIT numeric output files: ``NAME.1``, ``NAME.3`` (or ``NAME.2``), ``NAME.hst``.

Formats (WAMIT User Manual v7.4, chapter 5.2 "numeric output files" and 5.6
"hydrostatics"; the same as ``capytaine.io.wamit``'s writer): one record per line,
whitespace separated, no header::

    NAME.1    PER  I  J  Abar(I,J)  Bbar(I,J)          (PER <= 0: Abar only)
    NAME.3    PER  BETA  I  |Xbar|  phase[deg]  Re(Xbar)  Im(Xbar)
    NAME.hst  I  J  Cbar(I,J)

Definitions (manual chapter 3, eqs. 3.1-3.2 and sections 3.1-3.3, 3.9): ``PER`` is the
wave period [s] (WAMIT's default first column), ``PER = 0`` the zero period (infinite
frequency), ``PER < 0`` the infinite period; ``BETA`` the heading [deg], the direction
the waves travel measured from +x; modes 1 (surge) and 3 (heave) are translations, so
with the length scale ``L`` (ULEN of the GDF file)::

    A = rho L^3 Abar,   B = rho L^3 w Bbar,   X = rho g L^2 Xbar (per metre of amplitude),
    C33 = rho g L^2 Cbar33

Phasors are ``Re[(U + i V) exp(i w t)]``, phase relative to the incident elevation at
``X = Y = 0`` (``A cos(w t)``): moorfat's convention, so no conjugation.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from .io_common import bad_file

__all__ = ["wamit_files", "read_wamit"]

_MODES = (1, 3)  # surge, heave


def wamit_files(path: Path) -> list[tuple[str, Path]]:
    """``(role, path)`` of a WAMIT set named by any of its files (``.1``, ``.3``, ``.2`` or ``.hst``).

    The ``.1`` and the exciting force (``.3``, else ``.2``) are required; ``.hst`` is read
    when it exists.
    """
    stem = Path(path).with_suffix("")
    excitation = stem.with_suffix(".3")
    if not excitation.is_file() and stem.with_suffix(".2").is_file():
        excitation = stem.with_suffix(".2")
    files = [("1", stem.with_suffix(".1")), ("3", excitation)]
    if stem.with_suffix(".hst").is_file():
        files.append(("hst", stem.with_suffix(".hst")))
    return files


def _rows(path: Path, widths: tuple[int, ...]) -> list[list[float]]:
    """Numeric rows of a WAMIT file (each with one of ``widths`` fields)."""
    rows = []
    for n, line in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
        fields = line.split()
        if not fields:
            continue
        try:
            values = [float(x.replace("D", "E").replace("d", "e")) for x in fields]
        except ValueError:
            raise bad_file(path, f"line {n} is not a row of numbers: {line.strip()[:60]!r}") from None
        if len(values) not in widths:
            raise bad_file(path, f"line {n} has {len(values)} fields, expected {' or '.join(map(str, widths))}")
        rows.append(values)
    if not rows:
        raise bad_file(path, "holds no data")
    return rows


def read_wamit(files: dict[str, Path], *, rho: float, g: float, length_scale: float) -> dict[str, Any]:
    """Surge and heave coefficients of a WAMIT set, dimensional and in moorfat's convention.

    Parameters
    ----------
    files : dict
        ``{"1": path, "3": path[, "hst": path]}`` (:func:`wamit_files`).
    rho, g : float
        Density [kg/m^3] and gravity [m/s^2] of the dimensionalisation.
    length_scale : float
        ULEN [m].

    Returns
    -------
    dict
        ``omega`` (n,) [rad/s] in the file's order, ``added_mass``, ``radiation_damping``
        (n, 2) [kg, N s/m], ``excitation_force`` (n, 2) complex [N/m],
        ``added_mass_inf_bem`` (2,) [kg] or None, ``hydrostatic_stiffness`` (2,) [N/m] or
        None, ``rho``, ``g``, ``water_depth`` (None: WAMIT's numeric files do not say).
    """
    f1, f3 = files["1"], files["3"]
    lscale = float(length_scale)
    radiation: dict[float, dict[tuple[int, int], tuple[float, float]]] = {}
    a_inf: dict[tuple[int, int], float] = {}
    for row in _rows(f1, (4, 5)):
        per, i, j = row[0], int(row[1]), int(row[2])
        if per == 0.0:
            a_inf[(i, j)] = row[3]
        elif per > 0:
            if len(row) != 5:
                raise bad_file(f1, f"the record of period {per:g} s, modes {i} {j} has no damping")
            radiation.setdefault(per, {})[(i, j)] = (row[3], row[4])
    periods = list(radiation)
    if not periods:
        raise bad_file(f1, "holds no finite wave period")
    excitation: dict[float, dict[int, complex]] = {}
    headings = set()
    for row in _rows(f3, (7,)):
        per, beta, i = row[0], row[1], int(row[2])
        headings.add(beta)
        if per > 0 and abs(beta) < 1e-6:
            excitation.setdefault(per, {})[i] = complex(row[5], row[6])
    if not excitation:
        shown = ", ".join(f"{b:g}" for b in sorted(headings)) or "none"
        raise bad_file(f3, f"no wave heading 0 (waves towards +x) among BETA = {shown} deg", rule="bem-heading")
    p1, p3 = np.array(periods), np.array(sorted(excitation))
    missing = [p for p in p1 if not np.any(np.isclose(p3, p, rtol=1e-6, atol=0))]
    extra = [p for p in p3 if not np.any(np.isclose(p1, p, rtol=1e-6, atol=0))]
    if missing or extra:
        what = f"no heading-0 force at periods {', '.join(f'{p:g}' for p in missing[:4])} s" if missing \
            else f"periods {', '.join(f'{p:g}' for p in extra[:4])} s that {f1.name} does not have"
        raise bad_file(f3, f"the wave periods differ from {f1.name}: {what}", rule="bem-grid")
    omega = 2 * math.pi / p1
    a = np.empty((len(p1), 2))
    b = np.empty((len(p1), 2))
    x = np.empty((len(p1), 2), dtype=complex)
    for n, per in enumerate(p1):
        key3 = p3[np.argmin(np.abs(p3 - per))]
        for c, mode in enumerate(_MODES):
            if (mode, mode) not in radiation[per]:
                raise bad_file(f1, f"no record of modes {mode} {mode} at period {per:g} s (surge is mode 1, heave 3)")
            if mode not in excitation[key3]:
                raise bad_file(f3, f"no record of mode {mode} at period {per:g} s, heading 0")
            abar, bbar = radiation[per][(mode, mode)]
            a[n, c] = rho * lscale**3 * abar
            b[n, c] = rho * lscale**3 * omega[n] * bbar
            x[n, c] = rho * g * lscale**2 * excitation[key3][mode]
    out: dict[str, Any] = {"omega": omega, "added_mass": a, "radiation_damping": b, "excitation_force": x,
                           "added_mass_inf_bem": None, "hydrostatic_stiffness": None, "rho": rho, "g": g,
                           "water_depth": None}
    if all((m, m) in a_inf for m in _MODES):
        out["added_mass_inf_bem"] = np.array([rho * lscale**3 * a_inf[(m, m)] for m in _MODES])
    if "hst" in files:
        c = {(int(r[0]), int(r[1])): r[2] for r in _rows(files["hst"], (3,))}
        if (3, 3) not in c:
            raise bad_file(files["hst"], "no record of modes 3 3 (heave hydrostatic stiffness)")
        out["hydrostatic_stiffness"] = np.array([rho * g * lscale**2 * c.get((m, m), 0.0) for m in _MODES])
    return out
