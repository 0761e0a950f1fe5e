"""The report's account of what a verdict rests on: the extremes verdict's cells (assessable,
methods, reasons, remedies), the warnings of the study (failed records, coverage, clipped
cells, contacts on a rigid line, design life and DFF source) and whether the verdict's
contour and long-term return tensions agree, and if not why (:func:`contour_long_term`)."""

from __future__ import annotations

from typing import Any

from .tables import as_number, column, table_of

__all__ = ["AGREEMENT_FACTOR", "cell_assessment", "study_warnings", "contour_long_term", "long_term_refusals"]

#: The verdict's contour and long-term return tensions agree when within this factor of each other [-]
#: (moorfat's choice: the two routes answer different questions, see :func:`contour_long_term`).
AGREEMENT_FACTOR: float = 1.5


def cell_assessment(ext, config: str) -> dict[str, Any]:
    """The verdict's cells of ``extremes.csv``: how many are assessable, by which method, why the others are not.

    Parameters
    ----------
    ext : pandas.DataFrame
        ``extremes.csv`` (with the verdict's columns).
    config : str
        The configuration the report is about.

    Returns
    -------
    dict
        ``n_cells``, ``n_assessable``, ``n_config``, ``n_config_assessable``, ``methods``
        (method -> cells), ``reasons`` (a context table, numbers as ``#``), ``remedies``,
        ``n_unstable`` (cells refused by the stability check of the cells that govern,
        :mod:`moorfat.extremes.stability`) and its ``stability_factor`` [-].
    """
    import pandas as pd

    from ..extremes.cells import reason_counts
    from ..extremes.stability import STABILITY_FACTOR, is_stability_reason

    ok = ext["assessable"].astype(str).str.lower() == "true"
    mine = ext["configuration"].astype(str) == config
    methods = ext.loc[ok, "verdict_method"].astype(str).value_counts()
    rows = [{"reason": text, "cells": n} for text, n in reason_counts(
        [str(r) for r in ext.loc[~ok & ext["not_assessable_reason"].notna(), "not_assessable_reason"]])[:8]]
    remedies = [str(r) for r in ext.loc[~ok & mine, "remedy"].dropna().unique()[:3]]
    return {"n_cells": int(len(ext)), "n_assessable": int(ok.sum()), "n_config": int(mine.sum()),
            "n_config_assessable": int((ok & mine).sum()), "methods": {str(k): int(v) for k, v in methods.items()},
            "reasons": table_of([column("reason", "why not assessable (numbers as #)", kind="text"),
                                 column("cells", "cells", kind="int")], pd.DataFrame(rows))
            if rows else None,
            "remedies": remedies, "stability_factor": STABILITY_FACTOR,
            "n_unstable": int(ext.loc[~ok, "not_assessable_reason"].map(is_stability_reason).sum())}


def study_warnings(study: dict, design_life: float | None) -> list[str]:
    """The sentences the verdict carries about what the study cannot vouch for.

    Parameters
    ----------
    study : dict
        The study's ``study.json`` (``n_failed``, ``site.covered_probability``,
        ``n_clipped_cells``, ``n_rigid_contact_records``, ``dff_source``, ...).
    design_life : float or None
        The design life [years] (None: not given).

    Returns
    -------
    list of str
        One sentence per warning, in the report's order.
    """
    warnings: list[str] = []
    if int(study.get("n_failed") or 0):
        warnings.append(f"{study['n_failed']} record(s) failed: the results are incomplete (rerun the study to "
                        "compute only those).")
    site = study.get("site") or {}
    cov = as_number(site.get("covered_probability"))
    if cov is not None and cov < 1.0 - 1e-9:
        warnings.append(f"The simulated sea states cover {cov * 100:.2f} % of the time; the cells left out count "
                        "as no damage and no energy.")
    if int(study.get("n_clipped_cells") or 0):
        warnings.append(f"{study['n_clipped_cells']} cell(s) ({(as_number(study.get('clipped_probability')) or 0) * 100:.2f}"
                        " % of the time) had their peak period clipped by the Tp method.")
    if int(study.get("n_rigid_contact_records") or 0):
        warnings.append(f"{study['n_rigid_contact_records']} of {study.get('n_records', '–')} record(s) have end-stop "
                        "or slack contacts on a rigid (inextensible) line: their tension peaks are set by the contact "
                        "model alone (stop law and time step), not by a line; describe the tether "
                        "(device.tether_material) for peaks a line can have.")
    if design_life is None:
        warnings.append("No design life was given: the fatigue life is reported without a pass or fail.")
    if study.get("dff_source") in (None, ""):
        warnings.append("The source of the design fatigue factor was not given.")
    return warnings


def _span(values, scale: float = 1.0, unit: str = "", digits: int = 3) -> str:
    lo, hi = min(values) * scale, max(values) * scale
    a, b = f"{lo:.{digits}g}", f"{hi:.{digits}g}"
    return f"{a}{unit}" if a == b else f"{a}-{b}{unit}"


