"""Extremes that hold for snatch loads: peak populations, competing risks, seed maxima, POT, verdict.

Independent references: literal Monte-Carlo storms of a known mixture (Weibull wave peaks,
Poisson snatch events of a known peak law); draws of a known generalised Pareto law and
its asymptotic standard errors (Coles 2001, section 4.3) and scipy's own GPD fit; the
exact storm maximum of exponential peaks; a brute-force cycle maximum; hand-labelled
event tables; and a simulated end-stop record (its labelled peaks against the
integrator's own event peaks and stop and slack counts).
"""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest
from scipy import stats

from moorfat.constants import SECONDS_PER_YEAR
from moorfat.errors import InputError
from moorfat.extremes.distributions import GPDFit, StormMaximum, WeibullFit, fit_gpd
from moorfat.extremes import PeakSample, gumbel_seed_maxima, pool_peaks, short_term_extremes, upcrossing_peak_indices, \
    upcrossing_peaks
from moorfat.extremes.verdict import CellEstimates, assess_cell, cell_estimates
from moorfat.extremes.long_term import long_term_return_tension
from moorfat.extremes.snatch import (EVENT_WINDOW, CompetingRiskStorm, PopulationSample, competing_risk_storm,
                                     label_peaks, pool_populations, pot_extremes, seed_maxima_interval, seeds_needed)

# ----------------------------------------------------------------------------- a known mixture
LEVEL = 1.0e6      # mean tension [N]
K_ORD, B_ORD, RATE_ORD = 2.0, 2.0e5, 0.1      # ordinary peaks: LEVEL + Weibull(k, b), per second
K_EV, B_EV, SHIFT_EV, RATE_EV = 1.3, 1.5e6, 3.0e5, 0.01  # events: LEVEL + SHIFT + Weibull(k, b), per second
STORM = 10800.0


def _event_draws(rng, n):
    return LEVEL + SHIFT_EV + B_EV * rng.weibull(K_EV, n)


def mixture_record(rng, duration: float) -> PopulationSample:
    """One record of the known mixture, labelled from its event table.

    Ordinary peaks at uniform times; events at Poisson times, each with one snatch peak
    0.1 s after its start; the event table's peak is the largest peak from the start to 2 s
    after the end, as the integrator records it.
    """
    n = int(RATE_ORD * duration)
    t, v = np.sort(rng.uniform(0, duration, n)), LEVEL + B_ORD * rng.weibull(K_ORD, n)
    ne = rng.poisson(RATE_EV * duration)
    ts = np.sort(rng.uniform(0, duration - 5, ne))
    te = ts + rng.uniform(0.2, 1.0, ne)
    tp, vp = np.concatenate([t, ts + 0.1]), np.concatenate([v, _event_draws(rng, ne)])
    order = np.argsort(tp, kind="stable")
    tp, vp = tp[order], vp[order]
    peak = np.array([vp[(tp >= a) & (tp <= b + 2.0)].max() for a, b in zip(ts, te)])
    kind = np.where(rng.random(ne) < 0.5, "upper_stop", "slack")
    return label_peaks(tp, vp, level=LEVEL, duration=duration, event_kind=kind, event_start=ts, event_end=te,
                       event_peak_tension=peak)


def monte_carlo_storm_maxima(rng, *, n_ordinary: int, n_events_mean: float, event_draw, n_storms: int = 20000,
                             ordinary_draw=None) -> np.ndarray:
    """Largest peak of each of ``n_storms`` literal storms: every peak drawn, the maximum taken."""
    ordinary_draw = ordinary_draw or (lambda r, shape: LEVEL + B_ORD * r.weibull(K_ORD, shape))
    out = np.empty(n_storms)
    for i in range(0, n_storms, 1000):
        m = ordinary_draw(rng, (1000, n_ordinary)).max(axis=1)
        counts = rng.poisson(n_events_mean, 1000)
        me = np.array([event_draw(rng, k).max() if k else -np.inf for k in counts])
        out[i:i + 1000] = np.maximum(m, me)
    return out


