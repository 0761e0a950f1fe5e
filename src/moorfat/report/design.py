"""The report's "Design answer" section: what ``moorfat optimise`` found (issue 23).

Read from the optimisation directory's ``trials.csv`` and ``best.json``
(:mod:`moorfat.studies.optimise`); the section is shown only when the directory holds
them. Its parts: the problem (objective(s), variables and their bounds, constraints), the
best feasible design with its sized line and verdict (or the constraint no design within the
bounds meets and by how much), the convergence (each trial's objective and the running best
feasible one), the Pareto front of several objectives, and the sensitivity of the objective
to each variable (Spearman's rank correlation over the finished trials for a numeric
variable, the mean objective per value for a choice).
"""

from __future__ import annotations

import json
import logging
import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .tables import as_number, column, plain, table_of

logger = logging.getLogger(__name__)

__all__ = ["design_answer", "plot_convergence", "plot_pareto", "plot_sensitivity", "design_figures"]

_VARIABLE_SECTIONS = ("device.", "environment.", "hydrodynamics.", "waves.", "simulation.", "fatigue.")
_LABELS = {"aep": ("effective AEP", "MWh/year", 1.0), "aep_per_line_mass": ("AEP per line mass", "MWh/year/t", 1e3),
           "line_mass": ("line mass", "t", 1e-3)}


def design_answer(directory: str | Path) -> dict[str, Any] | None:
    """The section's context from ``trials.csv`` and ``best.json``, or None without them.

    Returns
    -------
    dict or None
        ``objectives`` (names, labels), ``variables`` (keys), ``n_trials``, ``n_feasible``,
        ``best`` (``best.json``), ``best_table`` (label/value rows), ``trials`` (the trials
        table, best first, at most 20 rows), ``sensitivity`` (table), ``points`` (per trial:
        ``trial``, ``feasible``, objective values, variable values).
    """
    d = Path(directory)
    if not (d / "trials.csv").is_file() or not (d / "best.json").is_file():
        return None
    trials = pd.read_csv(d / "trials.csv")
    best = json.loads((d / "best.json").read_text())
    names = list(best.get("objectives") or [])
    variables = [c for c in trials.columns if c.startswith(_VARIABLE_SECTIONS)]
    done = trials[trials["state"] == "complete"].copy()
    objective_cols = [f"objective.{n}" for n in names]
    constraint_cols = [c for c in trials.columns if c.startswith("constraint.")]
    constrained = [c.removeprefix("constraint.") for c in constraint_cols]
    cols = [column("trial", "trial", kind="int"),
            *[column(v, v.split(".", 1)[1], kind="text" if done[v].dtype == object else "num") for v in variables],
            *[column(c, _LABELS.get(n, (n, "", 1.0))[0], _LABELS.get(n, (n, "", 1.0))[1],
                     scale=_LABELS.get(n, (n, "", 1.0))[2]) for n, c in zip(names, objective_cols)],
            *[column(c, c.replace("_", " ")) for c in constrained if c in done],
            column("feasible", "feasible", kind="pass"),
            column("required_diameter_m", "sized line", "mm", scale=1e3),
            column("n_computed", "records computed", kind="int"), column("n_reused", "records reused", kind="int")]
    sign = -1.0 if (best.get("directions") or ["maximize"])[0] == "maximize" else 1.0
    shown = done.sort_values(["feasible", objective_cols[0]], ascending=[False, sign > 0]).head(20) if len(done) \
        else done
    sensitivity = []
    if len(done) >= 3 and names:
        y = done[objective_cols[0]].astype(float)
        for v in variables:
            x = done[v]
            row: dict[str, Any] = {"variable": v, "values": None, "rank_correlation": None, "by_value": None}
            if pd.api.types.is_numeric_dtype(x) and x.nunique() > 1:
                row["rank_correlation"] = as_number(x.rank().corr(y.rank()))
                row["values"] = f"{x.min():.4g} .. {x.max():.4g}"
            else:
                means = y.groupby(x.astype(str)).mean()
                row["values"] = ", ".join(sorted(means.index))
                row["by_value"] = "; ".join(f"{k}: {m:.4g}" for k, m in means.items())
            sensitivity.append(row)
    sens_cols = [column("variable", "variable", kind="text"), column("values", "values tried", kind="text"),
                 column("rank_correlation", f"rank correlation with {names[0] if names else 'the objective'}"),
                 column("by_value", "mean objective by value", kind="text")]
    best_rows = []
    for k, v in (best.get("params") or {}).items():
        best_rows.append({"label": k, "value": plain(v), "unit": ""})
    for k, v in (best.get("values") or {}).items():
        label, unit, scale = _LABELS.get(k, (k, "", 1.0))
        best_rows.append({"label": label, "value": None if v is None else v * scale, "unit": unit})
    design = best.get("design") or {}
    if design.get("required_diameter_m") is not None:
        best_rows.append({"label": "sized line", "value": f"{design['required_diameter_m'] * 1e3:g} mm "
                          f"{design.get('required_grade') or ''}".strip(), "unit": ""})
        best_rows.append({"label": "line mass", "value": as_number(design.get("line_mass_kg")), "unit": "kg"})
    labels = {"fatigue_life_years": ("fatigue life with the study's line (DFF applied)", "years"),
              "uls_utilisation": ("ULS utilisation with the study's line", "-"),
              "sized_fatigue_life_years": ("fatigue life of the sized line (no DFF)", "years"),
              "sized_uls_utilisation": ("ULS utilisation of the sized line", "-"),
              "required_diameter_m": ("required diameter", "m"), "line_mass_kg": ("line mass", "kg")}
    for k in dict.fromkeys(("fatigue_life_years", "uls_utilisation", "sized_fatigue_life_years",
                            "sized_uls_utilisation", *constrained)):
        if k in design and design.get(k) is not None and k != "line_mass_kg":
            label, unit = labels.get(k, (k.replace("_", " "), ""))
            best_rows.append({"label": label, "value": as_number(design.get(k)), "unit": unit})
    points = {"trial": [int(t) for t in done["trial"]], "feasible": [bool(f) for f in done["feasible"]],
              "objectives": {n: [as_number(v) for v in done[c]] for n, c in zip(names, objective_cols)},
              "variables": {v: [plain(x) for x in done[v]] for v in variables}}
    return {"objectives": [{"name": n, "label": _LABELS.get(n, (n,))[0]} for n in names], "variables": variables,
            "constraints": constrained, "n_trials": int(len(trials)), "n_complete": int(len(done)),
            "n_feasible": int(done["feasible"].sum()) if len(done) else 0,
            **{k: int(pd.to_numeric(trials[k], errors="coerce").fillna(0).sum()) if k in trials else 0
               for k in ("n_computed", "n_reused")},
            "best": plain(best), "best_table": best_rows, "trials": table_of(cols, shown),
            "sensitivity": table_of(sens_cols, pd.DataFrame(sensitivity)) if sensitivity else None,
            "points": points}


