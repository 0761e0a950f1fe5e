"""The extremes' fast paths against the plain forms they replace (issue 22: campaign 2's speed).

Each fast path must give the plain form's answer, computed here independently:

* the compiled Weibull likelihood profile (one loop per location) against its NumPy form
  (every location's Newton iteration in one array), to 1e-10;
* the competing-risk storm maximum's quantile (its bracket narrowed 64 points at a time)
  against a bisection of its ``logcdf`` to 1e-12, the method it replaced;
* the long-term return tension (every return period's bracket narrowed at once, the cells
  pruned by their bounds) against :func:`scipy.optimize.brentq` on the summed log-CDF and
  the unpruned per-cell quantiles;
* the closest-Tp scan of a clipped sea state (coarse, then about the best point) against
  the full 0.05 s scan, bit for bit.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

from moorfat.extremes.distributions import StormMaximum
from moorfat.extremes.long_term import long_term_return_tension
from moorfat.extremes.peak_fits import GPDFit, WeibullFit, _weibull_profile, _weibull_profile_numpy
from moorfat.extremes.snatch import CompetingRiskStorm


def _bisection_quantile(storm: CompetingRiskStorm, q: float, form: str) -> float:
    """The quantile by plain bisection of ``logcdf`` between the parts' bounds (the old method)."""
    lo, hi = storm.quantile_bounds(q, form=form)
    while math.isfinite(hi) and hi - lo > 1e-12 * max(abs(hi), 1.0):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if float(storm.logcdf(mid, form=form)) >= math.log(q) else (mid, hi)
    return hi if math.isfinite(hi) else math.nan


def _storms(rng, n: int) -> list[CompetingRiskStorm]:
    """Cells mixing a Weibull of ordinary peaks with events (GPD tail or empirical), a few without ordinary peaks."""
    out = []
    for i in range(n):
        w = WeibullFit(float(rng.uniform(0.8, 2.5)), 2.0e5, 1.0e6, 3, "mle", 200)
        ev = np.sort(1.5e6 + 2.0e5 * rng.exponential(1.0, int(rng.integers(5, 80))))
        tail = GPDFit(float(rng.uniform(-0.2, 0.3)), 2.0e5, float(np.quantile(ev, 0.8)), 12) if i % 3 else None
        ordinary = StormMaximum(w, float(rng.uniform(500, 3000)), 10800.0) if i % 7 else None
        out.append(CompetingRiskStorm(ordinary, ev, tail, ev.size / 900.0, 10800.0))
    return out


def test_the_compiled_likelihood_profile_is_the_numpy_one():
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(60):
        k, n = rng.uniform(0.5, 3.0), int(rng.integers(20, 400))
        z = 1.0e6 + 2.0e5 * rng.weibull(k, n)
        a = z.min() - z.std() * np.exp(np.linspace(-12.0, 3.0, 31))
        for fast, plain in zip(_weibull_profile(z, a), _weibull_profile_numpy(z, a)):
            assert np.isfinite(fast).all() and np.isfinite(plain).all()
            worst = max(worst, float(np.max(np.abs(fast - plain) / np.abs(plain))))
    assert worst < 1e-10


@pytest.mark.parametrize("form", ["gumbel", "exact"])
def test_the_competing_risk_quantile_is_the_bisections(form):
    rng = np.random.default_rng(11 if form == "gumbel" else 12)
    n_finite = 0
    for storm in _storms(rng, 120):
        qs = [0.37, 0.9, math.exp(-1.0 / rng.uniform(2.0, 1.0e4))]
        fast = storm.quantile(qs, form=form)
        again = storm.quantile(qs, form=form)  # kept answers: the same numbers
        assert np.array_equal(fast, again, equal_nan=True)
        for q, v in zip(qs, fast):
            ref = _bisection_quantile(storm, q, form)
            assert math.isnan(v) == math.isnan(ref)
            if math.isfinite(ref):
                n_finite += 1
                assert v == pytest.approx(ref, rel=2e-12)
                lo, hi = storm.quantile_bounds(q, form=form)
                assert lo <= v <= hi
                assert float(storm.logcdf(v, form=form)) >= math.log(q)  # P(M <= v) >= q
    assert n_finite > 300


def test_the_long_term_tension_is_brents_root_on_the_unpruned_brackets():
    rng = np.random.default_rng(5)
    storms = _storms(rng, 40)
    storms = [s for s in storms if s.ordinary is not None]  # every cell reaches every quantile
    exposure = rng.uniform(1.0e3, 3.0e5, len(storms))
    periods = (1.0, 50.0, 100.0)
    table = long_term_return_tension(storms, exposure=exposure, return_periods=periods)
    for n_years, t_n in zip(periods, table["tension_N"]):
        m = n_years * exposure / np.array([s.duration for s in storms])
        lo = max(float(s.quantile(math.exp(-1.0 / mi))) for mi, s in zip(m, storms))
        hi = max(float(s.quantile(math.exp(-1.0 / (len(storms) * mi)))) for mi, s in zip(m, storms))

        def g(t):
            return sum(mi * float(s.logcdf(t)) for mi, s in zip(m, storms)) + 1.0

        ref = brentq(g, lo, hi, xtol=1e-12 * hi, rtol=1e-15, maxiter=500)
        assert t_n == pytest.approx(ref, rel=2e-9)
        assert g(t_n) >= 0.0  # the smallest grid point with F_N >= exp(-1)


def test_the_closest_tp_scan_is_the_full_scans():
    """A clipped cell's Tp (Te beyond what the shape reaches at that Hm0): the coarse-then-near
    scan finds the full 0.05 s scan's best point, then the same bounded refinement."""
    from moorfat.waves.periods import TP_VALIDITY, _closest_tp, spectrum_periods

    bounds = TP_VALIDITY["torsethaugen"]
    grid = np.linspace(bounds[0], bounds[1], int(round((bounds[1] - bounds[0]) / 0.05)) + 1)
    n_scanned = 0
    for te, hm0 in ((2.0, 6.0), (3.0, 9.0), (21.0, 1.5), (25.0, 0.5), (1.2, 3.0)):
        def te_of(tp):
            return spectrum_periods(kind="torsethaugen", hm0=hm0, tp=float(tp))["te"]

        miss = np.array([abs(te_of(t) - te) for t in grid])
        i = int(np.argmin(miss))
        lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
        best, best_miss = float(grid[i]), float(miss[i])
        res = minimize_scalar(lambda t: abs(te_of(t) - te), bounds=(lo, hi), method="bounded",
                              options={"xatol": 1e-6})
        if res.fun < best_miss:
            best = float(res.x)
        tp, te_got = _closest_tp(te=te, hm0=hm0, kind="torsethaugen")
        if abs(te_got - te) > 1e-3:  # a clipped cell: the scan ran
            n_scanned += 1
            assert tp == best
    assert n_scanned >= 3