# ----------------------------------------------------------------------------- peak times
def test_upcrossing_peak_indices_are_the_cycle_maxima():
    """Against a brute-force loop over the cycles (first sample of a tied maximum)."""
    rng = np.random.default_rng(7)
    x = np.round(rng.normal(size=3000).cumsum() % 7.0, 1)  # many ties and plateaus
    level = float(x.mean())
    idx = upcrossing_peak_indices(x, level=level)
    assert np.array_equal(x[idx], upcrossing_peaks(x, level=level))
    above = x > level
    ups = [i for i in range(1, x.size) if above[i] and not above[i - 1]]
    downs = [i for i in range(1, x.size) if above[i - 1] and not above[i]]
    bounds = ups + ([downs[-1]] if downs and downs[-1] > ups[-1] else [])
    expected = [a + int(np.argmax(x[a:b])) for a, b in zip(bounds[:-1], bounds[1:])]
    assert idx.tolist() == expected
    assert upcrossing_peak_indices(np.ones(5), level=1.0).size == 0


# ----------------------------------------------------------------------------- labels
def test_labels_of_a_hand_made_event_table():
    times = [3.5, 9.9, 10.0, 10.5, 13.0, 13.01, 20.0, 22.0, 26.0, 27.5, 40.0]
    values = [LEVEL + 1e5 * (i + 1) for i in range(len(times))]
    kind = ["upper_stop", "upper_stop", "slack", "lower_stop"]
    start, end = [2.0, 10.0, 20.0, 21.0], [3.0, 11.0, 25.0, 21.5]
    peak = [9e6, 8e6, 7e6, 6e6]
    s = label_peaks(times, values, level=LEVEL, duration=100.0, event_kind=kind, event_start=start, event_end=end,
                    event_peak_tension=peak, start=5.0)
    # the event at 2-3 s starts before the record (start=5): the peak at 3.5 s is ordinary;
    # 10-11 s stop: 10.0 to 13.0 s inclusive; 22 s is in the slack window and in the later
    # lower stop's: the later start wins; 26 s slack (20-25 s + 2 s); 27.5 s after it
    assert s.population.tolist() == [0, 0, 1, 1, 1, 0, 2, 1, 2, 0, 0]
    assert s.counts == {"ordinary": 5, "stop": 4, "slack": 2}
    assert s.event_counts == {"stop": 2, "slack": 1}
    assert s.event_rate == pytest.approx(3 / 100.0)
    assert s.event_peaks.tolist() == [8e6, 7e6, 6e6]
    assert s.largest_peak == 8e6 and s.record_maxima.tolist() == [8e6]
    same = label_peaks(times, values, level=LEVEL, duration=100.0, event_kind=[1, 1, 2, -1], event_start=start,
                       event_end=end, event_peak_tension=peak, start=5.0)
    assert np.array_equal(same.population, s.population)
    assert EVENT_WINDOW == 2.0
    narrow = label_peaks(times, values, level=LEVEL, duration=100.0, event_kind=kind, event_start=start,
                         event_end=end, event_peak_tension=peak, start=5.0, window=0.0)
    assert narrow.population.tolist() == [0, 0, 1, 1, 0, 0, 2, 2, 0, 0, 0]
    with pytest.raises(InputError, match="allowed: upper_stop"):
        label_peaks(times, values, level=LEVEL, duration=100.0, event_kind=["wall", *kind[1:]], event_start=start,
                    event_end=end, event_peak_tension=peak)
    with pytest.raises(InputError):
        label_peaks(times, values, level=LEVEL, duration=100.0, event_kind=kind, event_start=start,
                    event_end=[1.0, 11.0, 25.0, 21.5], event_peak_tension=peak)  # ends before it starts
    with pytest.raises(InputError):
        label_peaks(times[::-1], values, level=LEVEL, duration=100.0, event_kind=kind, event_start=start,
                    event_end=end, event_peak_tension=peak)