def plot_convergence(trials, values, feasible, *, label: str, maximize: bool = True, scale: float = 1.0, ax=None):
    """Each trial's objective (filled: feasible, open: infeasible) and the running best feasible one.

    Parameters
    ----------
    trials : sequence of int, shape (n,)
    values : sequence of float, shape (n,)
        Objective in SI units.
    feasible : sequence of bool, shape (n,)
    label : str
        Axis label with the unit.
    maximize : bool
    scale : float
        Display scale.
    ax : matplotlib.axes.Axes
    """
    t = np.asarray(trials, dtype=int)
    v = np.asarray([math.nan if x is None else x for x in values], dtype=float) * scale
    f = np.asarray(feasible, dtype=bool)
    order = np.argsort(t)
    t, v, f = t[order], v[order], f[order]
    ax.scatter(t[f], v[f], s=18, color="C0", label="feasible")
    ax.scatter(t[~f], v[~f], s=18, facecolors="none", edgecolors="C3", label="infeasible")
    best, run = math.nan, []
    for vi, fi in zip(v, f):
        if fi and math.isfinite(vi) and (math.isnan(best) or (vi > best if maximize else vi < best)):
            best = vi
        run.append(best)
    ax.step(t, run, where="post", color="C0", lw=1.2, label="best feasible so far")
    ax.set_xlabel("trial")
    ax.set_ylabel(label)
    ax.legend(loc="best", frameon=False)
    ax.grid(alpha=0.3)


