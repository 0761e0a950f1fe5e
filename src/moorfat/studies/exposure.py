"""The exposure table: how long a year each record's cell lasts, computed once per study.

A record stands for its cell (sea state x tide case) of the site: the sea state's
occurrence ``p_ss`` and the tide case's fraction of time ``p_tide`` (a reference case at
the mean level has fraction 0: simulated and reported, not weighted). Every per-year
number of a study weights its records by this one table::

    E = exposure_table(ds)                 # ds: moorfat.studies.fold.fold_records
    E["seconds"]                           # (sea_state, tide) [s/year]

energy, damage, event counts, time fractions and the extremes' cells alike
(:mod:`.postprocess`, :mod:`.tradeoffs`, :mod:`.loads`). Every configuration of a study
lies over the same cells (one site, one selection, the same tide cases: checked), so the
table is one over (sea_state, tide) that every configuration shares. It holds the two factors and
their product, ``fraction = p_ss p_tide`` [-] and ``seconds = fraction x SECONDS_PER_YEAR``
[s/year]: each post-processor multiplies in the order its numbers always had (the annual
damage ``D fraction year / T``, the DEL's load moment and the seed spread factor by
factor), so the tables stay bit for bit what they were. Energies convert with
:data:`moorfat.constants.JOULES_PER_MWH`.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..constants import SECONDS_PER_YEAR

__all__ = ["exposure_table"]


def exposure_table(ds: xr.Dataset) -> xr.Dataset:
    """Seconds per year of every (sea_state, tide) cell of a study's fold, for all its configurations.

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`moorfat.studies.fold.fold_records` (``probability`` and ``tide_fraction``
        per record).

    Returns
    -------
    xarray.Dataset
        ``p_sea_state`` (sea_state) [-], ``p_tide`` (tide) [-], ``fraction`` =
        ``p_sea_state p_tide`` [-] and ``seconds`` = ``fraction SECONDS_PER_YEAR``
        [s/year] over (sea_state, tide); ``attrs["seconds_per_year"]``.

    Raises
    ------
    ValueError
        If the records of a cell do not share one probability and tide fraction (every
        configuration of a study lies over the same cells: a bug, not an input).
    """
    p = ds["probability"].values
    t = ds["tide_fraction"].values
    p_ss, p_tide = p[0, :, 0, 0], t[0, 0, :, 0]
    if not (np.array_equal(p, np.broadcast_to(p_ss[None, :, None, None], p.shape))
            and np.array_equal(t, np.broadcast_to(p_tide[None, None, :, None], t.shape))):
        raise ValueError("the configurations of a study weight their cells differently")
    p_sea_state = xr.DataArray(p_ss, dims="sea_state", coords={"sea_state": ds["sea_state"].values},
                               attrs={"units": "1", "long_name": "occurrence of the sea state"})
    p_tide = xr.DataArray(p_tide, dims="tide", coords={"tide": ds["tide"].values},
                          attrs={"units": "1", "long_name": "fraction of time at the tide case"})
    fraction = p_sea_state * p_tide
    out = xr.Dataset({
        "p_sea_state": p_sea_state, "p_tide": p_tide,
        "fraction": fraction.assign_attrs(units="1", long_name="fraction of the year in the cell"),
        "seconds": (fraction * SECONDS_PER_YEAR).assign_attrs(units="s/year", long_name="exposure of the cell"),
    })
    out.attrs["seconds_per_year"] = SECONDS_PER_YEAR
    return out
