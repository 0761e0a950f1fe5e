"""Frequency-domain screening of an optimisation's designs: the physically informed warm start.

Before its first trial, :func:`moorfat.studies.optimise.optimise` screens candidate designs
with the linear frequency-domain model (:func:`moorfat.sim.frequency_domain.response`: the
heave RAO with the power unit's spring and damper, an elastic tether in series) over the
study's sea states: for each design its linear annual energy ::

    E_year = sum_cells w_cell * sum_w P(w) 2 S_eta(w) dw * SECONDS_PER_YEAR      [J/year]

(``P`` the mean PTO power per unit amplitude squared [W/m^2], ``w_cell`` the exposure
weight the time-domain study uses) and its spectral (Dirlik) fatigue life
``1 / (DFF sum_cells D_cell)`` (:func:`moorfat.studies.postprocess.spectral_site_damage`'s
numbers). No time domain is run: a design costs a fraction of a second (one BEM model per
geometry, memoised). The designs the screening ranks best (most linear energy among those
whose screened constraints pass) are the optimiser's first trials
(``optuna.Study.enqueue_trial``); the sampler then refines them with the time-domain
numbers, which the screening only approximates (no end stops, no control, linear PTO). Once
the warm start's trials are evaluated, the screening is scaled by the median ratio of the
time-domain to the screened numbers at those designs (:func:`corrected`) and its best
untried design is queued next: the linear model's bias (typically 10-15 % on energy and
life) corrected by the runs.

The candidates are every design of a finite space (choices, stepped and integer ranges) up
to :data:`MAX_CANDIDATES`, else a lattice over each continuous range. Variables the linear
model does not see (:data:`NOT_LINEAR`: the control, the end stops, the PTO exponent, the
record's settings) are held at the study's value in the screening and left to the sampler.
"""

from __future__ import annotations

import itertools
import json
import logging
import math
from typing import Any

import numpy as np
import pandas as pd

from ..errors import InputError

logger = logging.getLogger(__name__)

__all__ = ["MAX_CANDIDATES", "NOT_LINEAR", "screened", "variable_values", "candidate_designs", "screen_designs",
           "warm_start", "finite_space", "nearest_untried", "design_key", "corrected"]

#: Most designs screened (a finite space larger than this is screened on a lattice) [-].
MAX_CANDIDATES = 400
#: Points of a continuous range in the screening lattice: at most this many [-].
MAX_LATTICE = 17
#: Run-configuration keys (and section prefixes) the linear frequency-domain model does not see.
NOT_LINEAR = ("device.control", "device.latch_threshold", "device.lock_model", "device.lock_damping",
              "device.pto_exponent", "device.tether_model", "device.end_stop_law", "device.stroke_up",
              "device.stroke_down", "device.stroke_total", "device.end_stop_height", "device.stator_height",
              "device.end_stop_damping", "device.contact_stiffness", "device.contact_damping_ratio",
              "device.end_stop_table", "device.end_stop_table_damping", "device.rated_power", "device.slow_drift",
              "device.drift_coefficients", "device.survival_setting", "device.survival_damping",
              "device.translator_mass", "device.tether_segments", "simulation.", "waves.seed",
              "waves.random_amplitudes")
#: Objectives and constraints the screening predicts (others are left to the time domain).
SCREENED_OBJECTIVE = "aep"
SCREENED_OBJECTIVE_COLUMN = "aep_MWh"
SCREENED_CONSTRAINTS = ("fatigue_life_years",)


def screened(key: str) -> bool:
    """Whether the linear frequency-domain screening sees the run-configuration key ``key``."""
    return not any(key == k or (k.endswith(".") and key.startswith(k)) for k in NOT_LINEAR)


def variable_values(variable, n: int | None = None) -> list | None:
    """Every value of a finite variable (choices, stepped or integer range) or, with ``n``, ``n``
    values spanning a continuous one (geometric with ``log``); ``None`` for a continuous
    variable without ``n``."""
    if variable.kind == "choice":
        return list(variable.choices)
    lo, hi = float(variable.low), float(variable.high)
    if variable.kind == "integer":
        step = int(variable.step or 1)
        values = list(range(int(lo), int(hi) + 1, step))
        if variable.log:
            return values if n is None or len(values) <= n else \
                sorted({int(round(v)) for v in np.geomspace(lo, hi, n)})
        return values
    if variable.step is not None:
        k = int(math.floor((hi - lo) / float(variable.step) + 1e-9))
        return [lo + i * float(variable.step) for i in range(k + 1)]  # optuna's grid of a stepped float
    if n is None:
        return None
    return list(np.geomspace(lo, hi, n) if variable.log else np.linspace(lo, hi, n))