def test_json_round_trip_and_pooling_of_seeds():
    rng = np.random.default_rng(3)
    recs = [mixture_record(rng, 1800.0) for _ in range(3)]
    s = recs[0]
    back = PopulationSample.from_dict(json.loads(json.dumps(s.to_dict(), allow_nan=False)))
    for name in ("excess", "population", "event_excess", "event_population", "record_maxima", "record_durations"):
        assert np.array_equal(getattr(back, name), getattr(s, name)), name
    assert (back.level, back.duration, back.window) == (s.level, s.duration, s.window) and math.isnan(back.std)
    pooled = pool_populations(recs)
    assert pooled.counts == {k: sum(r.counts[k] for r in recs) for k in s.counts}
    assert pooled.event_counts == {k: sum(r.event_counts[k] for r in recs) for k in s.event_counts}
    assert pooled.duration == 5400.0 and pooled.n_records == 3
    assert pooled.event_rate == pytest.approx(sum(r.event_peaks.size for r in recs) / 5400.0, rel=1e-15)
    ref = pool_peaks([r.all_peaks() for r in recs])
    assert np.array_equal(pooled.peaks, ref.peaks) and pooled.level == ref.level
    assert np.array_equal(pooled.event_peaks, np.concatenate([r.event_peaks for r in recs]))
    assert pooled.largest_peak == max(r.largest_peak for r in recs)
    assert np.array_equal(pool_populations([s]).population, s.population)
    with pytest.raises(InputError):
        pool_populations([s, PopulationSample(s.excess, s.population, s.level, s.std, s.duration, window=1.0)])


# ----------------------------------------------------------------------------- GPD
@pytest.mark.parametrize("xi", [-0.2, 0.0, 0.25])
def test_gpd_fit_recovers_known_parameters(xi):
    """Draws of a known GPD: the MLE within 4 asymptotic standard errors (Coles 2001, 4.3:
    var xi = (1 + xi)^2 / n, var sigma = 2 sigma^2 (1 + xi) / n), and at least scipy's likelihood."""
    n, sigma, u = 4000, 1.5e5, 1.0e6
    y = stats.genpareto.rvs(xi, scale=sigma, size=n, random_state=np.random.default_rng(11))
    g = fit_gpd(np.concatenate([u + y, np.full(50, u - 1.0)]), threshold=u)  # values below u are left out
    assert g.n_exceedances == n and g.threshold == u
    assert abs(g.shape - xi) < 4 * (1 + xi) / math.sqrt(n)
    assert abs(g.scale / sigma - 1) < 4 * math.sqrt(2 * (1 + xi) / n)
    c, _, s = stats.genpareto.fit(y, floc=0)
    mine = stats.genpareto.logpdf(y, g.shape, scale=g.scale).sum()
    assert mine >= stats.genpareto.logpdf(y, c, scale=s).sum() - 1e-6
    x = u + np.array([0.0, 1e4, 2e5, 1e6])
    assert np.allclose(g.sf(x), stats.genpareto.sf(x - u, g.shape, scale=g.scale), rtol=1e-10, atol=1e-300)
    p = np.array([0.5, 1e-2, 1e-5])
    assert np.allclose(g.isf(p), u + stats.genpareto.isf(p, g.shape, scale=g.scale), rtol=1e-10)
    with pytest.raises(InputError, match="exceedances"):
        fit_gpd(u + y[:10], threshold=u)


