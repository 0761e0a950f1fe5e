"""Trade-offs of a study: the Pareto front and the damping steps 0-2 (model.md section 8).

When the PTO damping is swept, the study's control steps are the rows of their own table
(:func:`control_steps`, ``steps.csv``: the configuration table keeps one row per
configuration), one per group of the other swept keys and step:

``step0``
    the best single damping: the configuration of most effective annual energy;
``step1``
    the best damping per sea state and tide case (the controller tunes per sea state):
    in every cell the damping of most seed-mean effective power;
``step2``
    step 1 under a load limit: in every cell the damping of most power among those
    whose records have no peak of ``T - F_p`` above the study's ``peak_threshold_N``
    (where every damping exceeds it, the one with fewest such peaks, then most power).

A cell's contributions (energy, damage per component, peaks, stop hits) are those of the
chosen configuration in that cell, weighted like the damage; a step's totals are their
sums. :func:`pareto_front` marks the designs no other beats in both annual damage and annual
energy; a study judges its configurations and its control steps together (a step can
dominate a configuration).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from ..constants import JOULES_PER_MWH, SECONDS_PER_YEAR
from .postprocess import fatigue_pass

__all__ = ["pareto_front", "pareto_mask", "select_per_cell", "control_steps", "DAMPING_KEY"]

DAMPING_KEY = "device.pto_damping"


def pareto_mask(values: np.ndarray, directions: list[str]) -> np.ndarray:
    """Non-dominated rows of ``values`` under ``directions``.

    Parameters
    ----------
    values : numpy.ndarray
        Objective values, shape (n, k).
    directions : list of str
        ``"maximize"`` or ``"minimize"`` per objective, length k.

    Returns
    -------
    numpy.ndarray
        bool, shape (n,): True where no other row is at least as good in every objective and
        better in one.
    """
    v = np.asarray(values, dtype=float) * np.array([-1.0 if d == "maximize" else 1.0 for d in directions])
    n = len(v)
    keep = np.ones(n, dtype=bool)
    for i in range(n):
        dominated = np.all(v <= v[i], axis=1) & np.any(v < v[i], axis=1)
        keep[i] = not dominated.any()
    return keep


def pareto_front(damage: np.ndarray, energy: np.ndarray) -> np.ndarray:
    """Non-dominated designs: less damage and more energy (minimise damage, maximise energy).

    Parameters
    ----------
    damage : numpy.ndarray
        Annual damage per design, shape (n,) [1/year].
    energy : numpy.ndarray
        Annual energy per design, shape (n,) [MWh].

    Returns
    -------
    numpy.ndarray
        Boolean, shape (n,): True where no other design has ``damage <=`` and
        ``energy >=`` with one of them strict. NaN entries are never on the front.
    """
    damage, energy = np.asarray(damage, dtype=float), np.asarray(energy, dtype=float)
    ok = np.isfinite(damage) & np.isfinite(energy)
    front = ok.copy()
    for i in np.nonzero(ok)[0]:
        better = ok & (damage <= damage[i]) & (energy >= energy[i]) & ((damage < damage[i]) | (energy > energy[i]))
        if better.any():
            front[i] = False
    return front


def select_per_cell(cells: pd.DataFrame, *, limit: str | None = None) -> pd.DataFrame:
    """Choose one configuration per (sea_state, tide) cell.

    Parameters
    ----------
    cells : pandas.DataFrame
        One row per (configuration, sea_state, tide) with ``power`` [W] (seed-mean
        effective power) and, for ``limit="peaks"``, ``peaks`` (seed-mean count of peaks
        above the threshold) [-].
    limit : None or "peaks"
        No limit (most power, step 1) or no peaks above the threshold (step 2).

    Returns
    -------
    pandas.DataFrame
        The chosen rows, one per cell.
    """
    chosen = []
    for _, g in cells.groupby(["sea_state", "tide"], sort=True):
        cand = g
        if limit == "peaks":
            clean = g[g["peaks"] == 0]
            cand = clean if len(clean) else g[g["peaks"] == g["peaks"].min()]
        chosen.append(cand.loc[cand["power"].idxmax()])
    return pd.DataFrame(chosen).reset_index(drop=True)


def _cells(frame: pd.DataFrame, damage, exposure, configurations: list[int]) -> pd.DataFrame:
    """Per (configuration, sea_state, tide): power, peaks, exposure, damage per component per year.

    ``damage``: the annual damage of every cell (``damage_per_year`` over configuration,
    sea_state, tide, component); ``exposure``: the study's exposure table."""
    sub = frame[frame["configuration"].isin(configurations)]
    by = [sub["configuration"], sub["sea_state"], sub["tide"]]
    g = sub.groupby(["configuration", "sea_state", "tide"])
    cell = g.agg(power=("mean_effective_power_W", "mean"), absorbed=("mean_power_W", "mean"),
                 duration=("fatigue_duration_s", "first"), max_tension=("max_tension_N", "max"),
                 hm0=("hm0", "first"), period=("period", "first")).reset_index()
    cell["peaks"] = g["peaks_over_threshold"].mean().to_numpy() if "peaks_over_threshold" in sub else 0.0
    cell["hits"] = (sub["end_stop_hits_upper"] + sub["end_stop_hits_lower"]).groupby(by).mean().to_numpy()
    cell["slack"] = sub["slack_events"].groupby(by).mean().to_numpy()
    at = {"sea_state": xr.DataArray(cell["sea_state"].to_numpy()), "tide": xr.DataArray(cell["tide"].to_numpy())}
    cell["p_tide"] = exposure["p_tide"].sel(tide=at["tide"]).values
    cell["fraction"] = exposure["fraction"].sel(**at).values
    cell["seconds"] = exposure["seconds"].sel(**at).values
    dpy = damage["damage_per_year"].sel(configuration=xr.DataArray(cell["configuration"].to_numpy()), **at)
    for comp in damage["component"].values:  # each cell's damage per year, weighted
        cell[f"damage.{comp}"] = dpy.sel(component=comp).values.astype(float)
    return cell


