"""The designs of a study as the report shows them: its configurations and its control steps.

``configurations.csv`` holds the swept configurations (an integer ``configuration``),
``steps.csv`` the control steps 0-2 of a damping sweep (a ``step`` column and the group
of the other swept keys). :func:`designs` puts both in one table with a ``design`` name
per row, which the verdict, the recommended design and the trade-off figure read;
:func:`design_of` finds ``study.json``'s ``recommended`` in it; :func:`steps_table` is the
report's table of the steps.
"""

from __future__ import annotations

import math
from typing import Any

from .crosstabs import DAMPING_COLUMNS
from .tables import as_number, column, key_columns, plain, table_of

__all__ = ["designs", "design_of", "step_component_rows", "steps_table", "verdict_design"]


def designs(conf, steps, keys: list[str]):
    """The configurations and the control steps in one table for the verdict and the trade-off figure.

    Column ``design`` names each row: a configuration by its number (``"5"``), a control step
    by its step and group (``"step1"``, ``"step1[device.immersion=0.0]"``); ``is_step`` marks
    the steps. A configuration is listed before the steps.
    """
    import pandas as pd

    out = conf.assign(design=conf["configuration"].astype(str), is_step=False, step=None)
    if steps is None or not len(steps):
        return out
    others = _step_keys(steps, keys)
    names = [_step_name(r, others) for _, r in steps.iterrows()]
    return pd.concat([out, steps.assign(design=names, is_step=True)], ignore_index=True)


def _step_keys(steps, keys: list[str]) -> list[str]:
    """The swept keys that group the control steps (every swept key but the damping)."""
    return [k for k in keys if k in steps.columns and k not in DAMPING_COLUMNS]


def _step_name(row, others: list[str]) -> str:
    """``"step1"``, or ``"step1[device.immersion=0.0, device.control=none]"`` with other swept keys."""
    group = ", ".join(f"{k}={plain(row.get(k))}" for k in others)
    return str(row["step"]) + (f"[{group}]" if group else "")


def _same(a, b) -> bool:
    """Two values of a file equal (numbers as numbers, anything else as text)."""
    x, y = as_number(a), as_number(b)
    if x is not None and y is not None:
        return x == y
    return plain(a) == plain(b) or str(plain(a)) == str(plain(b))


def design_of(rec: dict, designs) -> str | None:
    """The ``design`` name of ``study.json``'s ``recommended`` (a configuration or a step), if listed."""
    if rec.get("step") is not None:
        group = rec.get("group") or {}
        for _, r in designs[designs["is_step"]].iterrows():
            if str(r["step"]) == str(rec["step"]) and all(k in r.index and _same(r[k], v) for k, v in group.items()):
                return str(r["design"])
        return None
    sel = designs[~designs["is_step"] & (designs["design"] == str(rec.get("configuration")))]
    return str(sel["design"].iloc[0]) if len(sel) else None


def steps_table(steps, keys: list[str], components: list[str]) -> dict[str, Any]:
    """The control steps (``steps.csv``): step, group, step 0's configuration and the numbers."""
    others = _step_keys(steps, keys)
    cols = [column("step", "step", kind="text"), *key_columns(others, steps),
            column("configuration", "config. (step0)", kind="text")]
    cols += [c for c in (
        column("aep_MWh", "AEP effective", "MWh/year"), column("aep_absorbed_MWh", "AEP absorbed", "MWh/year"),
        column("efficiency", "efficiency", "-"),
        column("annual_damage", "annual damage (governing)", "1/year"),
        *[column(f"annual_damage.{n}", f"damage {n}", "1/year") for n in components],
        column("governing_component", "governing", kind="text"),
        column("fatigue_life_years", "life with DFF", "years"), column("fatigue_pass", "fatigue", kind="pass"),
        column("max_tension_N", "max tension", "kN", scale=1e-3),
        column("end_stop_hits_per_year", "end-stop hits", "1/year"),
        column("slack_events_per_year", "slack events", "1/year"),
        column("peaks_over_threshold_per_year", "peaks over threshold", "1/year"),
        column("pareto", "Pareto", kind="bool"),
    ) if c["key"] in steps.columns]
    return table_of(cols, steps)


def verdict_design(study: dict, conf, designs) -> tuple[str, str]:
    """The design the verdict is about and why: the recommended one, the only, the governing or the first."""
    ids = list(conf["configuration"].astype(str))
    rec = study.get("recommended") or None
    gov = study.get("governing") or None
    if rec and design_of(rec, designs) is not None:
        return design_of(rec, designs), "the recommended design"
    if len(ids) == 1:
        return ids[0], "the only configuration"
    if gov and str(gov.get("configuration")) in ids:
        return str(gov["configuration"]), "the governing configuration"
    return ids[0], "the first configuration (no recommendation, no governing case given)"


def step_component_rows(annual: Any, step: Any, name: str) -> Any:
    """annual.csv-like rows of a control step's components, for the verdict's component table.

    A control step has no rows in ``annual.csv``: its damage per component is the steps
    table's ``annual_damage.<component>``; the curve and the DFF are the component's (the
    same in every configuration), and the life is ``1 / (DFF D)`` as for a configuration
    (:func:`moorfat.fatigue.damage.fatigue_life`).

    Parameters
    ----------
    annual : pandas.DataFrame
        The study's ``annual.csv`` (configuration, component, damage_per_year [1/year], dff,
        life_years [years], curve, ...).
    step : pandas.Series
        The step's row of :func:`designs` (``annual_damage.<component>`` [1/year]).
    name : str
        The step's design name (``"step1"``, ``"step1[...]"``).

    Returns
    -------
    pandas.DataFrame
        One row per component: ``configuration`` = ``name``, ``damage_per_year`` [1/year],
        ``life_years`` [years] (``inf`` for zero damage, NaN where unknown), the rest as in
        ``annual``.
    """
    if not len(annual):
        return annual
    rows = annual.drop_duplicates("component").assign(configuration=name).copy()
    damage = [as_number(step.get(f"annual_damage.{c}")) for c in rows["component"]]
    dff = [as_number(f) for f in rows["dff"]]
    rows["damage_per_year"] = [math.nan if d is None else d for d in damage]
    rows["life_years"] = [math.nan if d is None or f is None else (math.inf if d == 0 else 1.0 / (f * d))
                          for d, f in zip(damage, dff)]
    return rows