# ----------------------------------------------------------------------------- competing risks
def test_composed_storm_maximum_is_the_monte_carlo_of_its_populations():
    """With the true parts (Weibull ordinary peaks; events all above u with an exact GPD
    above u, so G is exact everywhere) the composed CDF is that of literal storms."""
    rng = np.random.default_rng(21)
    n_ord, n_ev, u, xi, sigma = 500, 20.0, 1.2e6, 0.1, 6e5
    weibull = WeibullFit(K_ORD, B_ORD, LEVEL, 2, "mle", 1000)
    event_values = u + stats.genpareto.rvs(xi, scale=sigma, size=500, random_state=rng)
    storm = CompetingRiskStorm(StormMaximum(weibull, n_ord, STORM), event_values, GPDFit(xi, sigma, u, 500),
                               n_ev / STORM, STORM)
    mc = monte_carlo_storm_maxima(rng, n_ordinary=n_ord, n_events_mean=n_ev, n_storms=20000,
                                  event_draw=lambda r, k: u + stats.genpareto.rvs(xi, scale=sigma, size=k,
                                                                                  random_state=r))
    q = np.array([0.05, 0.2, 0.37, 0.5, 0.9, 0.99])
    x = storm.quantile(q, form="exact")
    assert np.all(np.diff(x) > 0)
    assert np.allclose(storm.cdf(x, form="exact"), q, rtol=1e-9)
    observed = np.array([np.mean(mc <= xi_) for xi_ in x])
    assert np.all(np.abs(observed - q) < 4 * np.sqrt(q * (1 - q) / mc.size)), (observed, q)
    # each part alone is not the answer: both populations matter at the MPM
    alone = StormMaximum(weibull, n_ord, STORM).quantile(0.37, form="exact")
    assert np.mean(mc <= alone) < 0.2 and np.mean(mc <= storm.quantile(0.37, form="exact")) > 0.34


def test_competing_risks_from_labelled_seeds_give_the_storm_mpm():
    """Ten 3-hour records of the known mixture, labelled and pooled: the competing-risk MPM
    and q90 against literal Monte-Carlo storms of the mixture (the estimator's spread
    over repeated draws is 3 % on the MPM, 7 % on q90: bounds of 3 spreads); one Weibull
    through all peaks, today's route, misses by far."""
    rng = np.random.default_rng(5)
    sample = pool_populations([mixture_record(rng, STORM) for _ in range(10)])
    storm = competing_risk_storm(sample, storm_duration=STORM)
    assert storm.event_tail is not None and not storm.capped and storm.notes == ()
    assert storm.ordinary.weibull.n_samples == sample.counts["ordinary"]
    truth = np.quantile(monte_carlo_storm_maxima(rng, n_ordinary=int(RATE_ORD * STORM), n_events_mean=RATE_EV * STORM,
                                                 event_draw=_event_draws, n_storms=20000), [0.37, 0.9])
    mpm, q90 = storm.quantile([0.37, 0.9])
    assert abs(mpm / truth[0] - 1) < 0.10 and abs(q90 / truth[1] - 1) < 0.21
    one_weibull = short_term_extremes(sample.all_peaks(), storm_duration=STORM).mpm
    assert abs(one_weibull / truth[0] - 1) > 0.3


def test_without_events_the_composition_is_the_existing_weibull_route():
    rng = np.random.default_rng(9)
    n = 3000
    peaks = LEVEL + 50.0 + B_ORD * rng.weibull(K_ORD, n)
    s = label_peaks(np.sort(rng.uniform(0, 30000.0, n)), peaks, level=LEVEL, duration=30000.0, event_kind=[],
                    event_start=[], event_end=[], event_peak_tension=[])
    assert s.counts == {"ordinary": n, "stop": 0, "slack": 0} and s.event_rate == 0.0
    storm = competing_risk_storm(s)
    ext = short_term_extremes(s.all_peaks())
    assert float(storm.quantile(0.37)) == pytest.approx(ext.mpm, rel=1e-12)
    assert float(storm.quantile(0.9)) == pytest.approx(ext.q90, rel=1e-12)
    assert float(storm.quantile(0.37, form="exact")) == pytest.approx(ext.mpm_exact, rel=1e-12)


