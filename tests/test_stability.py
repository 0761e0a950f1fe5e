"""The split-sample stability check of a cell's competing-risk MPM (extremes/stability.py).

Known answers from synthetic cells drawn from known laws: a stable single population
(the Rayleigh peaks of a Gaussian response) passes; a two-population mixture whose
fitted Weibull shape falls to about 0.5 (wave peaks and unlabelled snatch-like peaks, the
demo's signature in issue 22) is flagged; and on the reduced demo (its golden tables,
held bit for bit by tests/test_golden.py) the cells behind configuration 7's swing are
refused with the reason and the remedy, so no verdict number rests on them.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from moorfat.extremes.snatch import PopulationSample, competing_risk_storm
from moorfat.extremes.stability import (MIN_DROP_PEAKS, STABILITY_FACTOR, refuse_unstable, split_halves,
                                        stability_check)

LEVEL, SIGMA = 1.0e6, 1.0e5
GOLDEN = Path(__file__).parent / "data" / "golden"


def _cell(x, *, labels=None, events=()):
    n = x.size
    ev = np.asarray(events, dtype=float)
    return PopulationSample(x, np.zeros(n, np.int8) if labels is None else labels, LEVEL, SIGMA, 8.0 * n, ev,
                            np.full(ev.size, 2, np.int8), np.array([LEVEL + max(x.max(), ev.max(initial=0))]),
                            np.array([8.0 * n]))


def _check(s):
    mpm = float(competing_risk_storm(s).quantile(0.37))
    return stability_check([s], mpm=mpm, level=LEVEL), competing_risk_storm(s)


def test_a_stable_rayleigh_cell_passes_in_at_least_95_percent_of_200_seeds():
    """100 Rayleigh peaks per cell (halves of 50, the smallest split): the check passes >= 95 %."""
    rng = np.random.default_rng(3)
    passed = [_check(_cell(SIGMA * rng.rayleigh(1.0, 100)))[0].stable for _ in range(200)]
    assert np.mean(passed) >= 0.95, np.mean(passed)


def test_a_heavy_two_population_mixture_is_flagged():
    """200 peaks, a fifth of them from a heavy second law: the fitted shape falls to about 0.5
    and the halves disagree by more than the factor in most cells."""
    rng = np.random.default_rng(5)
    shapes, flagged = [], []
    for _ in range(30):
        x = SIGMA * rng.rayleigh(1.0, 200)
        k = rng.binomial(200, 0.2)
        x[rng.choice(200, k, replace=False)] = SIGMA * (1 + 10 * rng.weibull(0.35, k))
        chk, crs = _check(_cell(x))
        shapes.append(crs.ordinary.weibull.shape)
        flagged.append(not chk.stable)
        if not chk.stable:
            assert chk.method == "split" and any(not (1 / STABILITY_FACTOR <= r <= STABILITY_FACTOR)
                                                 for r in chk.ratios)
    assert np.median(shapes) < 0.55
    assert np.mean(flagged) >= 0.6, np.mean(flagged)


def test_small_cells_are_refitted_without_their_largest_peak_or_refused():
    rng = np.random.default_rng(7)
    chk, _ = _check(_cell(SIGMA * rng.rayleigh(1.0, 60)))
    assert chk.method == "drop_largest" and chk.stable
    few = _cell(SIGMA * rng.rayleigh(1.0, MIN_DROP_PEAKS - 1))
    chk, _ = _check(few)
    assert chk.method == "too_few" and not chk.stable and "too few" in chk.reason()
    # 15 ordinary peaks beside 60 larger events: the events set the MPM (the ordinary share
    # is small), so the cell is refitted without its largest ordinary peak, not refused
    x = SIGMA * rng.rayleigh(1.0, 15)
    events = SIGMA * (3.0 + rng.rayleigh(1.0, 60))
    s = _cell(np.concatenate([x, events]), labels=np.r_[np.zeros(15, np.int8), np.full(60, 2, np.int8)],
              events=events)
    crs = competing_risk_storm(s)
    mpm = float(crs.quantile(0.37))
    share = float(crs.ordinary.logcdf(mpm)) / float(crs.logcdf(mpm))
    assert share < 0.5
    chk = stability_check([s], mpm=mpm, level=LEVEL, ordinary_share=share)
    assert chk.method == "drop_largest" and chk.stable
    assert stability_check([s], mpm=mpm, level=LEVEL).method == "too_few"  # were they to set it: refused


def test_split_halves_of_one_record_and_of_seeds():
    x = SIGMA * np.linspace(0.1, 3.0, 40)
    labels = np.zeros(40, np.int8)
    labels[[5, 30, 31]] = 2
    one = _cell(x, labels=labels, events=[2e5, 3e5, 4e5])
    a, b = split_halves([one])
    assert a.excess.size + b.excess.size == 40 and a.duration == b.duration == one.duration / 2
    assert (a.event_excess.size, b.event_excess.size) == (1, 2)  # in proportion to the labelled peaks
    a, b = split_halves([one, one, one])
    assert a.n_records == 1 and b.n_records == 2


def test_refusal_carries_reason_and_remedy():
    from moorfat.extremes.cells import assess_samples

    rng = np.random.default_rng(9)
    s = _cell(SIGMA * rng.rayleigh(1.0, 20))
    a = assess_samples([s])
    chk = stability_check([s], mpm=a.verdict.mpm, level=LEVEL)
    out = refuse_unstable(a, chk, storm_duration=10800.0)
    cols = out.columns()
    assert not out.assessable and out.storm is None and np.isnan(cols["verdict_mpm_N"])
    assert "too few to show" in cols["not_assessable_reason"] and "governing_seeds" in cols["remedy"]


def test_the_demo_swing_cannot_reach_the_verdict():
    """Configuration 7 of the reduced demo (its cell of sea state 3, 10 ordinary peaks, Weibull
    shape 0.55, MPM 2.05 MN against a largest peak of 1.09 MN) carried the 0.41 -> 1.89 ULS
    swing: the cell is refused as too small to show stable, and the configuration has no
    verdict ULS number."""
    e = pd.read_csv(GOLDEN / "demo" / "extremes.csv")
    cell = e[(e["configuration"] == 7) & (e["sea_state"] == 3)].iloc[0]
    assert not cell["assessable"] and "too few to show" in cell["not_assessable_reason"]
    assert "governing_seeds" in cell["remedy"]
    c = pd.read_csv(GOLDEN / "demo" / "configurations.csv").set_index("configuration")
    assert np.isnan(c.loc[7, "verdict_uls_utilisation"]) and np.isnan(c.loc[7, "verdict_return_tension_50y_N"])
    # the verdict ULS numbers left are those of configurations whose governing cells passed (0.33-0.41)
    assert c["verdict_uls_utilisation"].dropna().between(0.3, 0.45).all()


def test_governing_cells_are_checked_until_the_ones_that_govern_are_stable():
    """Two cells of one configuration: a stable Rayleigh cell of 300 peaks and a governing one
    of 20 peaks (too few to show stable). The check refuses the second, the long-term value is
    then taken over the first (its governing cell), which passes; the table and the
    assessments say so, with the reason and the remedy."""
    import xarray as xr

    from moorfat.constants import SECONDS_PER_YEAR
    from moorfat.studies.governing import check_governing_stability, long_term_governing, verdict_governing_keys
    from moorfat.studies.loads import EXTREMES_DEFAULTS, cell_extremes, verdict_return_tensions

    rng = np.random.default_rng(4)
    cells = [_cell(SIGMA * rng.rayleigh(1.0, 300)), _cell(3 * SIGMA * rng.rayleigh(1.0, 20))]
    frame = pd.DataFrame([{"configuration": 0, "sea_state": s, "tide": 0, "seed": 1, "hm0": 1.0 + s, "tp": 8.0,
                           "probability": 0.5, "tide_fraction": 1.0} for s in range(2)])
    exposure = xr.DataArray(np.full((2, 1), 0.5 * SECONDS_PER_YEAR), dims=("sea_state", "tide"),
                            coords={"sea_state": [0, 1], "tide": [0]})
    opts = dict(EXTREMES_DEFAULTS)
    inputs: dict = {}
    table, _, assessments = cell_extremes(frame, cells, opts, exposure=exposure, inputs=inputs)
    assert table["assessable"].all()
    returns_of = lambda t, a: verdict_return_tensions(t, a, opts)  # noqa: E731
    assert (0, 1, 0) in verdict_governing_keys(table, assessments, returns_of(table, assessments))
    checked: set = set()
    out, after, refused = check_governing_stability(
        table, assessments, inputs, opts, long_term_governing(returns_of(table, assessments), opts,
                                                              verdict_return_tensions), checked=checked)
    assert refused == [(0, 1, 0)] and checked == {(0, 0, 0), (0, 1, 0)}
    bad = out[out["sea_state"] == 1].iloc[0]
    assert not bad["assessable"] and "20 ordinary peaks, too few to show" in bad["not_assessable_reason"]
    assert "governing_seeds" in bad["remedy"] and after[(0, 1, 0)].storm is None
    assert out[out["sea_state"] == 0].iloc[0]["assessable"] and table["assessable"].all()  # the input untouched


def test_the_report_counts_the_cells_the_check_refused():
    from moorfat.extremes.stability import is_stability_reason
    from moorfat.report.assessment import cell_assessment

    reasons = ["24 ordinary peaks, too few to show the competing_risk MPM 1.075e+06 N stable (its check needs 30)",
               "the competing_risk MPM 2e+06 N is not stable: refitted on each half ...",
               "the competing_risk MPM 5e+06 N is 2.5 x the largest simulated peak 2e+06 N (more than 2 x)", ""]
    ext = pd.DataFrame({"configuration": [0, 0, 1, 1], "assessable": [False, False, False, True],
                        "verdict_method": "competing_risk", "not_assessable_reason": reasons,
                        "remedy": ["run 10 or more seeds"] * 3 + [""]})
    a = cell_assessment(ext, "0")
    assert a["n_unstable"] == 2 and a["stability_factor"] == STABILITY_FACTOR and a["n_assessable"] == 1
    assert [is_stability_reason(r) for r in reasons] == [True, True, False, False]
