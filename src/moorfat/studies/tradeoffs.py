"""Trade-offs of a study: the Pareto front and the damping steps 0-2 (model.md section 8).

When the PTO damping is swept, the study's control steps become extra rows of the
configuration table, per group of the other swept keys:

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
sums. :func:`pareto_front` marks the configurations no other beats in both annual damage
and annual energy.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from ..constants import SECONDS_PER_YEAR

__all__ = ["pareto_front", "select_per_cell", "add_tradeoffs", "DAMPING_KEY"]

DAMPING_KEY = "device.pto_damping"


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


def _cells(frame: pd.DataFrame, sites, configurations: list[int]) -> pd.DataFrame:
    """Per (configuration, sea_state, tide): power, peaks, weights, damage per component per year."""
    out = []
    for c in configurations:
        sub = frame[frame["configuration"] == c]
        g = sub.groupby(["sea_state", "tide"])
        cell = g.agg(power=("mean_effective_power_W", "mean"), absorbed=("mean_power_W", "mean"),
                     p_ss=("probability", "first"), p_tide=("tide_fraction", "first"),
                     duration=("fatigue_duration_s", "first"), max_tension=("max_tension_N", "max"),
                     hm0=("hm0", "first"), period=("period", "first")).reset_index()
        cell["peaks"] = g["peaks_over_threshold"].mean().to_numpy() if "peaks_over_threshold" in sub else 0.0
        hits = (sub["end_stop_hits_upper"] + sub["end_stop_hits_lower"]).groupby([sub["sea_state"], sub["tide"]])
        cell["hits"] = hits.mean().to_numpy()
        slack = sub["slack_events"].groupby([sub["sea_state"], sub["tide"]])
        cell["slack"] = slack.mean().to_numpy()
        dpy = sites[c].damage["damage_per_year"]  # (sea_state, tide, component), weighted
        for comp in dpy["component"].values:
            d = dpy.sel(component=comp).values
            cell[f"damage.{comp}"] = [float(d[int(i), int(k)]) for i, k in zip(cell["sea_state"], cell["tide"])]
        cell["configuration"] = c
        out.append(cell)
    return pd.concat(out, ignore_index=True)


def _step_row(name: str, chosen: pd.DataFrame, group: dict, spec, components: list[str], dff: float) -> dict:
    w = chosen["p_ss"] * chosen["p_tide"]
    year = SECONDS_PER_YEAR / 3.6e9
    row: dict[str, Any] = {"configuration": name, **group, DAMPING_KEY: None}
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
    from .study import fatigue_pass

    row["fatigue_pass"] = fatigue_pass(life, spec.design_life_years)
    weighted = chosen[chosen["p_tide"] > 0]
    row["max_tension_N"] = float(weighted["max_tension"].max())
    rate = w * SECONDS_PER_YEAR / chosen["duration"]
    row["peaks_over_threshold_per_year"] = float((chosen["peaks"] * rate).sum())
    row["end_stop_hits_per_year"] = float((chosen["hits"] * rate).sum())
    row["slack_events_per_year"] = float((chosen["slack"] * rate).sum())
    return row


def add_tradeoffs(configurations: pd.DataFrame, frame: pd.DataFrame, by_ss: pd.DataFrame, spec, sites
                  ) -> tuple[pd.DataFrame, pd.DataFrame | None]:
    """Append the step 0-2 rows when the damping is swept; returns the table and ``optimal_damping``.

    Returns
    -------
    configurations : pandas.DataFrame
        With rows ``step0``, ``step1``, ``step2`` (per group of the other swept keys;
        step 2 needs ``peak_threshold_N``).
    optimal : pandas.DataFrame or None
        One row per step x group x (sea_state, tide): the damping chosen and its numbers.
    """
    if DAMPING_KEY not in spec.swept_keys:
        return configurations, None
    others = [k for k in spec.swept_keys if k != DAMPING_KEY]
    components = [str(c) for c in sites[0].annual.index]
    dff = float(sites[0].annual["dff"].iloc[0])
    base = configurations[configurations["configuration"].map(lambda v: isinstance(v, (int, np.integer)))]
    extra, optimal = [], []
    groups = base.groupby(others, sort=False, dropna=False) if others else [((), base)]
    for gkey, g in groups:
        gkey = gkey if isinstance(gkey, tuple) else (gkey,)
        group = dict(zip(others, gkey))
        suffix = "" if not others else "[" + ", ".join(f"{k}={v}" for k, v in group.items()) + "]"
        best = g.loc[g["aep_MWh"].astype(float).idxmax()].to_dict()
        best["configuration"] = f"step0{suffix}"
        extra.append(best)
        cells = _cells(frame, sites, [int(c) for c in g["configuration"]])
        damping = dict(zip(g["configuration"].astype(int), g[DAMPING_KEY].astype(float)))
        steps = [("step1", None)]
        if spec.peak_threshold is not None:
            steps.append(("step2", "peaks"))
        for name, limit in steps:
            chosen = select_per_cell(cells, limit=limit)
            row = _step_row(f"{name}{suffix}", chosen, group, spec, components, dff)
            row["available_MWh_per_m"] = float(g["available_MWh_per_m"].iloc[0])
            row["efficiency"] = row["aep_absorbed_MWh"] * float(g["efficiency"].iloc[0] / g["aep_absorbed_MWh"].iloc[0]) \
                if float(g["aep_absorbed_MWh"].iloc[0]) > 0 else float("nan")
            extra.append(row)
            optimal.append(pd.DataFrame({
                "step": name, **{k: v for k, v in group.items()}, "sea_state": chosen["sea_state"].astype(int),
                "tide": chosen["tide"].astype(int), "hm0": chosen["hm0"], "period": chosen["period"],
                "configuration": chosen["configuration"].astype(int),
                DAMPING_KEY: chosen["configuration"].map(damping), "mean_effective_power_W": chosen["power"],
                "peaks_over_threshold": chosen["peaks"],
            }))
    out = pd.concat([configurations, pd.DataFrame(extra)], ignore_index=True)
    return out, pd.concat(optimal, ignore_index=True) if optimal else None