def test_few_events_are_empirical_and_capped_beyond_the_records():
    rng = np.random.default_rng(4)
    s = pool_populations([mixture_record(rng, 200.0) for _ in range(3)])  # 5 events, 600 s
    assert s.event_peaks.size == 5  # 2 above their median: too few for the exponential tail as well
    storm = competing_risk_storm(s, storm_duration=STORM)
    assert storm.event_tail is None and storm.capped and "too few for a GPD tail" in storm.notes[0]
    assert float(storm.quantile(0.99)) <= max(s.event_peaks.max(), float(storm.ordinary.quantile(0.99)))
    assert not storm.over(600.0).capped  # a storm no longer than the records is inside the data


def test_events_too_few_for_a_gpd_get_an_exponential_tail_above_their_median():
    rng = np.random.default_rng(4)
    s = pool_populations([mixture_record(rng, 600.0) for _ in range(3)])  # 20 events, 1800 s
    storm = competing_risk_storm(s, storm_duration=STORM)
    tail, ev = storm.event_tail, np.sort(s.event_peaks)
    assert not storm.capped and tail.shape == 0.0 and "exponential above" in storm.notes[0]
    assert tail.threshold == pytest.approx(np.median(ev)) and tail.n_exceedances == np.count_nonzero(ev > np.median(ev))
    assert tail.scale == pytest.approx(np.mean(ev[ev > tail.threshold] - tail.threshold), rel=1e-12)


def test_long_term_return_tension_takes_a_competing_risk_cell():
    """One cell occupied all year: the N-year value is the storm maximum's exp(-1) quantile over N years."""
    rng = np.random.default_rng(5)
    storm = competing_risk_storm(pool_populations([mixture_record(rng, 3600.0) for _ in range(3)]))
    rt = long_term_return_tension([storm], exposure=[SECONDS_PER_YEAR], return_periods=[1.0, 10.0])
    for n_years, t_n in zip(rt["return_period_years"], rt["tension_N"]):
        ref = storm.over(n_years * SECONDS_PER_YEAR).quantile(math.exp(-1.0), form="exact")
        assert t_n == pytest.approx(float(ref), rel=1e-8)


# ----------------------------------------------------------------------------- seed maxima
def test_seed_maxima_interval_narrows_as_one_over_sqrt_seeds():
    """Gumbel seed maxima: the bootstrap reuses gumbel_seed_maxima, and the seeds that
    seeds_needed asks for give the stated width (mean over 20 draws each)."""
    rng = np.random.default_rng(1)
    mu, beta = 5.0e6, 3.0e5
    x = mu + beta * rng.gumbel(size=12)
    fit, ci = seed_maxima_interval(x, record_duration=STORM, n_resamples=200, seed=3)
    assert fit.mpm == gumbel_seed_maxima(x, record_duration=STORM).mpm and ci.mpm_low < fit.mpm < ci.mpm_high
    assert ci.q90_low < ci.q90_high and ci.n_failed == 0

    def mean_width(n):
        w = []
        for r in range(20):
            f, b = seed_maxima_interval(mu + beta * rng.gumbel(size=n), record_duration=STORM, n_resamples=200,
                                        seed=r)
            w.append((b.mpm_high - b.mpm_low) / f.mpm)
        return float(np.mean(w))

    w10 = mean_width(10)
    # an interval of that mean width from 10 seeds, asked for half of it
    at_10 = replace(ci, mpm_low=fit.mpm * (1 - w10 / 2), mpm_high=fit.mpm * (1 + w10 / 2))
    need = seeds_needed(at_10, mpm=fit.mpm, n_seeds=10, max_relative_width=w10 / 2)
    assert not need.sufficient and need.seeds_needed == 40
    assert mean_width(need.seeds_needed) == pytest.approx(w10 / 2, rel=0.2)
    ok = seeds_needed(ci, mpm=fit.mpm, n_seeds=12, max_relative_width=1.0)
    assert ok.sufficient and ok.seeds_needed == 10
    assert not seeds_needed(ci, mpm=fit.mpm, n_seeds=5, max_relative_width=1.0).sufficient  # under 10 seeds


