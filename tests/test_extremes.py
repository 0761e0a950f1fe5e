"""Short-term extremes: peaks, Weibull / Gumbel fits, storm maximum, MPM, seeds, bootstrap.

Independent references: closed forms of the Weibull and Gumbel quantiles; the Rayleigh
most probable maximum ``sigma sqrt(2 ln N)`` of a narrow-band Gaussian process (Rice
1945, Longuet-Higgins 1952); Monte Carlo maxima of many simulated storms; hand-counted
peaks of short series.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import optimize, stats

from moorfat import extremes as ex
from moorfat.errors import InputError
from moorfat.waves.spectra import spectral_density


# ----------------------------------------------------------------------------- helpers
def gaussian_records(density, *, n_records: int, duration: float, dt: float, seed: int) -> np.ndarray:
    """Linear Gaussian records of a one-sided spectrum S(f) [unit^2/Hz], shape (n_records, n_time).

    Complex Gaussian Fourier coefficients of variance S(f) df (exactly Gaussian and
    stationary, period = duration), seeded generator; normalised by the spectrum's own
    variance (not the sample's), so the sample std is an estimate.
    """
    n = int(round(duration / dt))
    f = np.fft.rfftfreq(n, dt)
    s = density(f)
    s[0] = 0.0
    df = f[1] - f[0]
    rng = np.random.default_rng(seed)
    z = (rng.standard_normal((n_records, f.size)) + 1j * rng.standard_normal((n_records, f.size)))
    z *= np.sqrt(s * df / 2.0)
    x = np.fft.irfft(z * n, n, axis=1)
    return x / math.sqrt(2.0 * np.sum(s * df))  # variance of the irfft sum: 2 sum S df


def narrow_band(f, fp=1.0 / 8.0, width=0.05):
    return np.exp(-0.5 * ((f - fp) / (width * fp)) ** 2)


def jonswap(f, hs=2.0, tp=8.0):
    omega = 2.0 * math.pi * np.asarray(f)
    s = np.zeros_like(omega)
    band = (omega > 0.3 * 2 * math.pi / tp) & (omega < 3.0 * 2 * math.pi / tp)  # a tension response is band-limited
    s[band] = spectral_density(omega[band], kind="jonswap", hm0=hs, tp=tp, gamma=3.3) * 2 * math.pi
    return s


def pooled(records, dt, level=1.0e6, scale=2.0e5):
    return ex.pool_peaks([ex.record_peaks(level + scale * x, dt=dt) for x in records])


# ----------------------------------------------------------------------------- peaks
def test_upcrossing_peaks_by_hand():
    # level 0: up-crossings before samples 1, 5, 8 and 11
    x = np.array([-1.0, 2.0, 1.0, 3.0, -2.0, 1.0, -1.0, -0.5, 4.0, 5.0, -3.0, 1.0])
    np.testing.assert_array_equal(ex.upcrossing_peaks(x, level=0.0), [3.0, 1.0, 5.0])
    # the last positive half-cycle counts when it ends with a down-crossing (qats) ...
    np.testing.assert_array_equal(ex.upcrossing_peaks(x[:-1], level=0.0), [3.0, 1.0, 5.0])
    # ... not when the record ends above the level
    np.testing.assert_array_equal(ex.upcrossing_peaks(x[:-2], level=0.0), [3.0, 1.0])
    # the leading half-cycle (the record starts above the level) is not a complete cycle
    np.testing.assert_array_equal(ex.upcrossing_peaks(np.r_[9.0, x], level=0.0), [3.0, 1.0, 5.0])
    assert ex.upcrossing_peaks(np.ones(5), level=0.0).size == 0


def test_turning_points_give_the_same_peaks():
    # a turning-point series with the record's own mean level gives the sampled record's peaks
    from moorfat.fatigue import turning_points

    x = 1.0e6 + 2.0e5 * gaussian_records(narrow_band, n_records=1, duration=1200.0, dt=0.1, seed=4)[0]
    sampled = ex.record_peaks(x, dt=0.1)
    tp = ex.record_peaks(turning_points(x), duration=sampled.duration, level=sampled.level)
    np.testing.assert_array_equal(tp.excess, sampled.excess)
    assert math.isnan(tp.std) and sampled.std > 0
    with pytest.raises(InputError, match="mean level"):
        ex.record_peaks(turning_points(x), duration=1200.0)
    with pytest.raises(InputError, match="exactly one"):
        ex.record_peaks(x, dt=0.1, duration=1200.0)


def test_pooled_level_std_and_roundtrip():
    recs = gaussian_records(narrow_band, n_records=3, duration=600.0, dt=0.5, seed=1)
    parts = [ex.record_peaks(1.0e6 + i * 1e3 + 2e5 * r, dt=0.5) for i, r in enumerate(recs)]
    p = ex.pool_peaks(parts)
    whole = np.concatenate([1.0e6 + i * 1e3 + 2e5 * r for i, r in enumerate(recs)])
    assert p.level == pytest.approx(whole.mean(), rel=1e-12)
    assert p.std == pytest.approx(whole.std(), rel=1e-9)
    assert p.duration == pytest.approx(1800.0) and p.n_records == 3
    assert p.n_peaks == sum(q.n_peaks for q in parts)
    back = ex.PeakSample.from_dict(p.to_dict())
    np.testing.assert_array_equal(back.excess, p.excess)
    assert (back.level, back.duration) == (p.level, p.duration)


# ----------------------------------------------------------------------------- fits
@pytest.mark.parametrize("method", ["pwm", "mle"])
def test_weibull_fit_recovers_parameters(method):
    # acceptance: synthetic samples n = 2000 within 5 %; 3-parameter fit recovers a shifted sample's location
    rng = np.random.default_rng(11)
    k, b, a = 2.0, 2.0e5, 1.0e6
    x = a + stats.weibull_min.rvs(k, scale=b, size=2000, random_state=rng)
    w2 = ex.fit_weibull(x, n_parameters=2, method=method, location=a)
    assert (w2.shape, w2.scale, w2.location) == pytest.approx((k, b, a), rel=0.05)
    assert (w2.n_parameters, w2.method) == (2, method)
    w3 = ex.fit_weibull(x, n_parameters=3, method=method)
    assert w3.shape == pytest.approx(k, rel=0.05)
    assert w3.scale == pytest.approx(b, rel=0.05)
    assert w3.location == pytest.approx(a, abs=0.05 * b)  # location to 5 % of the scale (0.5 % of itself)
    assert w3.n_parameters == 3


@pytest.mark.parametrize("k", [1.2, 2.0, 3.5])
def test_the_profiled_three_parameter_mle_is_scipys_maximum(k):
    """The profile over the location (moorfat's 3-parameter MLE) against scipy's own search of
    the same likelihood: parameters within 1e-3, the likelihood at least scipy's, over samples
    of 100 peaks (a record's) of three shapes; a sample whose likelihood grows towards the
    smallest peak (shape below one) is left to scipy, as before."""
    from moorfat.extremes.peak_fits import _fit_mle3_profile, _fit_pwm

    rng = np.random.default_rng(int(10 * k))
    for _ in range(5):
        x = 1.0e6 + stats.weibull_min.rvs(k, scale=2.0e5, size=100, random_state=rng)
        w = ex.fit_weibull(x, n_parameters=3, method="mle")
        a0, b0, k0 = _fit_pwm(x, 3)  # scipy's search as moorfat ran it before: from the PWM estimate
        ks, a_s, b_s = stats.weibull_min.fit(x, k0, loc=min(a0, x.min() - 1e-6 * np.ptp(x)), scale=b0)
        assert (w.shape, w.scale) == pytest.approx((ks, b_s), rel=1e-3)
        assert w.location == pytest.approx(a_s, abs=1e-3 * b_s)
        ll = stats.weibull_min.logpdf(x, w.shape, loc=w.location, scale=w.scale).sum()
        assert ll >= stats.weibull_min.logpdf(x, ks, loc=a_s, scale=b_s).sum() - 1e-6
    heavy = 1.0e6 + stats.weibull_min.rvs(0.6, scale=2.0e5, size=100, random_state=rng)
    assert _fit_mle3_profile(heavy) is None and ex.fit_weibull(heavy, n_parameters=3).shape > 0


def test_gumbel_fit_recovers_parameters():
    rng = np.random.default_rng(12)
    x = stats.gumbel_r.rvs(loc=3.0e6, scale=1.5e5, size=2000, random_state=rng)
    for method in ("moments", "mle"):
        g = ex.fit_gumbel(x, method=method)
        assert g.location == pytest.approx(3.0e6, rel=0.05)
        assert g.scale == pytest.approx(1.5e5, rel=0.05)


def test_tail_fit_recovers_parameters():
    rng = np.random.default_rng(13)
    x = stats.weibull_min.rvs(1.5, scale=1.0, size=100000, random_state=rng)  # 20000 in the tail
    u = float(np.quantile(x, 0.8))
    w = ex.fit_weibull(x, n_parameters=2, method="mle", location=0.0, threshold=u)
    assert w.shape == pytest.approx(1.5, rel=0.05) and w.scale == pytest.approx(1.0, rel=0.05)
    assert w.tail_fraction == pytest.approx(0.2, rel=1e-3) and w.threshold == u
    with pytest.raises(InputError, match="2-parameter"):
        ex.fit_weibull(x, n_parameters=3, method="mle", threshold=u)


def test_tail_fit_is_the_likelihood_maximum_and_refuses_a_tail_without_one():
    """The profiled tail MLE against a general search of the conditional likelihood
    (Nelder-Mead on (ln b, ln k) from the truth); a tail heavier than any Weibull, whose
    likelihood grows towards k -> 0 (here ln(x/u) the square of an exponential variate:
    heavier than a Pareto tail), is refused, not given the boundary value at which a general
    search stops."""
    rng = np.random.default_rng(5)
    x = stats.weibull_min.rvs(2.2, scale=3.0e6, size=400, random_state=rng)
    u = float(np.quantile(x, 0.9))
    w = ex.fit_weibull(x, n_parameters=2, method="mle", location=0.0, threshold=u)
    z = x[x > u]

    def nll(p):
        b, k = math.exp(p[0]), math.exp(p[1])
        return -(np.sum(np.log(k / b) + (k - 1) * np.log(z / b) - (z / b) ** k) + z.size * (u / b) ** k)

    ref = optimize.minimize(nll, [math.log(3.0e6), math.log(2.2)], method="Nelder-Mead",
                            options={"xatol": 1e-12, "fatol": 1e-14, "maxiter": 40000})
    assert w.scale == pytest.approx(math.exp(ref.x[0]), rel=1e-6)
    assert w.shape == pytest.approx(math.exp(ref.x[1]), rel=1e-6)
    assert nll([math.log(w.scale), math.log(w.shape)]) <= ref.fun + 1e-9 * abs(ref.fun)
    heavy = np.concatenate([x[x <= u], u * np.exp(rng.exponential(1.0, 200) ** 2)])
    with pytest.raises(InputError, match="no maximum"):
        ex.fit_weibull(heavy, n_parameters=2, method="mle", location=0.0, threshold=u)


def test_fit_input_errors():
    with pytest.raises(InputError, match="n_parameters"):
        ex.fit_weibull(np.arange(1.0, 20.0), n_parameters=4)
    with pytest.raises(InputError, match="method"):
        ex.fit_weibull(np.arange(1.0, 20.0), method="lsq")
    with pytest.raises(InputError, match="too few"):
        ex.fit_weibull(np.arange(1.0, 5.0))
    with pytest.raises(InputError, match="above the fixed location"):
        ex.fit_weibull(np.arange(1.0, 20.0), n_parameters=2, location=5.0)


# ----------------------------------------------------------------------------- closed forms
def test_storm_maximum_closed_forms():
    w = ex.WeibullFit(shape=1.7, scale=1.3e5, location=9.0e5, n_parameters=3, method="pwm", n_samples=1000)
    n = 1350.0
    storm = ex.StormMaximum(w, n, 10800.0)
    # Gumbel asymptote (Bury; qats weibull2gumbel) by hand
    mu = 9.0e5 + 1.3e5 * math.log(n) ** (1 / 1.7)
    beta = 1.3e5 / 1.7 * math.log(n) ** (1 / 1.7 - 1)
    assert storm.gumbel.location == pytest.approx(mu, rel=1e-14)
    assert storm.gumbel.scale == pytest.approx(beta, rel=1e-14)
    # Gumbel quantile closed form, the MPM at 37 %
    assert float(storm.quantile(0.37)) == pytest.approx(mu - beta * math.log(-math.log(0.37)), rel=1e-14)
    # exact F^n quantile inverts the exact cdf, and equals the Weibull quantile at q^(1/n)
    for q in (0.37, 0.9):
        t = float(storm.quantile(q, form="exact"))
        assert float(storm.cdf(t, form="exact")) == pytest.approx(q, rel=1e-10)
        assert t == pytest.approx(float(w.ppf(q ** (1 / n))), rel=1e-10)
    # asymptote close to the exact form for large n
    assert float(storm.quantile(0.37)) == pytest.approx(float(storm.quantile(0.37, form="exact")), rel=2e-3)


def test_rayleigh_weibull_gumbel_location_is_sigma_sqrt_2_ln_n():
    # Rayleigh(sigma) = Weibull(k = 2, b = sqrt(2) sigma): Gumbel location sigma sqrt(2 ln n) exactly
    sigma, n = 3.0e4, 2000.0
    w = ex.WeibullFit(2.0, math.sqrt(2) * sigma, 0.0, 2, "mle", 1000)
    assert ex.StormMaximum(w, n, 10800.0).gumbel.location == pytest.approx(
        ex.rayleigh_mpm(level=0.0, std=sigma, n_cycles=n), rel=1e-14)


def test_gumbel_moments_and_shift():
    g = ex.Gumbel(1.0e6, 5.0e4)
    assert g.mean == pytest.approx(1.0e6 + 0.5772156649 * 5.0e4, rel=1e-12)
    assert g.std == pytest.approx(math.pi * 5.0e4 / math.sqrt(6), rel=1e-14)
    # largest of 6 independent copies: G^6 has the shifted location
    h = g.shifted(6.0)
    t = np.linspace(0.9e6, 1.4e6, 7)
    np.testing.assert_allclose(h.cdf(t), g.cdf(t) ** 6, rtol=1e-12)


# ----------------------------------------------------------------------------- Rayleigh reference
def broad_narrow_band(f):
    # 15 % relative width: narrow enough for Rayleigh peaks, wide enough for independent ones
    return narrow_band(f, width=0.15)


@pytest.mark.parametrize("method", ["mle", "pwm"])
@pytest.mark.parametrize("n_parameters", [2, 3])
def test_narrow_band_gaussian_mpm_is_rayleigh(n_parameters, method):
    # narrow-band linear Gaussian process (6 x 3 h): Weibull-Gumbel MPM within 5 % of
    # mean + sigma sqrt(2 ln N); the peaks' 2-parameter shape ~2 (Rayleigh)
    recs = gaussian_records(broad_narrow_band, n_records=6, duration=10800.0, dt=0.5, seed=0)
    sample = pooled(recs, 0.5)
    r = ex.short_term_extremes(sample, n_parameters=n_parameters, method=method)
    assert r.mpm - r.level == pytest.approx(r.rayleigh_mpm - r.level, rel=0.05)
    if n_parameters == 2:
        assert r.weibull.shape == pytest.approx(2.0, rel=0.05)
    assert (r.weibull.n_parameters, r.weibull.method, r.storm_duration) == (n_parameters, method, 10800.0)
    # N = up-crossings in 3 h = 10800 / Tz, Tz ~ 8 s for this spectrum
    assert sample.peak_rate * 10800 == pytest.approx(10800 / 8.0, rel=0.03)


def test_jonswap_gaussian_mpm_within_5_percent_of_rayleigh():
    # acceptance: a linear record, Weibull (3-parameter) MPM and Rayleigh MPM within 5 %
    # (dynamic part; the default MLE within 3 %, PWM is biased low by ~3 %)
    recs = gaussian_records(jonswap, n_records=6, duration=10800.0, dt=0.5, seed=2)
    sample = pooled(recs, 0.5)
    r = ex.short_term_extremes(sample)
    assert r.weibull.method == "mle" and r.weibull.n_parameters == 3
    assert r.mpm - r.level == pytest.approx(r.rayleigh_mpm - r.level, rel=0.03)
    r_pwm = ex.short_term_extremes(sample, method="pwm")
    assert r_pwm.mpm - r.level == pytest.approx(r.rayleigh_mpm - r.level, rel=0.05)


def test_mpm_matches_monte_carlo_storm_maxima():
    # independent check of the whole chain and of the 37 % convention: the 37 % and 90 %
    # quantiles of the maxima of 300 simulated 3-hour storms against the MPM and q90 from
    # their pooled peaks
    recs = gaussian_records(broad_narrow_band, n_records=300, duration=10800.0, dt=0.5, seed=7)
    r = ex.short_term_extremes(pooled(recs, 0.5, level=0.0, scale=1.0))
    maxima = recs.max(axis=1)
    assert r.mpm == pytest.approx(float(np.quantile(maxima, 0.37)), rel=0.03)
    assert r.q90 == pytest.approx(float(np.quantile(maxima, 0.90)), rel=0.03)


# ----------------------------------------------------------------------------- seeds, bootstrap
def test_seed_maxima_mode_and_storm_scaling():
    x = np.array([2.10e6, 2.25e6, 2.05e6, 2.40e6, 2.18e6])
    s = ex.gumbel_seed_maxima(x, record_duration=1800.0, storm_duration=10800.0)
    assert s.mpm_record == pytest.approx(x.mean() - 0.45 * x.std(ddof=1), rel=1e-14)  # MyMooring.jl
    scale = math.sqrt(6) * x.std(ddof=1) / math.pi
    assert s.gumbel.scale == pytest.approx(scale, rel=1e-14)
    assert s.mpm == pytest.approx(s.mpm_record + scale * math.log(6.0), rel=1e-14)
    # the 0.45 rule is the moment-Gumbel's mode to 1e-4 of a std
    assert s.mpm_record == pytest.approx(s.gumbel.location, abs=1e-4 * x.std(ddof=1))
    same = ex.gumbel_seed_maxima(x, record_duration=10800.0, storm_duration=10800.0)
    assert same.mpm == same.mpm_record


def test_short_term_reports_seed_gumbel_and_bootstrap():
    recs = gaussian_records(narrow_band, n_records=6, duration=1800.0, dt=0.25, seed=3)
    sample = pooled(recs, 0.25)
    r = ex.short_term_extremes(sample, method="pwm", n_bootstrap=100, seed=5)
    assert r.seed_maxima is not None and r.seed_maxima.n_seeds == 6
    b = r.bootstrap
    assert b.mpm_low < r.mpm < b.mpm_high and b.q90_low < r.q90 < b.q90_high
    assert 0 < (b.mpm_high - b.mpm_low) / (r.mpm - r.level) < 0.2
    again = ex.short_term_extremes(sample, method="pwm", n_bootstrap=100, seed=5).bootstrap
    assert (again.mpm_low, again.mpm_high) == (b.mpm_low, b.mpm_high)  # seeded
    row = r.summary()
    for key in ("n_peaks", "weibull_shape", "weibull_scale", "weibull_location", "mpm_N", "q90_N",
                "gumbel_seed_mpm_N", "mpm_ci_low_N", "mpm_ci_high_N", "rayleigh_mpm_N"):
        assert key in row
    d = r.to_dict()
    assert {"mpm_N", "q90_N", "duration_s", "n_peaks", "weibull", "gumbel_seed_maxima"} <= set(d)
    assert d["weibull"]["n_parameters"] == 3 and d["weibull"]["method"] == "pwm"


# ----------------------------------------------------------------------------- snatch mixture
def test_mixed_population_all_peak_fit_underestimates_tail_fit_does_not():
    # Rayleigh peaks with 2 % snatch-like peaks: the fit to all peaks puts the MPM below the
    # mixture's true MPM; a 2-parameter fit above the 95 % quantile follows the tail
    eps, n = 0.02, 6000

    def cdf(t):
        return (1 - eps) * stats.rayleigh.cdf(t) + eps * stats.rayleigh.cdf(t) * stats.norm.cdf(t, 3.5, 0.6)

    duration = 8.0 * n
    n_storm = n / duration * 10800.0
    true = optimize.brentq(lambda t: n_storm * math.log(cdf(t)) - math.log(0.37), 1.0, 10.0)
    rng = np.random.default_rng(0)
    ray = stats.rayleigh.rvs(size=n, random_state=rng)
    snatch = stats.norm.rvs(3.5, 0.6, size=n, random_state=rng)
    peaks = np.where(rng.random(n) < eps, np.maximum(ray, snatch), ray)
    sample = ex.PeakSample(peaks, 0.0, 1.0, duration)
    assert ex.short_term_extremes(sample).mpm < 0.97 * true
    tail = ex.short_term_extremes(sample, n_parameters=2, method="mle", threshold=float(np.quantile(peaks, 0.95)))
    assert tail.mpm == pytest.approx(true, rel=0.04)
    assert tail.summary()["weibull_threshold_N"] == pytest.approx(float(np.quantile(peaks, 0.95)))


# ----------------------------------------------------------------------------- thresholds
def test_threshold_statistics_of_a_sine():
    # T = F_p + A sin(2 pi t / 10): 60 cycles; T - F_p peaks = A; T < F_p - A/2 a third of the time
    fp, amp, dt = 1.0e6, 1.2e6, 0.01
    t = np.arange(0.0, 600.0, dt)
    tension = fp + amp * np.sin(2 * math.pi * t / 10.0)
    s = ex.threshold_statistics(tension, pretension=fp, peak_threshold=fp, low_threshold=fp - amp / 2, dt=dt)
    assert s["n_peaks"] == 60  # 59 complete cycles and the last half-cycle, ending with a down-crossing
    assert s["peaks_over_threshold"] == s["n_peaks"]  # A > F_p: every peak above twice the pretension
    assert s["low_tension_fraction"] == pytest.approx(1.0 / 3.0, abs=1e-3)  # sampled at 1000 per cycle
    assert s["low_tension_duration_s"] == pytest.approx(200.0, abs=0.6)
    none = ex.threshold_statistics(tension, pretension=fp, peak_threshold=1.5 * amp, low_threshold=fp - 1.5 * amp,
                                   time=t)
    assert none["peaks_over_threshold"] == 0 and none["low_tension_fraction"] == 0.0
    with pytest.raises(InputError, match="sampled"):
        ex.threshold_statistics(tension, pretension=fp, peak_threshold=fp, low_threshold=0.0)


def test_diagnostics_flag_a_heavy_mixture_not_a_linear_record():
    # many snatch peaks (40 % of the cycles, 10x the wave peaks): the all-peak Weibull has a
    # shape below 1 and extrapolates far beyond the data; the tail fit is clean
    rng = np.random.default_rng(1)
    n = 1500
    ray = stats.rayleigh.rvs(scale=1.0e5, size=n, random_state=rng)
    snatch = stats.norm.rvs(1.0e6, 2.0e5, size=n, random_state=rng).clip(2e5)
    peaks = np.where(rng.random(n) < 0.4, snatch, ray)
    sample = ex.PeakSample(peaks, 1.0e6, math.nan, 8.0 * n, peaks.reshape(6, -1).max(axis=1) + 1.0e6,
                           np.full(6, 8.0 * n / 6))
    r = ex.short_term_extremes(sample)
    assert r.weibull.shape < 1.0
    assert any("shape" in w for w in r.warnings) and any("extrapolates beyond" in w for w in r.warnings)
    tail = ex.short_term_extremes(sample, n_parameters=2, method="mle", threshold=float(np.quantile(sample.peaks, 0.9)))
    assert tail.warnings == ()
    assert tail.mpm < r.mpm and tail.mpm == pytest.approx(tail.seed_maxima.mpm, rel=0.1)
    clean = ex.short_term_extremes(pooled(gaussian_records(broad_narrow_band, n_records=6, duration=10800.0,
                                                           dt=0.5, seed=0), 0.5))
    assert clean.warnings == ()
