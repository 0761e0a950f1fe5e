"""The verdict's long-term value held against its design storms' simulated peaks (issue 22).

A long-term N-year tension (N up to the contour's return period) more than twice the
largest peak simulated in the configuration's design storms (the IFORM contour's records)
is not assessable, with the reason, like the cell rule; and every cell of the extremes
table carries its records' largest peak, fitted or not, so that both checks against
simulated peaks see every cell.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from moorfat.extremes.verdict import MAX_PEAK_RATIO
from moorfat.studies.loads import held_against_design_storms


def _long_term(values: dict) -> pd.DataFrame:
    rows = [{"configuration": c, "return_period_years": n, "tension_N": t, "method": "verdict_long_term",
             "not_assessable_reason": ""} for (c, n), t in values.items()]
    return pd.DataFrame(rows)


def test_a_long_term_value_beyond_twice_the_design_storms_peaks_is_refused():
    storms = pd.DataFrame([
        {"configuration": 0, "return_period_years": 50.0, "method": "verdict_contour", "tension_N": 25e6,
         "largest_peak_N": 20e6},
        {"configuration": 1, "return_period_years": 50.0, "method": "verdict_contour", "tension_N": 22e6,
         "largest_peak_N": 17e6},
        {"configuration": 2, "return_period_years": 50.0, "method": "contour", "tension_N": 30e6,
         "largest_peak_N": 1e6},  # the Weibull route's row: not the design storms' evidence
    ])
    rt = _long_term({(0, 1.0): 30e6, (0, 50.0): 53e6, (0, 100.0): 60e6, (1, 50.0): 30e6, (2, 50.0): 40e6,
                     (3, 50.0): 90e6})
    out = held_against_design_storms(rt, storms)
    by = {(r.configuration, r.return_period_years): r for r in out.itertuples()}
    refused = by[(0, 50.0)]
    assert math.isnan(refused.tension_N)
    assert "2.65 x the largest peak simulated in the 50-year design storms, 20 MN" in refused.not_assessable_reason
    assert f"more than {MAX_PEAK_RATIO:g} x" in refused.not_assessable_reason
    assert "governing_seeds" in refused.not_assessable_reason
    assert by[(0, 1.0)].tension_N == 30e6  # 1.5 x: kept
    assert by[(0, 100.0)].tension_N == 60e6  # beyond the storms' return period: not judged by them
    assert by[(1, 50.0)].tension_N == 30e6  # 1.76 x: kept
    assert by[(2, 50.0)].tension_N == 40e6 and by[(3, 50.0)].tension_N == 90e6  # no design storms: kept
    assert rt.loc[1, "tension_N"] == 53e6  # the input is not changed
    # at the limit itself the value stands
    edge = held_against_design_storms(_long_term({(0, 50.0): MAX_PEAK_RATIO * 20e6}), storms)
    assert edge["tension_N"].iloc[0] == MAX_PEAK_RATIO * 20e6


def test_every_cell_carries_its_records_largest_peak_fitted_or_not():
    """A cell no Weibull fits (too few peaks above the tail threshold) still has its largest
    simulated peak in the extremes table: the records' maximum, not a fit's."""
    from moorfat.extremes.peaks import PeakSample
    from moorfat.studies.loads import EXTREMES_DEFAULTS, cell_extremes

    rng = np.random.default_rng(4)
    frame = pd.DataFrame({"configuration": [0, 0], "sea_state": [0, 1], "tide": [0, 0], "hm0": [1.0, 2.0],
                          "tp": [8.0, 9.0], "probability": [0.5, 0.5], "tide_fraction": [1.0, 1.0]})
    level, std = 1.0e6, 1.0e5
    many = level + std * np.sqrt(-2.0 * np.log(rng.uniform(size=300)))
    few = level + std * np.sqrt(-2.0 * np.log(rng.uniform(size=6)))
    peaks = [PeakSample(many - level, level=level, std=std, duration=1800.0, record_maxima=np.array([many.max()]),
                        record_durations=np.array([1800.0])),
             PeakSample(few - level, level=level, std=std, duration=1800.0, record_maxima=np.array([few.max()]),
                        record_durations=np.array([1800.0]))]
    opts = {**EXTREMES_DEFAULTS, "tail_quantile": 0.9}
    table, fits, _ = cell_extremes(frame, peaks, opts)
    cells = table.set_index("sea_state")
    assert (0, 1, 0) not in fits and math.isnan(cells.loc[1, "mpm_N"])
    assert cells.loc[1, "largest_peak_N"] == few.max()
    assert cells.loc[0, "largest_peak_N"] == many.max()