# ----------------------------------------------------------------------------- POT
def test_pot_gives_the_exact_storm_maximum_of_exponential_peaks():
    """Exponential peaks are GPD (xi = 0) above any threshold: the storm maximum of N of
    them has the exact quantile u0 - sigma ln(1 - q^(1/N)); within 4 standard errors of
    the extrapolated level (delta method at xi = 0 with Coles' (2001, 4.3) covariance:
    var xi = 1/m, var sigma = 2 sigma^2/m, cov = -sigma/m, m exceedances); the threshold
    is stable."""
    rng = np.random.default_rng(2)
    duration, rate, sigma = 200000.0, 0.1, 2.0e5
    peaks = LEVEL + sigma * rng.exponential(size=int(rate * duration))
    pot = pot_extremes(peaks, duration=duration, storm_duration=STORM)
    n, m = rate * STORM, pot.gpd.n_exceedances
    for q, got in ((0.37, pot.mpm), (0.9, pot.q90)):
        lp = math.log(-math.log(q) / (0.1 * n))  # ln of the conditional exceedance probability
        d_sigma, d_xi = -lp, sigma * lp**2 / 2  # derivatives of the level sigma/xi (p^-xi - 1) at xi = 0
        se = math.sqrt((d_sigma**2 * 2 * sigma**2 + d_xi**2 - 2 * d_sigma * d_xi * sigma) / m)
        assert abs(got - (LEVEL - sigma * math.log(1 - q ** (1 / n)))) < 4 * se
    assert pot.return_level == pytest.approx(float(pot.gpd.isf(1.0 / (pot.exceedance_rate * STORM))), rel=1e-12)
    assert abs(pot.gpd.shape) < 0.05 and pot.stable and len(pot.stability) == 4
    assert pot.exceedance_rate == pytest.approx(0.1 * rate, rel=0.01)
    json.dumps(pot.to_dict(), allow_nan=False)


# ----------------------------------------------------------------------------- verdict
def _competing(rng, n_records=3, duration=3600.0):
    return pool_populations([mixture_record(rng, duration) for _ in range(n_records)])


def test_an_estimate_past_twice_the_largest_peak_is_refused_with_its_reason():
    rng = np.random.default_rng(8)
    est = cell_estimates(_competing(rng), storm_duration=STORM)
    mpm = float(est.competing_risk.quantile(0.37))
    runaway = CellEstimates(mpm / 2.5, est.n_seeds, est.record_duration, STORM, est.event_rate,
                            competing_risk=est.competing_risk)
    v = assess_cell(runaway)
    assert not v.assessable and v.method == "competing_risk" and math.isnan(v.mpm)
    assert "2.5 x the largest simulated peak" in v.reason and "10 or more seeds of 10800 s" in v.remedy
    json.dumps(v.to_dict(), allow_nan=False)
    fine = assess_cell(CellEstimates(mpm / 1.5, est.n_seeds, est.record_duration, STORM, est.event_rate,
                                     competing_risk=est.competing_risk))
    assert fine.assessable and fine.mpm == pytest.approx(mpm, rel=1e-12) and fine.reason is None