def contour_long_term(raw: dict) -> dict[str, Any] | None:
    """The verdict's design-period contour and long-term tensions side by side, and why they differ.

    The long-term value integrates the storm-maximum distributions of the simulated cells
    of the scatter table over a year of their exposure; the contour value is the largest
    MPM of the design storms on the IFORM contour, each simulated as the device meets it.
    They agree within :data:`AGREEMENT_FACTOR` when both describe one response; when the
    contour's storms are far beyond the table's cells and the device meets them with its
    operating controller (no survival mode), the contour's stop contacts set it.

    Parameters
    ----------
    raw : dict
        The study's files (:func:`moorfat.report.context.read_study`): ``study``,
        ``configurations``, ``return_tension``, ``extremes``.

    Returns
    -------
    dict or None
        ``long_term_N`` and ``contour_N`` (low, high over the configurations) [N],
        ``factor`` (low, high) [-], ``agree``, ``text`` (the sentence); None without both
        values for any configuration.
    """
    import numpy as np

    study, conf, ret, ext = raw.get("study") or {}, raw.get("configurations"), raw.get("return_tension"), \
        raw.get("extremes")
    rp = as_number((study.get("extremes") or {}).get("design_return_period"))
    if conf is None or rp is None:
        return None
    lt_col, ct_col = f"verdict_return_tension_{rp:g}y_N", f"verdict_contour_tension_{rp:g}y_N"
    if lt_col not in conf or ct_col not in conf:
        return None
    both = conf[[lt_col, ct_col]].apply(lambda c: c.map(as_number)).dropna()
    both = both[(both[lt_col] > 0) & (both[ct_col] > 0)]
    if both.empty:
        return None
    lt, ct = both[lt_col].to_numpy(float), both[ct_col].to_numpy(float)
    factor = ct / lt
    agree = bool(np.all((factor <= AGREEMENT_FACTOR) & (factor >= 1.0 / AGREEMENT_FACTOR)))
    text = (f"The {rp:g}-year tension of the verdict: {_span(ct, 1e-6, ' MN')} from the environmental contour, "
            f"{_span(lt, 1e-6, ' MN')} from the long-term distribution (contour / long term {_span(factor)}")
    if agree:
        text += f", within the factor {AGREEMENT_FACTOR:g} moorfat takes as agreement)."
        return {"long_term_N": (float(lt.min()), float(lt.max())), "contour_N": (float(ct.min()), float(ct.max())),
                "factor": (float(factor.min()), float(factor.max())), "agree": True, "text": text}
    text += f"; they do not agree within {AGREEMENT_FACTOR:g}). "
    pts = ret[ret["method"].astype(str) == "verdict_contour"] if ret is not None and "method" in ret else None
    if pts is not None and len(pts) and pts["hs"].notna().any():
        hs, tp = pts["hs"].dropna().astype(float), pts["tp"].dropna().astype(float)
        text += f"The contour's governing design storms (Hs {_span(hs, unit=' m')}, Tp {_span(tp, unit=' s')}"
        if "survival_tp_low_s" in pts and pts["survival_tp_low_s"].notna().any():
            text += (f"; IEC TS 62600-2's survival band for that Hs {_span(pts['survival_tp_low_s'].dropna(), unit=' s')}"
                     f" to {_span(pts['survival_tp_high_s'].dropna(), unit=' s')}")
        text += ")"
        if ext is not None and "hm0" in ext and "exposure_s" in ext:
            top = ext.loc[ext["exposure_s"].astype(float) > 0, "hm0"].astype(float)
            if len(top):
                text += f" lie beyond the largest simulated sea state of the table (Hm0 {top.max():.3g} m), "
        text += "whose cells alone the long-term distribution integrates"
        cov = as_number((study.get("site") or {}).get("covered_probability"))
        text += (f" (the study simulated the cells of {cov * 100:.3g} % of the time; the rest, the heaviest sea "
                 "states among them, is left out of it). " if cov is not None and cov < 1.0 - 1e-9 else ". ")
    device = study.get("base_device") or {}
    if device.get("survival_hm0") is None:
        text += ("The device has no survival mode: those storms are simulated in operation "
                 f"(control: {device.get('control') or 'none'}) with the stops and line as in production: the "
                 "contour's value is the operating device's in a design storm, its stop contacts and slack snatch "
                 "included. What would settle it: a survival setting above an operating "
                 "limit (device.survival_hm0, with survival_setting and survival_damping), so that the contour's "
                 "storms and the cells above the limit are simulated as the device meets them.")
    else:
        text += (f"The contour's storms above the operating limit (Hm0 {float(device['survival_hm0']):g} m) are "
                 "simulated in the survival setting; the difference is the contour's design storms against the "
                 "table's cells.")
    return {"long_term_N": (float(lt.min()), float(lt.max())), "contour_N": (float(ct.min()), float(ct.max())),
            "factor": (float(factor.min()), float(factor.max())), "agree": False, "text": text}


def long_term_refusals(raw: dict) -> list[str]:
    """Why the verdict's long-term return tension of a configuration is not assessable.

    :func:`moorfat.studies.loads.verdict_return_tensions` refuses a value of one year or
    more that lies below the largest peak simulated in a weighted cell
    (``not_assessable_reason`` of ``return_tension.csv``); the report says so per
    configuration instead of showing a number.

    Parameters
    ----------
    raw : dict
        The study's files (:func:`moorfat.report.context.read_study`): ``return_tension``.

    Returns
    -------
    list of str
        One sentence per configuration and return period refused (empty when none is).
    """
    ret = raw.get("return_tension")
    if ret is None or "not_assessable_reason" not in ret or "method" not in ret:
        return []
    rows = ret[(ret["method"].astype(str) == "verdict_long_term")
               & ret["not_assessable_reason"].fillna("").astype(str).str.len().gt(0)]
    return [f"Configuration {int(r['configuration'])}: the {float(r['return_period_years']):g}-year long-term "
            f"tension of the verdict is not assessable: {r['not_assessable_reason']}." for _, r in rows.iterrows()]
