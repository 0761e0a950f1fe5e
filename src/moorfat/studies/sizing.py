"""Line sizing: the smallest catalogue line of the study's material that passes fatigue and the ULS.

For each configuration of a study, :func:`size_configurations` walks the catalogue of the
line's material (:func:`moorfat.lines.materials.catalogue`: the standard diameters and
grades of ``sn_curves/line_materials.toml``, by diameter then MBS) and keeps the first
line that passes both checks:

* **Fatigue**: ``life x DFF >= design life``, i.e. ``D(line) DFF L_design <= 1``.
* **ULS**: ``T_d / S_C(line) <= 1`` with ``S_C = 0.95 MBS``
  (:func:`moorfat.extremes.uls.characteristic_strength`), ``T_d`` from the extremes
  verdict's ULS rows (``uls.csv`` ``basis`` ``verdict``, the ones its pass/fail uses); a
  configuration the verdict cannot assess is sized on the Weibull route's row, with a note.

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
A tether described as a line (``device.tether_material``, its EA, MBS and mass from the
line data: :func:`compliant_line`) is in series with the power unit, and its stiffness changes
the loads: a stiffer (larger) line raises the snatch peaks at stop contact and re-tightening
(``T - F_p ~ v sqrt(k m)``). With the study's ``[sizing] resimulate = true`` (the default:
the size of a line should hold with the loads of that line) such a configuration is sized by
iteration (:func:`iterate_compliant`): size from the loads simulated with the current line,
re-run the configuration's records with the size (its EA and mass: the device rebuilt from
the line, :func:`moorfat.studies.spec.with_lines`) through the study's runner and result
store (a record already run is served, never computed again), until the size equals the line
simulated; the final size then passes, or fails, with its own simulated loads. The iteration
is capped (``[sizing] max_iterations``, default 5 sizings) and stops on a size that comes
back (an oscillation: the smallest size of the cycle that passes with its own loads is kept);
``sizing_note`` says which. The control steps 1 and 2 iterate the same way (their group's
configurations re-run with the step's size, the step chosen again: ``moorfat.studies.study``).
With ``resimulate = false`` a compliant line is sized by the rigid-line scaling of the loads
of the line run, and the note says so. A tether with the user's EA, MBS or mass
(``tether_stiffness``, ``tether_mbs``, ``tether_mass``) is sized by the scaling: another
size's EA is not known.

Output columns (added to ``configurations.csv``): ``sized_material``, ``required_diameter_m``,
``required_grade``, ``required_mbs_N``, ``line_mass_kg`` (mass in air of the sized line over
the tether length), ``sized_fatigue_life_years``, ``sized_uls_utilisation`` and
``sizing_note`` (why a row is empty, which constraint fails by how much, or the scaling
caveats) and ``sizing_iterations`` (the sizings from simulated loads: 1 for the scaling of the
study's loads, one more per re-simulation; 0 where nothing was sized). The same columns are
added to the control steps (``steps.csv``; step 0 is the configuration it chose, with its sizing).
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
           "rigid_required_diameter", "compliant_line", "line_name", "size_configurations", "iterate_compliant"]

#: Columns :func:`size_configurations` adds to the configuration table, in order.
SIZING_COLUMNS = ("sized_material", "required_diameter_m", "required_grade", "required_mbs_N", "line_mass_kg",
                  "sized_fatigue_life_years", "sized_uls_utilisation", "sizing_note", "sizing_iterations")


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


def line_name(line) -> str:
    """``"100 mm R4"`` of a line type (diameter in mm, the grade where it has one)."""
    return f"{line.diameter * 1000:g} mm{' ' + line.grade if line.grade else ''}"


def _same_line(a, b) -> bool:
    """Two line types of one catalogue entry (material, diameter to the micrometre, grade)."""
    return (a is not None and b is not None and a.material == b.material
            and round(a.diameter, 6) == round(b.diameter, 6) and (a.grade or "") == (b.grade or ""))


def compliant_line(device):
    """The device's described tether whose stiffness the size sets, or None.

    A tether described by a material (``device.tether_material``) with its EA, MBS and mass
    from the data (no ``tether_stiffness``, ``tether_mbs`` or ``tether_mass`` of the user's)
    is a compliant line in series with the power unit: a catalogue line of another size has
    another EA, so other loads. A rigid tether (no EA) or one with the user's EA is sized by
    the rigid-line scaling alone.
    """
    if device.tether_material is None or device.tether_ea is None:
        return None
    if device.tether_stiffness is not None or device.tether_mbs is not None or device.tether_mass is not None:
        return None
    return device.tether_line


def _design_tensions(uls: pd.DataFrame | None, conf, components) -> tuple[list[float] | None, str]:
    """``T_d`` per component of one configuration from the verdict's ULS rows, and a note.

    The verdict's rows (``basis`` ``verdict``) are the ones its pass/fail uses; where the
    verdict has no finite ``T_design`` for a component (a configuration not assessable)
    the Weibull route's row stands in, and the note says so; a verdict over part of the
    weighted cells (``complete`` false) is a lower bound, and the note says that too.
    """
    if uls is None or not len(uls) or not isinstance(conf, (int, np.integer)):
        return None, ""
    mine = uls[uls["configuration"] == int(conf)]
    if "basis" not in mine.columns:
        sel = mine.set_index("component")["T_design_N"]
        return [float(sel.get(c.name, math.nan)) for c in components], ""
    verdict = mine[mine["basis"] == "verdict"].set_index("component")
    other = mine[mine["basis"] != "verdict"].set_index("component")["T_design_N"]
    out, fallback, partial = [], [], []
    for c in components:
        t = float(verdict["T_design_N"].get(c.name, math.nan)) if len(verdict) else math.nan
        if math.isfinite(t):
            complete = verdict["complete"].get(c.name, True) if "complete" in verdict else True
            if complete is not None and not (isinstance(complete, float) and math.isnan(complete)) and not bool(
                    complete):
                partial.append(c.name)
        else:
            t = float(other.get(c.name, math.nan))
            if math.isfinite(t):
                fallback.append(c.name)
        out.append(t)
    notes = []
    if fallback:
        notes.append(f"the extremes verdict has no ULS design tension of {', '.join(fallback)} (not assessable): "
                     "sized on the Weibull route's, which the verdict does not vouch for")
    if partial:
        notes.append(f"the verdict's ULS design tension of {', '.join(partial)} is over its assessable cells only "
                     "(a lower bound)")
    return out, "; ".join(notes)


@dataclass
class _Sizing:
    """One design's sizing from one set of loads (what :func:`_size_row` found)."""

    values: dict
    sized: SizedLine | None = None
    components: tuple = ()
    damages: tuple = ()
    tensions: list | None = None
    catalogue: tuple = ()
    tether_length: float = math.nan
    row_damage: float = math.nan
    max_tension: float = math.nan


def _size_row(row: pd.Series, conf, rs, uls: pd.DataFrame | None, spec, dff: float, cache: dict) -> _Sizing:
    """The sizing columns of one design row (configuration or control step) from its loads."""
    from ..lines.materials import catalogue

    comps = [c for c, _ in rs.fatigue]
    material = material_of_curve(comps[0].curve.name) if comps else None
    same = [c for c in comps if material is not None and material_of_curve(c.curve.name) == material]
    values = dict.fromkeys(SIZING_COLUMNS, math.nan)
    values.update(sized_material=material or "", required_grade="", sizing_note="", sizing_iterations=0)
    damages = [float(row.get(f"annual_damage.{c.name}", math.nan)) for c in same]
    if material is None:
        values["sizing_note"] = (f"no catalogue material has the curve {comps[0].curve.name if comps else '-'} "
                                 "(sizing needs a catalogue: chain of sn_curves/line_materials.toml)")
        return _Sizing(values)
    if not damages or not all(math.isfinite(d) for d in damages):
        values["sizing_note"] = "no fatigue damage of the line's components"
        return _Sizing(values)
    if spec.design_life_years is None and spec.uls is None:
        values["sizing_note"] = "no design life and no [uls] table: nothing to size the line against"
        return _Sizing(values)
    if material not in cache:
        cache[material] = catalogue(material)
    td, td_note = _design_tensions(uls, conf, same)
    sized = size_line(damages, same, cache[material], dff=dff, design_life=spec.design_life_years,
                      design_tension=td)
    notes = [sized.note] if sized.note else []
    if td_note:
        notes.append(td_note)
    if any(len(c.curve.slopes) > 1 for c in same):
        notes.append("bilinear curve: damage scaled with its first slope m1 (conservative for larger lines)")
    if any(c.curve.mean_load_slope for c in same):
        notes.append("mean-load curve: the mean-load ratio's change with MBS is not scaled")
    device = rs.device
    if device.tether_ea is not None and compliant_line(device) is None:
        notes.append("compliant tether with the user's EA, MBS or mass (device.tether_stiffness, tether_mbs, "
                     "tether_mass): sized with the rigid-line scaling (another size's EA is not known)")
    if td is None or not any(math.isfinite(t) for t in td):
        notes.append("no ULS check of this row (a trade-off row, or no [uls] table): sized on fatigue only"
                     if spec.uls is not None else "no ULS check in the study: sized on fatigue only")
    values.update(sized_fatigue_life_years=sized.fatigue_life_years, sized_uls_utilisation=sized.uls_utilisation,
                  sizing_note="; ".join(notes), sizing_iterations=1)
    if sized.line is not None:
        ln = sized.line
        values.update(required_diameter_m=ln.diameter, required_grade=ln.grade or "", required_mbs_N=ln.mbs,
                      line_mass_kg=ln.mass * rs.operating_point.tether_length)
    return _Sizing(values, sized, tuple(same), tuple(damages), td, tuple(cache[material]),
                   float(rs.operating_point.tether_length), float(row.get("annual_damage", math.nan)),
                   float(row.get("max_tension_N", math.nan)))


def size_configurations(configurations: pd.DataFrame, uls: pd.DataFrame | None, spec, records, *,
                        resimulate=None, max_iterations: int = 5, record_of=None,
                        trace: dict | None = None) -> pd.DataFrame:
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
    resimulate : callable, optional
        ``resimulate({configuration: LineType}) -> (configurations, uls, {configuration:
        RecordSpec})``: the rows of those configurations re-run with their tether replaced
        by the given line (the study's runner and result store, :meth:`moorfat.studies.Study.run`).
        With it, a configuration whose tether is a compliant line (:func:`compliant_line`)
        is sized by iteration (:func:`iterate_compliant`); without it, by the rigid-line
        scaling alone and the note says so.
    max_iterations : int
        The most sizings from simulated loads per configuration (the study's loads are the
        first) [-].
    record_of : callable, optional
        ``record_of(row) -> RecordSpec`` of each row (the control steps: their group's
        record, ``configuration`` then the row's key); default ``records[configuration]``
        (the first configuration's for a row without an integer one).
    trace : dict, optional
        Filled with ``{configuration: [one dict per line simulated]}`` of the iterated
        configurations: ``diameter_m`` [m], ``grade``, ``ea_N`` [N], ``annual_damage``
        [1/year] and ``max_tension_N`` [N] of the loads simulated with that line, the first
        the study's own.

    Returns
    -------
    pandas.DataFrame
        A copy with the sizing columns appended; a configuration whose line has no
        catalogue material, or that no catalogue line passes, has empty size columns and
        the reason in ``sizing_note``; ``sizing_iterations`` counts the sizings from
        simulated loads (0: not sized).
    """
    from ..fatigue.damage import resolve_dff

    out = configurations.copy()
    dff = resolve_dff(spec.dff)
    cache: dict[str, tuple] = {}
    rows: list[dict] = []
    compliant: dict[int, tuple] = {}
    for i, conf in enumerate(out["configuration"].tolist()):  # (a row Series would cast an int label to float)
        row = out.iloc[i]
        numeric = isinstance(conf, (int, np.integer))
        rs = record_of(row) if record_of is not None else records[int(conf)] if numeric else records[0]
        first = _size_row(row, conf, rs, uls, spec, dff, cache)
        rows.append(first.values)
        line = compliant_line(rs.device)
        if line is not None and first.sized is not None and first.catalogue and \
                first.catalogue[0].material == line.material:
            if resimulate is not None and numeric:
                compliant[i] = (int(conf), line, first)
            else:
                why = "[sizing] resimulate = false" if numeric else "a row without a configuration: not re-simulated"
                first.values["sizing_note"] = "; ".join(n for n in (
                    first.values["sizing_note"], "compliant line: sized with the rigid-line scaling from the loads "
                    f"of the line run ({line_name(line)}; {why})") if n)
    if compliant:
        iterated = iterate_compliant({conf: (line, first) for conf, line, first in compliant.values()}, resimulate,
                                     spec=spec, dff=dff, cache=cache, max_iterations=max_iterations, trace=trace)
        for i, (conf, _, _) in compliant.items():
            rows[i] = iterated[conf]
    for k in SIZING_COLUMNS:
        out[k] = [r[k] for r in rows]
    return out


def _candidate(sizing: _Sizing):
    """The line to re-simulate next: the sized one, or the largest catalogue line when none passes."""
    if sizing.sized is None:
        return None
    return sizing.sized.line if sizing.sized.line is not None else sizing.catalogue[-1]


def iterate_compliant(designs: dict, resimulate, *, spec, dff: float, cache: dict, max_iterations: int = 5,
                      trace: dict | None = None) -> dict:
    """Size compliant lines by iteration: size, re-simulate with the size, until it no longer changes.

    Each pass sizes every configuration from the loads simulated with its current line (the
    rigid-line scaling about them, :func:`size_line`); a configuration whose size differs from
    the line its loads were simulated with is re-run with the size (its tether's EA and mass)
    through ``resimulate``, all of them in one call per pass (the study's runner and result
    store: a record already run is served from the store, never computed again). It stops
    when the size equals the line simulated (converged: the final size passes, or fails, with
    its own simulated loads), when a size comes back that was simulated before (it
    oscillates: the smallest of the sizes in the cycle that passes with its own loads is kept,
    else the largest, and the note names the sizes), or after ``max_iterations`` sizings
    (the cap: the last size, sized from the loads of the line before, and the note says so).
    When no catalogue line passes, the largest is re-simulated to check it with its own loads.

    Parameters
    ----------
    designs : dict
        ``{configuration: (line run, first sizing)}``: the line the study ran and the sizing
        of its loads (:func:`_size_row`).
    resimulate : callable
        See :func:`size_configurations`.
    spec : StudySpec
    dff : float
        Design fatigue factor [-].
    cache : dict
        Catalogues by material.
    max_iterations : int
        The most sizings from simulated loads per configuration [-] (>= 1).
    trace : dict, optional
        Filled as :func:`size_configurations` says.

    Returns
    -------
    dict
        ``{configuration: sizing columns}`` (with ``sizing_iterations``).
    """
    history = {c: [(line, first)] for c, (line, first) in designs.items()}  # (line simulated, its sizing)
    final: dict[int, dict] = {}
    active = set(designs)
    passes = dict.fromkeys(designs, 1)
    while active:
        todo = {}
        for c in sorted(active):
            run_line, sizing = history[c][-1]
            cand = _candidate(sizing)
            if cand is None:  # the re-simulated records gave no damage (failed records: the note says why)
                final[c] = _with_note(dict(sizing.values, sizing_iterations=passes[c]),
                                      f"compliant line: the re-simulation with {line_name(run_line)} gave no loads "
                                      "to size from")
                continue
            if _same_line(cand, run_line):  # converged: sized from its own loads
                final[c] = _finish(sizing, passes[c], converged=True, run_line=run_line)
                continue
            seen = [j for j, (ln, _) in enumerate(history[c]) if _same_line(ln, cand)]
            if seen:  # a size simulated before comes back: a cycle
                final[c] = _oscillation(history[c][seen[0]:], passes[c], spec=spec, dff=dff)
                continue
            if passes[c] >= max_iterations:
                final[c] = _finish(sizing, passes[c], converged=False, run_line=run_line, cand=cand,
                                   cap=max_iterations)
                continue
            todo[c] = cand
        active = set(todo)
        if not todo:
            break
        logger.info("sizing: re-simulating %d configuration(s) with their sized line", len(todo))
        conf_rows, uls_rows, specs = resimulate(todo)
        for c, line in todo.items():
            row = conf_rows[conf_rows["configuration"] == c].iloc[0]
            sizing = _size_row(row, c, specs[c], uls_rows, spec, dff, cache)
            passes[c] += 1
            history[c].append((line, sizing))
    if trace is not None:
        for c, runs in history.items():
            trace[c] = [{"diameter_m": float(ln.diameter), "grade": ln.grade or "", "ea_N": float(ln.ea),
                         "annual_damage": float(sz.row_damage), "max_tension_N": float(sz.max_tension)}
                        for ln, sz in runs]
    return final


def _with_note(values: dict, note: str) -> dict:
    out = dict(values)
    out["sizing_note"] = "; ".join(n for n in (note, out.get("sizing_note") or "") if n)
    return out


def _finish(sizing: _Sizing, passes: int, *, converged: bool, run_line, cand=None, cap: int = 0) -> dict:
    values = dict(sizing.values, sizing_iterations=passes)
    if converged:
        what = "sized" if sizing.sized.line is not None else "the largest catalogue line checked"
        return _with_note(values, f"compliant line: {what} with its own simulated loads ({line_name(run_line)}; "
                                  f"{passes} sizing(s), {passes - 1} re-simulation(s))")
    return _with_note(values, f"compliant line: not converged after the cap of {cap} sizings ([sizing] "
                              f"max_iterations): the loads of {line_name(run_line)} size {line_name(cand)}; the size "
                              f"given is from the loads of {line_name(run_line)}, not its own")


def _oscillation(cycle: list, passes: int, *, spec, dff: float) -> dict:
    """The sizing of a cycle of sizes: each line of ``cycle`` checked with its own loads."""
    checks = []
    for line, sizing in cycle:
        own = size_line(sizing.damages, sizing.components, [line], dff=dff, design_life=spec.design_life_years,
                        design_tension=sizing.tensions)
        checks.append((line, sizing, own))
    passing = [x for x in checks if x[2].line is not None]
    line, sizing, own = min(passing, key=lambda x: (x[0].diameter, x[0].mbs)) if passing else \
        max(checks, key=lambda x: (x[0].diameter, x[0].mbs))
    values = dict(sizing.values, sizing_iterations=passes, sized_fatigue_life_years=own.fatigue_life_years,
                  sized_uls_utilisation=own.uls_utilisation, sizing_note=own.note)
    names = ", ".join(line_name(ln) for ln, _, _ in checks[:-1]) + f" and {line_name(checks[-1][0])}"
    if own.line is not None:
        values.update(required_diameter_m=line.diameter, required_grade=line.grade or "", required_mbs_N=line.mbs,
                      line_mass_kg=line.mass * sizing.tether_length)
        kept = f"kept {line_name(line)}, the smallest of them that passes with its own simulated loads"
    else:
        for k in ("required_diameter_m", "required_mbs_N", "line_mass_kg"):
            values[k] = math.nan
        values["required_grade"] = ""
        kept = f"none passes with its own simulated loads (the largest, {line_name(line)}, shown)"
    how = "each sized from the other's loads" if len(checks) == 2 else "each sized from the loads of the one before"
    return _with_note(values, f"compliant line: the size oscillates between {names} ({how}; {passes} sizings): "
                              f"{kept}")
