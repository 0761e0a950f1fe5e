"""Nemoh result files: ``RadiationCoefficients.tec``, ``ExcitationForce.tec``, ``KH.dat``, ``Nemoh.cal``.

Formats (Nemoh's post-processor, ``Common/Results.f90`` ``SaveTResults`` of Nemoh 2 and 3,
and the input/output chapter of the Nemoh 3 documentation), Tecplot ASCII::

    VARIABLES="w (rad/s)"                       (or "f (Hz)", "T (s)": Nemoh.cal's output unit)
    "A   1   1" "B   1   1"                      one line per generalised force k: body, index
    ...
    Zone t="Motion of body    1 in DoF   1",I=    60,F=POINT
      w  A(k=1) B(k=1)  A(k=2) B(k=2) ...        (E14.7; one zone per degree of freedom)

    ExcitationForce.tec: the same header with "abs(F b k)" "angle(F b k)", zones
    Zone t="Excitation force - beta =   0.000 deg",I=...   rows  w  |F_k|  angle(F_k) ...

The coefficients are dimensional (kg, N s/m, N per metre of amplitude: the solver
integrates ``rho`` times the potential). The phase is ``ATAN2(Im, Re)`` in radians (the
source says so; the Nemoh 3 documentation's "[deg]" for this file does not match the
code). Nemoh's harmonic convention is ``exp(-i w t)`` (its RAO solves
``(-(M + A) w^2 - i w B + K) X = F``; the incident wave is ``eta = Re[exp(i(k x - w t))]``
at the reference point ``(xeff, yeff)`` of Nemoh.cal, ``Compute_Wave`` in
``Environment.f90``), so moorfat's amplitude is the complex conjugate:
``F = |F| exp(-i angle)``.

``Nemoh.cal`` (the project file next to ``results/``, read when present) gives ``rho``,
``g``, the depth (0 = deep water), the reference point (which must be the body axis,
``0 0``) and the degrees of freedom and forces of the body (surge: translation along
``(1, 0, 0)``; heave: ``(0, 0, 1)``); without it the standard six-dof order is taken
(1 surge, 3 heave). ``mesh/KH.dat`` is the 6 x 6 hydrostatic stiffness matrix of the
rigid-body modes (surge, sway, heave, roll, pitch, yaw).
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import numpy as np

from .io_common import bad_file

__all__ = ["nemoh_files", "read_nemoh"]

_RADIATION, _EXCITATION = "RadiationCoefficients.tec", "ExcitationForce.tec"
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eEdD][-+]?\d+)?"


def nemoh_files(path: Path) -> list[tuple[str, Path]]:
    """``(role, path)`` of a Nemoh result named by either ``.tec`` file of its ``results`` folder.

    The two ``.tec`` files are required; ``../mesh/KH.dat`` and ``../Nemoh.cal`` are read
    when they exist.
    """
    results = Path(path).parent
    project = results.parent
    files = [("radiation", results / _RADIATION), ("excitation", results / _EXCITATION)]
    for role, f in (("hydrostatics", project / "mesh" / "KH.dat"), ("calculation", project / "Nemoh.cal")):
        if f.is_file():
            files.append((role, f))
    return files


def _tecplot(path: Path) -> tuple[str, list[tuple[int, int]], list[tuple[str, np.ndarray]]]:
    """Frequency variable, column (body, index) pairs and zones (title, rows) of a Nemoh ``.tec`` file."""
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    if not lines or not lines[0].strip().upper().startswith("VARIABLES"):
        raise bad_file(path, "does not start with a Tecplot VARIABLES line")
    m = re.search(r'"\s*(\w+)\s*\(([^)]*)\)\s*"', lines[0])
    unit = (m.group(2).strip() if m else "rad/s").lower()
    columns: list[tuple[int, int]] = []
    zones: list[tuple[str, list[list[float]]]] = []
    for n, line in enumerate(lines[1:], 2):
        text = line.strip()
        if not text:
            continue
        if text.startswith('"'):
            pair = re.search(r'"\s*(?:A|abs\(F)\s+(\d+)\s+(\d+)', text)
            if pair is None:
                raise bad_file(path, f"line {n}: a column header of neither A/B nor abs/angle: {text[:60]!r}")
            columns.append((int(pair.group(1)), int(pair.group(2))))
        elif text.lower().startswith("zone"):
            zones.append((text, []))
        else:
            if not zones:
                raise bad_file(path, f"line {n}: data before the first Zone line")
            try:
                zones[-1][1].append([float(x.replace("D", "E").replace("d", "e")) for x in text.split()])
            except ValueError:
                raise bad_file(path, f"line {n} is not a row of numbers: {text[:60]!r}") from None
    if not columns or not zones:
        raise bad_file(path, "no column headers or no zones: not a Nemoh result file")
    out = []
    for title, rows in zones:
        if not rows or any(len(r) != 1 + 2 * len(columns) for r in rows):
            raise bad_file(path, f"zone {title[:50]!r}: every row needs {1 + 2 * len(columns)} numbers "
                           f"(the frequency and two per column)")
        out.append((title, np.array(rows)))
    return unit, columns, out


def _omega(values: np.ndarray, unit: str, path: Path) -> np.ndarray:
    if unit in ("rad/s", "rad.s-1"):
        return values
    if unit == "hz":
        return 2 * math.pi * values
    if unit == "s":
        with np.errstate(divide="ignore"):
            return 2 * math.pi / values
    raise bad_file(path, f"unknown frequency unit {unit!r} (Nemoh writes rad/s, Hz or s)")


def _calculation(path: Path) -> dict[str, Any]:
    """Environment and body 1's dofs and forces of ``Nemoh.cal``."""
    lines = [ln.split("!")[0].split() for ln in path.read_text(encoding="utf-8", errors="replace").splitlines()]
    try:
        rho, g, depth = float(lines[1][0]), float(lines[2][0]), float(lines[3][0])
        xeff, yeff = float(lines[4][0]), float(lines[4][1])
        n_bodies = int(lines[6][0])
        i = 7 + 3  # body header, mesh file, nodes and panels
        modes = []
        for block in ("dofs", "forces"):
            n = int(lines[i][0])
            entries = [tuple(float(v) for v in lines[i + 1 + j][:4]) for j in range(n)]
            modes.append(entries)
            i += 1 + n
    except (IndexError, ValueError):
        raise bad_file(path, "cannot be read as a Nemoh.cal file (environment and body sections)") from None
    if n_bodies != 1:
        raise bad_file(path, f"describes {n_bodies} bodies; moorfat reads one")
    if abs(xeff) > 1e-9 or abs(yeff) > 1e-9:
        raise bad_file(path, f"measures the wave at (xeff, yeff) = ({xeff:g}, {yeff:g}) m; the phases must refer "
                       "to the body's vertical axis (0, 0)")

    def index(entries: list, direction: tuple[float, float, float], what: str) -> int:
        for j, (kind, *d) in enumerate(entries):
            if int(kind) == 1 and np.allclose(d, direction):
                return j + 1
        raise bad_file(path, f"body 1 has no {what} (a translation along {direction})")

    dofs, forces = modes
    return {"rho": rho, "g": g, "water_depth": math.inf if depth == 0 else depth,
            "dof": (index(dofs, (1, 0, 0), "surge dof"), index(dofs, (0, 0, 1), "heave dof")),
            "force": (index(forces, (1, 0, 0), "surge force"), index(forces, (0, 0, 1), "heave force"))}


def read_nemoh(files: dict[str, Path]) -> dict[str, Any]:
    """Surge and heave coefficients of a Nemoh result, in moorfat's convention.

    Parameters
    ----------
    files : dict
        ``{"radiation": path, "excitation": path[, "hydrostatics": path][, "calculation": path]}``
        (:func:`nemoh_files`).

    Returns
    -------
    dict
        ``omega`` (n,) [rad/s] in the file's order, ``added_mass``, ``radiation_damping``
        (n, 2) [kg, N s/m], ``excitation_force`` (n, 2) complex [N/m] (``exp(+i w t)``),
        ``hydrostatic_stiffness`` (2,) [N/m] or None, ``rho``, ``g``, ``water_depth``
        [m] (None without Nemoh.cal).
    """
    rad_path, exc_path = files["radiation"], files["excitation"]
    unit, columns, zones = _tecplot(rad_path)
    cal = _calculation(files["calculation"]) if "calculation" in files else None
    body1 = [k for b, k in columns if b == 1]
    if cal is None:
        if sorted(body1) != [1, 2, 3, 4, 5, 6] or len(zones) < 6:
            raise bad_file(rad_path, "without Nemoh.cal next to results/ the six standard dofs are assumed "
                           f"(1 surge ... 6 yaw), but body 1 has forces {body1} and {len(zones)} zones")
        dof_index, force_index = (1, 3), (1, 3)
    else:
        dof_index, force_index = cal["dof"], cal["force"]
    col = [columns.index((1, k)) for k in force_index]
    motion = {}
    for title, rows in zones:
        m = re.search(r"body\s+(\d+)\s+in\s+DoF\s+(\d+)", title, re.IGNORECASE)
        if m is None:
            raise bad_file(rad_path, f"zone title {title[:50]!r} names no body and DoF")
        motion[(int(m.group(1)), int(m.group(2)))] = rows
    freq = None
    a, b = [], []
    for c, dof in enumerate(dof_index):
        rows = motion.get((1, dof))
        if rows is None:
            raise bad_file(rad_path, f"no zone for the motion of body 1 in DoF {dof}")
        if freq is not None and (rows.shape[0] != freq.size or not np.array_equal(rows[:, 0], freq)):
            raise bad_file(rad_path, f"the zones of DoF {dof_index[0]} and {dof} have different frequencies")
        freq = rows[:, 0]
        a.append(rows[:, 1 + 2 * col[c]])
        b.append(rows[:, 2 + 2 * col[c]])
    omega = _omega(freq, unit, rad_path)
    e_unit, e_columns, e_zones = _tecplot(exc_path)
    headings = []
    force = None
    for title, rows in e_zones:
        m = re.search(rf"beta\s*=\s*({_NUMBER})", title, re.IGNORECASE)
        if m is None:
            raise bad_file(exc_path, f"zone title {title[:50]!r} names no heading beta")
        headings.append(float(m.group(1)))
        if abs(headings[-1]) < 1e-6 and force is None:
            force = rows
    if force is None:
        raise bad_file(exc_path, f"no wave heading 0 (waves towards +x) among beta = "
                       f"{', '.join(f'{h:g}' for h in headings)} deg", rule="bem-heading")
    e_omega = _omega(force[:, 0], e_unit, exc_path)
    if e_omega.shape != omega.shape or not np.allclose(e_omega, omega, rtol=1e-6, atol=0):
        raise bad_file(exc_path, f"its frequencies differ from {rad_path.name}'s", rule="bem-grid")
    x = []
    for k in force_index:
        j = e_columns.index((1, k))
        # Nemoh's exp(-i w t) amplitude |F| exp(i phase) -> moorfat's exp(+i w t): the conjugate
        x.append(force[:, 1 + 2 * j] * np.exp(-1j * force[:, 2 + 2 * j]))
    out: dict[str, Any] = {"omega": omega, "added_mass": np.column_stack(a), "radiation_damping": np.column_stack(b),
                           "excitation_force": np.column_stack(x), "hydrostatic_stiffness": None,
                           "rho": cal["rho"] if cal else None, "g": cal["g"] if cal else None,
                           "water_depth": cal["water_depth"] if cal else None}
    if "hydrostatics" in files:
        # the mesh program's KH.dat is the 6 x 6 matrix of the rigid-body modes, standard order
        kh = np.loadtxt(files["hydrostatics"], ndmin=2)
        if kh.shape[0] != kh.shape[1] or kh.shape[0] < 6:
            raise bad_file(files["hydrostatics"], f"is a {kh.shape} matrix; expected the 6 x 6 rigid-body one")
        out["hydrostatic_stiffness"] = np.array([kh[0, 0], kh[2, 2]])
    return out