def candidate_designs(variables) -> tuple[list[dict], bool]:
    """The designs to screen and whether they are the whole (finite) space.

    Returns
    -------
    designs : list of dict
        Values of the screened variables (:func:`screened`) per design, in a fixed order.
    finite : bool
        True when every variable is finite and ``designs`` (times the unscreened values)
        is the whole space.
    """
    keys = [v for v in variables if screened(v.key)]
    values = [variable_values(v) for v in keys]
    finite = all(vals is not None for vals in (variable_values(v) for v in variables))
    n_finite = math.prod(len(v) for v in values if v is not None)
    n_cont = sum(v is None for v in values)
    if n_cont or n_finite > MAX_CANDIDATES:
        budget = max(1, MAX_CANDIDATES // max(1, math.prod(len(v) for v in values if v is not None and len(v) <= 4)))
        m = max(3, min(MAX_LATTICE, int(budget ** (1.0 / max(1, n_cont + sum(
            v is not None and len(v) > 4 for v in values))))))
        values = [variable_values(v, m) if (vals is None or len(vals) > 4) and v.kind != "choice" else vals
                  for v, vals in zip(keys, values)]
        values = [vals if len(vals) <= MAX_LATTICE or v.kind == "choice" else
                  [vals[int(round(i))] for i in np.linspace(0, len(vals) - 1, m)] for v, vals in zip(keys, values)]
    designs = [dict(zip([v.key for v in keys], combo)) for combo in itertools.product(*values)]
    return designs[:MAX_CANDIDATES * 4], finite


def screen_designs(designs: list[dict], study_of) -> pd.DataFrame:
    """The linear annual energy and spectral fatigue life of each design.

    Parameters
    ----------
    designs : list of dict
        Values of run-configuration keys per design (:func:`candidate_designs`).
    study_of : callable
        ``study_of(params)`` -> the :class:`moorfat.studies.Study` of one design (one
        configuration); an :class:`moorfat.errors.InputError` marks a refused design.

    Returns
    -------
    pandas.DataFrame
        One row per design: its keys, ``aep_MWh`` (the linear absorbed PTO energy of
        the study's weighted cells) [MWh/year], ``fatigue_life_years`` (Dirlik, the
        governing component, with the study's DFF) [years], ``error`` (a design the input
        layer refuses: its message; its numbers NaN).
    """
    from ..constants import JOULES_PER_MWH
    from ..fatigue.damage import resolve_dff
    from .exposure import case_exposure
    from .postprocess import _spectral_damage

    rows = []
    for params in designs:
        row: dict[str, Any] = dict(params)
        try:
            study = study_of(params)
            spec = study.spec
            records, cases, _ = study.expand()
            cases = cases.drop(columns=["configuration", *spec.swept_keys]).reset_index(drop=True)
            fd = _spectral_damage(spec.records[0], records, cases, exposure=case_exposure(cases))
            dff = 1.0 if spec.dff is None else resolve_dff(spec.dff)
            damage = fd["total_dirlik"].values
            row["aep_MWh"] = float(fd["energy_J_per_year"]) / JOULES_PER_MWH
            row["fatigue_life_years"] = float(1.0 / (dff * np.max(damage))) if np.all(np.isfinite(damage)) \
                and np.max(damage) > 0 else math.nan
            row["error"] = ""
        except InputError as exc:
            row.update(aep_MWh=math.nan, fatigue_life_years=math.nan, error=str(exc))
        rows.append(row)
    return pd.DataFrame(rows)


def warm_start(screening: pd.DataFrame, keys: list[str], constraints: dict, n: int) -> list[dict]:
    """The ``n`` best screened designs: most linear energy among those whose screened
    constraints (:data:`SCREENED_CONSTRAINTS`) pass, then the least violating ones.

    Parameters
    ----------
    screening : pandas.DataFrame
        :func:`screen_designs`.
    keys : list of str
        The screened variables (the columns of ``screening`` that are parameters).
    constraints : dict
        ``[optimise.constraints]`` (``{column: {"min" | "max": bound}}``).
    n : int
        Designs wanted.

    Returns
    -------
    list of dict
        Parameters of each design (screened keys only), best first.
    """
    ok = screening[screening["error"] == ""].copy()
    if ok.empty or n < 1:
        return []
    violation = np.zeros(len(ok))
    for column, bound in constraints.items():
        if column not in SCREENED_CONSTRAINTS:
            continue
        (side, b), = bound.items()
        v = ok[column].to_numpy(dtype=float)
        rel = ((float(b) - v) if side == "min" else (v - float(b))) / (abs(float(b)) or 1.0)
        violation += np.where(np.isnan(rel), 0.0, np.clip(rel, 0.0, None))
    ok["_violation"] = violation
    ok["_aep"] = ok["aep_MWh"].fillna(-math.inf)
    ok = ok.sort_values(["_violation", "_aep"], ascending=[True, False], kind="stable")
    return [{k: _plain(r[k]) for k in keys} for _, r in ok.head(int(n)).iterrows()]


def design_key(params: dict) -> str:
    """A design's identity: its parameters as canonical JSON (numpy scalars as Python numbers)."""
    return json.dumps({k: _plain(v) for k, v in params.items()}, sort_keys=True, default=str)


def _plain(value):
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def finite_space(variables) -> list[dict] | None:
    """Every design of a finite space (all variables choices, stepped or integer ranges), in
    a fixed order; ``None`` when a variable is continuous or the space has more than
    ``100 * MAX_CANDIDATES`` designs."""
    values = [variable_values(v) for v in variables]
    if any(vals is None for vals in values) or math.prod(len(v) for v in values) > 100 * MAX_CANDIDATES:
        return None
    return [dict(zip([v.key for v in variables], combo)) for combo in itertools.product(*values)]


def nearest_untried(space: list[dict], variables, params: dict, tried: set[str]) -> dict | None:
    """The design of ``space`` nearest to ``params`` that is not in ``tried`` (design keys):
    where the sampler asked for a design tried before, the closest one it has not seen.

    Distance: each range variable scaled by its range (log scale with ``log``), a choice
    variable 0 when equal else 1; ties go to the first design of ``space``. ``None`` when
    every design was tried.
    """
    best, best_d = None, math.inf
    for design in space:
        if design_key(design) in tried:
            continue
        d = 0.0
        for v in variables:
            a, b = design[v.key], params[v.key]
            if v.kind == "choice":
                d += 0.0 if a == b else 1.0
            elif v.log:
                d += (math.log(float(a) / float(b)) / math.log(float(v.high) / float(v.low))) ** 2
            else:
                d += ((float(a) - float(b)) / (float(v.high) - float(v.low))) ** 2
        if d < best_d:
            best, best_d = design, d
    return best


def corrected(screening: pd.DataFrame, keys: list[str], evaluated: list[tuple[dict, dict]]) -> pd.DataFrame | None:
    """The screening scaled to the time domain where both were computed: each screened column
    (``aep_MWh`` and :data:`SCREENED_CONSTRAINTS`) times the median ratio time domain /
    screening over the evaluated designs the screening holds (a low-fidelity model with its
    bias corrected by the high-fidelity runs).

    Parameters
    ----------
    screening : pandas.DataFrame
        :func:`screen_designs`.
    keys : list of str
        The screened variables.
    evaluated : list of (dict, dict)
        ``(params, configuration row)`` of the trials evaluated so far.

    Returns
    -------
    pandas.DataFrame or None
        ``screening`` with the corrected columns; ``None`` when no evaluated design is screened.
    """
    index = {design_key({k: r[k] for k in keys}): i for i, r in screening.iterrows()}
    ratios: dict[str, list[float]] = {}
    for params, row in evaluated:
        i = index.get(design_key({k: params[k] for k in keys if k in params}))
        if i is None:
            continue
        for column in (SCREENED_OBJECTIVE_COLUMN, *SCREENED_CONSTRAINTS):
            fd, td = float(screening.at[i, column]), _number(row.get(column))
            if math.isfinite(fd) and math.isfinite(td) and fd > 0 and td > 0:
                ratios.setdefault(column, []).append(td / fd)
    if not ratios:
        return None
    out = screening.copy()
    for column, r in ratios.items():
        out[column] = out[column] * float(np.median(r))
    return out


def _number(value) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan
