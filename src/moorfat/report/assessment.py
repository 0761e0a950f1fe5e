"""The report's account of the extremes verdict: assessable cells, methods, reasons, remedies."""

from __future__ import annotations

from typing import Any

from .tables import column, table_of

__all__ = ["cell_assessment"]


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