def plot_pareto(x, y, feasible, front, *, labels: tuple[str, str], scales=(1.0, 1.0), ax=None):
    """Two objectives of every trial, the feasible Pareto front joined (shape (n,) each)."""
    x = np.asarray([math.nan if a is None else a for a in x], dtype=float) * scales[0]
    y = np.asarray([math.nan if a is None else a for a in y], dtype=float) * scales[1]
    f = np.asarray(feasible, dtype=bool)
    p = np.asarray(front, dtype=bool)
    ax.scatter(x[f], y[f], s=18, color="C0", label="feasible")
    ax.scatter(x[~f], y[~f], s=18, facecolors="none", edgecolors="C3", label="infeasible")
    if p.any():
        o = np.argsort(x[p])
        ax.plot(x[p][o], y[p][o], "-o", color="C2", ms=4, label="Pareto front")
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.legend(loc="best", frameon=False)
    ax.grid(alpha=0.3)


def plot_sensitivity(points: dict, objective: str, *, label: str, scale: float = 1.0, ax=None):
    """The objective against each variable (each variable on its own rank-normalised axis 0..1)."""
    y = np.asarray([math.nan if a is None else a for a in points["objectives"][objective]], dtype=float) * scale
    f = np.asarray(points["feasible"], dtype=bool)
    for i, (key, values) in enumerate(points["variables"].items()):
        codes = pd.Series([str(v) for v in values])
        numeric = pd.to_numeric(pd.Series(values), errors="coerce")
        if numeric.notna().all() and numeric.nunique() > 1:
            x = ((numeric - numeric.min()) / (numeric.max() - numeric.min())).to_numpy()
        else:
            cats = sorted(codes.unique())
            x = codes.map({c: (j / max(len(cats) - 1, 1)) for j, c in enumerate(cats)}).to_numpy(dtype=float)
        ax.scatter(x[f] + 0.01 * i, y[f], s=14, color=f"C{i}", label=key.split(".", 1)[1])
        ax.scatter(x[~f] + 0.01 * i, y[~f], s=14, facecolors="none", edgecolors=f"C{i}")
    ax.set_xlabel("variable, scaled from its lowest (0) to its highest (1) value tried")
    ax.set_ylabel(label)
    ax.legend(loc="best", frameon=False)
    ax.grid(alpha=0.3)


def design_figures(ctx: dict[str, Any], figure) -> dict[str, Any]:
    """The section's figures as data URIs (``figure(height, draw)`` of :mod:`moorfat.report.build`)."""
    from ..studies.tradeoffs import pareto_mask

    des = ctx.get("design")
    out: dict[str, Any] = {"convergence": None, "pareto": None, "sensitivity": None}
    if des is None or not des["points"]["trial"]:
        return out
    pts = des["points"]
    directions = des["best"].get("directions") or ["maximize"]
    names = [o["name"] for o in des["objectives"]]
    lab = {n: _LABELS.get(n, (n, "", 1.0)) for n in names}
    first = names[0]
    out["convergence"] = figure(2.8, lambda ax: plot_convergence(
        pts["trial"], pts["objectives"][first], pts["feasible"], label=f"{lab[first][0]} [{lab[first][1]}]",
        maximize=directions[0] == "maximize", scale=lab[first][2], ax=ax))
    if len(names) > 1:
        a, b = names[:2]
        va = np.asarray([math.nan if v is None else v for v in pts["objectives"][a]], dtype=float)
        vb = np.asarray([math.nan if v is None else v for v in pts["objectives"][b]], dtype=float)
        ok = np.asarray(pts["feasible"], dtype=bool) & np.isfinite(va) & np.isfinite(vb)
        front = np.zeros(len(va), dtype=bool)
        if ok.any():
            front[np.flatnonzero(ok)] = pareto_mask(np.column_stack([va[ok], vb[ok]]), directions[:2])
        out["pareto"] = figure(3.0, lambda ax: plot_pareto(
            va, vb, pts["feasible"], front, labels=(f"{lab[a][0]} [{lab[a][1]}]", f"{lab[b][0]} [{lab[b][1]}]"),
            scales=(lab[a][2], lab[b][2]), ax=ax))
    out["sensitivity"] = figure(2.8, lambda ax: plot_sensitivity(
        pts, first, label=f"{lab[first][0]} [{lab[first][1]}]", scale=lab[first][2], ax=ax))
    return out
