"""The report's account of what a verdict rests on: the extremes verdict's cells (assessable,
methods, reasons, remedies) and the warnings of the study (failed records, coverage, clipped
cells, contacts on a rigid line, design life and DFF source)."""

from __future__ import annotations

from typing import Any

from .tables import as_number, column, table_of

__all__ = ["cell_assessment", "study_warnings"]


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
        (method -> cells), ``reasons`` (a context table, numbers as ``#``) and ``remedies``.
    """
    import pandas as pd

    from ..extremes.cells import reason_counts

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
            "remedies": remedies}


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