def _step_row(name: str, chosen: pd.DataFrame, group: dict, spec, components: list[str], dff: float) -> dict:
    w = chosen["fraction"]
    year = SECONDS_PER_YEAR / JOULES_PER_MWH
    row: dict[str, Any] = {"step": name, **group, "configuration": None, DAMPING_KEY: None}
    row["aep_MWh"] = float((chosen["power"] * w).sum() * year)
    row["aep_absorbed_MWh"] = float((chosen["absorbed"] * w).sum() * year)
    damages = {comp: float(chosen[f"damage.{comp}"].sum()) for comp in components}
    gov = max(damages, key=lambda k: damages[k])
    row["annual_damage"] = damages[gov]
    for comp, v in damages.items():
        row[f"annual_damage.{comp}"] = v
    row["governing_component"] = gov
    life = math.inf if damages[gov] == 0 else 1.0 / (dff * damages[gov])
    row["fatigue_life_years"] = life
    row["fatigue_pass"] = fatigue_pass(life, spec.design_life_years)
    weighted = chosen[chosen["p_tide"] > 0]
    row["max_tension_N"] = float(weighted["max_tension"].max())
    rate = chosen["seconds"] / chosen["duration"]
    row["peaks_over_threshold_per_year"] = float((chosen["peaks"] * rate).sum())
    row["end_stop_hits_per_year"] = float((chosen["hits"] * rate).sum())
    row["slack_events_per_year"] = float((chosen["slack"] * rate).sum())
    return row


def control_steps(configurations: pd.DataFrame, frame: pd.DataFrame, spec, numbers, exposure
                  ) -> tuple[pd.DataFrame | None, pd.DataFrame | None]:
    """The control steps 0-2 when the damping is swept (the ``steps.csv`` rows) and their choices.

    Parameters
    ----------
    configurations : pandas.DataFrame
        The configuration table (integer ``configuration``, the swept keys, the numbers).
    frame : pandas.DataFrame
        The case table (one row per record).
    spec : moorfat.studies.spec.StudySpec
    numbers : moorfat.studies.postprocess.SiteNumbers
        The annual numbers of every configuration (the damage of every cell, the DFF).
    exposure : xarray.Dataset
        The study's exposure table (:func:`moorfat.studies.exposure.exposure_table`).

    Returns
    -------
    steps : pandas.DataFrame or None
        One row per group of the other swept keys x step: ``step`` (``step0``, ``step1``,
        ``step2``; step 2 needs ``peak_threshold_N``), the group's keys, ``configuration``
        (the configuration step 0 chose; empty for steps 1 and 2, which choose per cell),
        ``device.pto_damping`` (step 0's; empty otherwise) and the numbers of the
        configuration table under its column names. ``None`` without a damping sweep.
    optimal : pandas.DataFrame or None
        One row per step x group x (sea_state, tide): the damping chosen and its numbers.
    """
    if DAMPING_KEY not in spec.swept_keys:
        return None, None
    others = [k for k in spec.swept_keys if k != DAMPING_KEY]
    components = [str(c) for c in numbers.damage["component"].values]
    dff = float(numbers.annual["dff"].iloc[0])
    columns = [c for c in configurations.columns if c != "configuration" and c not in spec.swept_keys]
    rows, optimal = [], []
    groups = configurations.groupby(others, sort=False, dropna=False) if others else [((), configurations)]
    for gkey, g in groups:
        gkey = gkey if isinstance(gkey, tuple) else (gkey,)
        group = dict(zip(others, gkey))
        best = g.loc[g["aep_MWh"].astype(float).idxmax()]
        rows.append({"step": "step0", **group, "configuration": int(best["configuration"]),
                     DAMPING_KEY: best[DAMPING_KEY], **{k: best[k] for k in columns}})
        cells = _cells(frame, numbers.damage, exposure, [int(c) for c in g["configuration"]])
        damping = dict(zip(g["configuration"].astype(int), g[DAMPING_KEY].astype(float)))
        steps = [("step1", None)]
        if spec.peak_threshold is not None:
            steps.append(("step2", "peaks"))
        for name, limit in steps:
            chosen = select_per_cell(cells, limit=limit)
            row = _step_row(name, chosen, group, spec, components, dff)
            row["available_MWh_per_m"] = float(g["available_MWh_per_m"].iloc[0])
            row["efficiency"] = row["aep_absorbed_MWh"] * float(g["efficiency"].iloc[0] / g["aep_absorbed_MWh"].iloc[0]) \
                if float(g["aep_absorbed_MWh"].iloc[0]) > 0 else float("nan")
            rows.append(row)
            optimal.append(pd.DataFrame({
                "step": name, **{k: v for k, v in group.items()}, "sea_state": chosen["sea_state"].astype(int),
                "tide": chosen["tide"].astype(int), "hm0": chosen["hm0"], "period": chosen["period"],
                "configuration": chosen["configuration"].astype(int),
                DAMPING_KEY: chosen["configuration"].map(damping), "mean_effective_power_W": chosen["power"],
                "peaks_over_threshold": chosen["peaks"],
            }))
    steps = pd.DataFrame(rows, columns=["step", *others, "configuration", DAMPING_KEY, *columns])
    steps["configuration"] = steps["configuration"].astype("Int64")  # empty for steps 1 and 2
    return steps, pd.concat(optimal, ignore_index=True) if optimal else None