def test_seed_maxima_govern_ten_storm_length_seeds():
    rng = np.random.default_rng(6)
    sample = _competing(rng, n_records=10, duration=STORM)
    est = cell_estimates(sample, storm_duration=STORM)
    assert set(est.values()) == {"seed_maxima", "competing_risk", "pot"} and not est.errors
    v = assess_cell(est)
    assert v.assessable and v.method == "seed_maxima" and v.mpm == est.seed_maxima.mpm
    assert v.largest_peak == sample.largest_peak
    # a stated width the ten seeds miss: refused, with the seeds that would meet it
    tight = assess_cell(est, max_relative_width=0.01)
    width = (est.seed_interval.mpm_high - est.seed_interval.mpm_low) / est.seed_maxima.mpm
    assert not tight.assessable and f"run {math.ceil(10 * (width / 0.01) ** 2)} seeds" in tight.remedy
    # fewer seeds than asked for: the competing risks govern
    assert assess_cell(est, min_seeds=11).method == "competing_risk"
    # a governing runaway is refused even when another method is fine; a beside one is a note
    assert not assess_cell(est, max_ratio=0.5 * v.mpm / v.largest_peak).assessable
    shaky = CellEstimates(est.largest_peak, 10, STORM, STORM, est.event_rate, est.seed_maxima, est.seed_interval,
                          est.competing_risk, est.pot, {"pot": "InputError: no tail"})
    assert assess_cell(shaky).assessable and "pot: InputError: no tail" in assess_cell(shaky).notes


def test_failed_or_capped_estimates_make_a_cell_not_assessable():
    rng = np.random.default_rng(4)
    failed = CellEstimates(5e6, 3, 1800.0, STORM, 0.01, errors={"competing_risk": "InputError: too few peaks"})
    v = assess_cell(failed)
    assert not v.assessable and "too few peaks" in v.reason and "seeds" in v.remedy
    capped = cell_estimates(_competing(rng, n_records=3, duration=200.0), storm_duration=STORM)
    v = assess_cell(capped)
    assert not v.assessable and "too few to fit their tail" in v.reason
    assert "simulate at least 10800 s in the cell (54 seeds of 200 s)" in v.remedy
    with pytest.raises(InputError):
        assess_cell(CellEstimates(math.nan, 3, 1800.0, STORM))


# ----------------------------------------------------------------------------- a simulated record
@pytest.mark.slow
def test_labels_of_a_simulated_end_stop_record():
    """cylinder-endstops.toml, 600 s: every labelled peak lies at or below the integrator's
    peak of its event (the 2 s window is the integrator's), the largest peak survives the
    relabelling, and the events are the summary's stop hits and slack episodes."""
    from moorfat.inputs import config as config
    from moorfat.fatigue import counting as counting
    from moorfat.datafiles import examples_folder

    cfg = config.load(examples_folder() / "cylinder-endstops.toml", ["simulation.duration=600"])
    ds = config.run(cfg)
    summary = json.loads(ds.attrs["summary"])
    start = float(summary["summary_start_s"])
    t = ds["time"].values
    tension = ds["tension_fairlead"].values[t >= start]
    history = counting.tension_history(ds, "tension_fairlead", start=start - float(t[0]))
    level = float(np.mean(tension))
    idx = upcrossing_peak_indices(history.value, level=level)
    ev = {k: ds[k].values for k in ("event_kind", "event_start", "event_end", "event_peak_tension")}
    s = label_peaks(history.time[idx], history.value[idx], level=level, duration=tension.size * float(np.median(
        np.diff(t))), start=start, record_maximum=summary["max_tension_N"], **ev)
    assert s.event_counts == {"stop": summary["end_stop_hits_upper"] + summary["end_stop_hits_lower"],
                              "slack": summary["slack_events"]}
    assert s.counts["stop"] > 5 and s.counts["slack"] > 0 and s.counts["ordinary"] > 10
    times, values = history.time[idx], history.value[idx]
    for tk, vk, lab in zip(times, values, s.population):
        inside = np.flatnonzero((ev["event_start"] <= tk) & (tk <= ev["event_end"] + EVENT_WINDOW))
        assert (lab != 0) == (inside.size > 0)
        if inside.size:
            owner = inside[np.argmax(ev["event_start"][inside])]
            assert vk <= ev["event_peak_tension"][owner] * (1 + 1e-12)
    assert max(s.ordinary().peaks.max(), s.event_peaks.max()) >= values.max()
    assert s.largest_peak == summary["max_tension_N"]
