"""Design sea states on the site's IFORM contour and their records (the contour route of the extreme loads).

:func:`contour_points` gives the design sea states on the contour of the design return
period (memoised per process: the trials of an optimisation share their site's fit);
:func:`contour_records` the records of every configuration at them
(:mod:`moorfat.studies.loads` runs and reduces them).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["contour_points", "contour_records"]


#: Contours of this process by what they are a function of (:func:`_contour_key`): the trials of an
#: optimisation (one study each, one site) fit the site's joint model once. At most a few entries.
_CONTOURS: dict[str, tuple] = {}


def _contour_key(table, opts: dict, tp_method: str, spectrum: str, gamma) -> str:
    import hashlib

    h = hashlib.sha256()
    for a in (table.heights, table.periods, table.probability):
        h.update(np.ascontiguousarray(a, dtype=float).tobytes())
    h.update(repr((table.period_type, table.height_type, float(opts["design_return_period"]),
                   float(opts["storm_duration"]), int(opts["contour_points"]), tp_method, spectrum,
                   None if gamma is None else float(gamma))).encode())
    return h.hexdigest()


def contour_points(table, opts: dict, *, tp_method: str, spectrum: str, gamma) -> pd.DataFrame:
    """Design sea states on the IFORM contour of the design return period (one per point).

    A pure function of the table's bins and probabilities and of the options: memoised in
    this process (the same numbers; the joint model's fit is seconds).

    Returns
    -------
    pandas.DataFrame
        ``point``, ``hs`` [m], ``period`` [s] (the table's period type), ``tp`` [s].
    """
    import copy

    key = _contour_key(table, opts, tp_method, spectrum, gamma)
    if key not in _CONTOURS:
        if len(_CONTOURS) >= 4:
            _CONTOURS.pop(next(iter(_CONTOURS)))
        _CONTOURS[key] = _contour_points(table, opts, tp_method=tp_method, spectrum=spectrum, gamma=gamma)
    pts, contour = _CONTOURS[key]
    return pts.copy(), copy.deepcopy(contour)


def _contour_points(table, opts: dict, *, tp_method: str, spectrum: str, gamma):
    from ..extremes.long_term import contour_design_points, fit_joint_model, iform_contour
    from ..waves.spectra import SeaState

    model = fit_joint_model(table)
    contour = iform_contour(model, return_period=float(opts["design_return_period"]),
                            state_duration=float(opts["storm_duration"]))
    pts = contour_design_points(contour, n_points=int(opts["contour_points"]))
    tps = []
    for _, p in pts.iterrows():
        if table.period_type == "te":
            tps.append(SeaState.from_te(hs=p["hs"], te=p["period"], spectrum=spectrum, tp_method=tp_method,
                                        gamma=gamma).tp)
        elif table.period_type == "tp":
            tps.append(float(p["period"]))
        else:
            from ..waves.spectra import peak_period

            name = "t02" if table.period_type == "tz" else "t01"
            tps.append(peak_period(kind=spectrum, hm0=float(p["hs"]), gamma=gamma, **{name: float(p["period"])}))
    pts = pts.copy()
    pts["tp"] = tps
    return pts, contour


def contour_records(configs: list, points: pd.DataFrame, tides: list, seeds) -> tuple[list, pd.DataFrame]:
    """Records of every configuration x design point x weighted tide case x seed.

    Parameters
    ----------
    configs : list of (int, RecordSpec)
        Each configuration's index and base spec (at the mean level).
    points : pandas.DataFrame
        :func:`contour_points`.
    tides : list of TideCase or (level [m], fraction [-])
        The tide cases; the records are each configuration's spec at each weighted case's
        level (:meth:`moorfat.sim.record.RecordSpec.at_level`).
    seeds : sequence of int
    """
    from dataclasses import replace

    from ..model.tide import check_tide_cases

    cases = check_tide_cases(tides)
    records, rows = [], []
    for c, rs in configs:
        for _, p in points.iterrows():
            base = rs.with_waves(hs=float(p["hs"]), tp=float(p["tp"])).with_assessment(extremes=True)
            for k, case in enumerate(cases):
                if case.fraction == 0:
                    continue
                at_level = base.at_level(case.level, pretension=case.pretension)
                for seed in seeds:
                    label = f"c{c:03d}-contour{int(p['point'])}-tide{k}-seed{seed}"
                    records.append(replace(at_level, seed=int(seed), label=label))
                    rows.append({"configuration": c, "point": int(p["point"]), "tide": k, "seed": int(seed),
                                 "hm0": float(p["hs"]), "period": float(p["period"]), "tp": float(p["tp"]),
                                 "probability": 0.0, "tide_fraction": float(case.fraction)})
    return records, pd.DataFrame(rows)
