"""Line sizing: the smallest catalogue line of the study's material that passes fatigue and the ULS.

For each configuration of a study, :func:`size_configurations` walks the catalogue of the
line's material (:func:`moorfat.lines.materials.catalogue`: the standard diameters and
grades of ``sn_curves/line_materials.toml``, by diameter then MBS) and keeps the first
line that passes both checks:

* **Fatigue**: ``life x DFF >= design life``, i.e. ``D(line) DFF L_design <= 1``.
* **ULS**: ``T_d / S_C(line) <= 1`` with ``S_C = 0.95 MBS``
  (:func:`moorfat.extremes.uls.characteristic_strength`).

Rigid line (the closed form)
----------------------------
A tether without an axial stiffness (``device.tether_stiffness`` unset: the line is rigid in
the model) carries the same tension history whatever its size, so the damage scales with
the curve's variable ``x`` alone: a stress curve (``x = T / A``) gives
``D(line) = D_0 (A / A_0)^-m``, a tension-ratio curve (``x = T / MBS``)
``D(line) = D_0 (MBS / MBS_0)^-m``, with ``A`` the component's nominal (corroded) area and
``D_0`` the study's damage with the line it was run with. The design tension ``T_d`` does not
change either. The closed-form required size follows: for chain on a stress curve,
``d_req = d_0 (D_0 DFF L_design)^(1 / (2 m))``; the catalogue line chosen is the smallest
catalogue diameter at or above it (:func:`rigid_required_diameter`).

The scaling is exact for a one-slope curve without a mean-load term. For a bilinear curve
the first slope ``m1`` is used (conservative for a line larger than the one run, which moves
cycles into the flatter second slope) and the reason says so.

Compliant line
--------------
A tether with ``device.tether_stiffness`` has loads that depend on its stiffness. The
stiffness is a number in the device table, not yet the line description's ``EA``, so the
iteration (re-simulate with the chosen line's EA until the choice no longer changes) waits for
that wiring; until then such a line is sized with the rigid-line scaling and the reason says
so.

Output columns (added to ``configurations.csv``): ``sized_material``, ``required_diameter_m``,
``required_grade``, ``required_mbs_N``, ``line_mass_kg`` (mass in air of the sized line over
the tether length), ``sized_fatigue_life_years``, ``sized_uls_utilisation`` and
``sizing_note`` (why a row is empty, which constraint fails by how much, or the scaling
caveats).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

logger = logging.getLogger(__name__)

__all__ = ["SIZING_COLUMNS", "SizedLine", "material_of_curve", "damage_scale", "size_line",
           "rigid_required_diameter", "size_configurations"]

#: Columns :func:`size_configurations` adds to the configuration table, in order.
SIZING_COLUMNS = ("sized_material", "required_diameter_m", "required_grade", "required_mbs_N", "line_mass_kg",
                  "sized_fatigue_life_years", "sized_uls_utilisation", "sizing_note")


@dataclass(frozen=True)
class SizedLine:
    """The result of sizing one configuration.

    Attributes
    ----------
    line : moorfat.lines.materials.LineType or None
        The smallest passing catalogue line, or None when none passes.
    fatigue_life_years : float
        Fatigue life of the chosen line (of the largest catalogue line when none passes)
        without the DFF [years].
    uls_utilisation : float
        ``T_d / S_C`` of that line [-] (NaN: no ULS check in the study).
    note : str
        Why no line passes (the constraint and by how much), or the scaling caveats.
    """

    line: object | None
    fatigue_life_years: float
    uls_utilisation: float
    note: str


def material_of_curve(curve_name: str) -> str | None:
    """The catalogue material whose bundled fatigue curve is ``curve_name``, or None."""
    from ..lines.materials import load_line_materials

    names = {m.fatigue_curve: m.name for m in load_line_materials().values() if m.catalogue is not None}
    return names.get(curve_name)


def damage_scale(component, line) -> float:
    """``D(line) / D(component)`` of a rigid line: ``(x_line / x_component)^-m`` [-].

    Parameters
    ----------
    component : moorfat.fatigue.curves.Component
        The component the study was run with.
    line : moorfat.lines.materials.LineType
        A candidate line of the same material.

    Returns
    -------
    float
        The factor on the damage; ``x`` is the nominal area (stress curves) or the MBS
        (tension-ratio curves), the corrosion of ``component`` kept.
    """
    from dataclasses import replace

    candidate = replace(component, diameter=line.diameter, mbs=line.mbs, grade=line.grade, area=None)
    if component.curve.variable == "stress":
        ratio = candidate.nominal_area / component.nominal_area
    else:
        ratio = line.mbs / component.mbs
    return float(ratio ** (-component.curve.m))


def rigid_required_diameter(damage_per_year: float, diameter: float, *, m: float, dff: float,
                            design_life: float) -> float:
    """Closed-form required diameter of a rigid line on a stress curve [m].

    ``D(d) = D_0 (d / d_0)^(-2 m)`` (area ~ d^2), so ``D(d) DFF L = 1`` at
    ``d = d_0 (D_0 DFF L)^(1 / (2 m))``.

    Parameters
    ----------
    damage_per_year : float
        ``D_0`` of the line run [1/year].
    diameter : float
        ``d_0`` [m] (uncorroded: the closed form holds for no corrosion allowance).
    m : float
        Inverse slope of the curve [-].
    dff, design_life : float
        Design fatigue factor [-] and design life [years].

    Returns
    -------
    float
        The diameter whose life with the DFF equals the design life [m].
    """
    return float(diameter * (damage_per_year * dff * design_life) ** (1.0 / (2.0 * m)))


def size_line(damages: Sequence[float], components: Sequence, catalogue_lines: Sequence, *, dff: float,
              design_life: float | None, design_tension: Sequence[float] | None) -> SizedLine:
    """The first line of ``catalogue_lines`` that passes fatigue and the ULS (rigid-line scaling).

    Parameters
    ----------
    damages : sequence of float
        Annual damage of each component with the line run [1/year], shape (n,).
    components : sequence of moorfat.fatigue.curves.Component
        The components run, shape (n,) (points of the one line).
    catalogue_lines : sequence of LineType
        Candidates, smallest first.
    dff : float
        Design fatigue factor [-].
    design_life : float or None
        [years]; None: no fatigue criterion.
    design_tension : sequence of float or None
        ``T_d`` per component [N], shape (n,); None or NaN: no ULS criterion.

    Returns
    -------
    SizedLine
    """
    td = [math.nan] * len(components) if design_tension is None else [float(t) for t in design_tension]
    has_uls = any(math.isfinite(t) for t in td)
    last = None
    for line in catalogue_lines:
        life = min((math.inf if d == 0 else 1.0 / (d * damage_scale(c, line))) for d, c in zip(damages, components))
        util = max((t / (0.95 * line.mbs) for t in td if math.isfinite(t)), default=math.nan)
        fat_ok = design_life is None or life / dff >= design_life
        uls_ok = not has_uls or util <= 1.0
        last = (line, life, util, fat_ok, uls_ok)
        if fat_ok and uls_ok:
            return SizedLine(line=line, fatigue_life_years=life, uls_utilisation=util, note="")
    if last is None:
        return SizedLine(line=None, fatigue_life_years=math.nan, uls_utilisation=math.nan, note="empty catalogue")
    line, life, util, fat_ok, uls_ok = last
    why = []
    name = f"{line.diameter * 1000:g} mm{' ' + line.grade if line.grade else ''}"
    if not fat_ok:
        why.append(f"fatigue: life with DFF {life / dff:.4g} years < {design_life:g} years at the largest catalogue "
                   f"line {name} (needs {design_life * dff / life:.4g}x less damage)")
    if not uls_ok:
        why.append(f"ULS: utilisation {util:.4g} > 1 at the largest catalogue line {name} "
                   f"(needs {util:.4g}x its MBS)")
    return SizedLine(line=None, fatigue_life_years=life, uls_utilisation=util, note="no catalogue line passes: "
                     + "; ".join(why))


def size_configurations(configurations: pd.DataFrame, uls: pd.DataFrame | None, spec, records) -> pd.DataFrame:
    """The configuration table with the sizing columns (:data:`SIZING_COLUMNS`).

    Parameters
    ----------
    configurations : pandas.DataFrame
        The study's ``configurations.csv`` rows (with ``annual_damage.<component>``).
    uls : pandas.DataFrame or None
        ``uls.csv`` rows (``configuration``, ``component``, ``T_design_N``), or None.
    spec : moorfat.studies.spec.StudySpec
        The study (design life, DFF).
    records : sequence of moorfat.sim.record.RecordSpec
        Each configuration's record (its fatigue components and tether length).

    Returns
    -------
    pandas.DataFrame
        A copy with the sizing columns appended; a configuration whose line has no
        catalogue material, or that no catalogue line passes, has empty size columns and
        the reason in ``sizing_note``.
    """
    from ..fatigue.damage import resolve_dff
    from ..lines.materials import catalogue

    out = configurations.copy()
    cols: dict[str, list] = {c: [] for c in SIZING_COLUMNS}
    dff = resolve_dff(spec.dff)
    cache: dict[str, tuple] = {}
    for i, conf in enumerate(out["configuration"].tolist()):  # (a row Series would cast an int label to float)
        row = out.iloc[i]
        numeric = isinstance(conf, (int, np.integer))
        rs = records[int(conf)] if numeric else records[0]
        comps = [c for c, _ in rs.fatigue]
        material = material_of_curve(comps[0].curve.name) if comps else None
        same = [c for c in comps if material is not None and material_of_curve(c.curve.name) == material]
        values = dict.fromkeys(SIZING_COLUMNS, math.nan)
        values.update(sized_material=material or "", required_grade="", sizing_note="")
        damages = [float(row.get(f"annual_damage.{c.name}", math.nan)) for c in same]
        if material is None:
            values["sizing_note"] = (f"no catalogue material has the curve {comps[0].curve.name if comps else '-'} "
                                     "(sizing needs a catalogue: chain of sn_curves/line_materials.toml)")
        elif not damages or not all(math.isfinite(d) for d in damages):
            values["sizing_note"] = "no fatigue damage of the line's components"
        elif spec.design_life_years is None and spec.uls is None:
            values["sizing_note"] = "no design life and no [uls] table: nothing to size the line against"
        else:
            if material not in cache:
                cache[material] = catalogue(material)
            td = None
            if uls is not None and len(uls) and numeric:
                # the ULS rows of the configuration table's own check (the extremes verdict's rows,
                # basis = "verdict", are a second estimate beside them)
                rows = uls[uls["basis"] != "verdict"] if "basis" in uls.columns else uls
                sel = rows[rows["configuration"] == int(conf)].set_index("component")["T_design_N"]
                td = [float(sel.get(c.name, math.nan)) for c in same]
            sized = size_line(damages, same, cache[material], dff=dff, design_life=spec.design_life_years,
                              design_tension=td)
            notes = [sized.note] if sized.note else []
            if any(len(c.curve.slopes) > 1 for c in same):
                notes.append("bilinear curve: damage scaled with its first slope m1 (conservative for larger lines)")
            if any(c.curve.mean_load_slope for c in same):
                notes.append("mean-load curve: the mean-load ratio's change with MBS is not scaled")
            if rs.device.tether_stiffness is not None:
                notes.append("compliant tether (device.tether_stiffness): sized with the rigid-line scaling; the "
                             "re-simulated iteration waits for the line description's EA")
            if td is None or not any(math.isfinite(t) for t in td):
                notes.append("no ULS check of this row (a trade-off row, or no [uls] table): sized on fatigue only"
                             if spec.uls is not None else "no ULS check in the study: sized on fatigue only")
            values.update(sized_fatigue_life_years=sized.fatigue_life_years,
                          sized_uls_utilisation=sized.uls_utilisation, sizing_note="; ".join(notes))
            if sized.line is not None:
                ln = sized.line
                values.update(required_diameter_m=ln.diameter, required_grade=ln.grade or "",
                              required_mbs_N=ln.mbs, line_mass_kg=ln.mass * rs.operating_point.tether_length)
        for k in SIZING_COLUMNS:
            cols[k].append(values[k])
    for k in SIZING_COLUMNS:
        out[k] = cols[k]
    return out
