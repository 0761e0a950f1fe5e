"""Tests of moorfat.waves.spectra: normalisation, formulas of DNV-RP-C205, period conversions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from moorfat.errors import InputError
from moorfat.waves.spectra import (
    DEFAULT_OMEGA,
    SeaState,
    a_gamma,
    jonswap_gamma,
    moments_on_grid,
    peak_period,
    periods_from_moments,
    spectral_density,
    spectrum_periods,
    torsethaugen_parameters,
    tp_from_te,
)

KINDS = ("pierson-moskowitz", "jonswap", "torsethaugen")
SEA_STATES = [(hs, tp) for hs in (0.5, 0.75, 2.0, 5.25, 10.0, 14.0) for tp in (5.0, 6.0, 8.0, 10.0, 14.0, 18.0, 25.0, 30.0)]


@pytest.mark.parametrize("kind", KINDS)
def test_every_spectrum_integrates_to_hm0_squared_over_16_on_default_grid(kind):
    worst = 0.0
    for hs, tp in SEA_STATES:
        s = spectral_density(DEFAULT_OMEGA, kind=kind, hm0=hs, tp=tp)
        m0 = np.trapezoid(s, DEFAULT_OMEGA)
        worst = max(worst, abs(m0 / (hs**2 / 16) - 1))
    assert worst < 0.005


def test_tabulated_spectrum_integrates_to_hm0_and_interpolates():
    w = np.linspace(0.2, 3.0, 300)
    s_tab = spectral_density(w, kind="jonswap", hm0=1.0, tp=8.0)
    s = spectral_density(DEFAULT_OMEGA, kind="tabulated", hm0=3.0, table=(w, s_tab))
    assert np.trapezoid(s, DEFAULT_OMEGA) == pytest.approx(9.0 / 16, rel=5e-3)
    raw = spectral_density(w, kind="tabulated", hm0=None, table=(w, s_tab))
    np.testing.assert_allclose(raw, s_tab)
    assert spectral_density([0.1, 5.0], kind="tabulated", hm0=None, table=(w, s_tab)).tolist() == [0.0, 0.0]


def test_pierson_moskowitz_closed_form_and_exact_period_ratios():
    # DNV-RP-C205 (2010) section 3.5.5 (PM) at the peak: S(wp) = 5/16 Hs^2 wp^-1 exp(-5/4)
    hs, tp = 3.0, 9.0
    wp = 2 * math.pi / tp
    s = spectral_density([wp], kind="pm", hm0=hs, tp=tp)[0]
    assert s == pytest.approx(5 / 16 * hs**2 / wp * math.exp(-1.25), rel=1e-12)
    # closed-form moments of PM (substitute u = 5/4 (w/wp)^-4): m_n ~ (5/4)^(n/4) Gamma(1 - n/4) wp^n, so
    # Te/Tp = Gamma(5/4) / (5/4)^(1/4) = 0.8572, T01/Tp = 1 / ((5/4)^(1/4) Gamma(3/4)) = 0.7718,
    # T02/Tp = 1 / ((5/4)^(1/4) sqrt(Gamma(1/2))) = 0.7104
    per = spectrum_periods(kind="pm", hm0=hs, tp=tp)
    assert per["te"] / tp == pytest.approx(math.gamma(1.25) / 1.25**0.25, rel=1e-6)
    assert per["t01"] / tp == pytest.approx(1 / (1.25**0.25 * math.gamma(0.75)), rel=1e-6)
    assert per["t02"] / tp == pytest.approx(1 / (1.25**0.25 * math.sqrt(math.gamma(0.5))), rel=1e-6)


def test_jonswap_reduces_to_pm_for_gamma_one_and_default_gamma_dnv_3_5_5_5():
    w = DEFAULT_OMEGA
    np.testing.assert_allclose(
        spectral_density(w, kind="jonswap", hm0=2.0, tp=10.0, gamma=1.0),
        spectral_density(w, kind="pm", hm0=2.0, tp=10.0),
    )
    # DNV-RP-C205 (2010) 3.5.5.5: 5 for Tp/sqrt(Hs) <= 3.6, exp(5.75 - 1.15 x) between, 1 above 5
    assert jonswap_gamma(hs=4.0, tp=7.0) == 5.0
    assert jonswap_gamma(hs=4.0, tp=8.0) == pytest.approx(math.exp(5.75 - 1.15 * 4.0))
    assert jonswap_gamma(hs=1.0, tp=10.0) == 1.0


def test_dnv_closed_form_normalisation_is_available_and_close():
    # DNV-RP-C205 (2010) section 3.5.5: A_gamma = 1 - 0.287 ln(gamma)
    assert a_gamma(kind="jonswap", gamma=3.3, normalisation="dnv") == pytest.approx(1 - 0.287 * math.log(3.3))
    assert a_gamma(kind="jonswap", gamma=3.3) == pytest.approx(1 - 0.287 * math.log(3.3), rel=0.01)
    s = spectral_density(DEFAULT_OMEGA, kind="jonswap", hm0=2.0, tp=8.0, gamma=3.3, normalisation="dnv")
    assert np.trapezoid(s, DEFAULT_OMEGA) == pytest.approx(0.25, rel=0.01)


def test_torsethaugen_partition_follows_torsethaugen_haver_2004():
    hs = 4.0
    tf = 6.6 * hs ** (1 / 3)
    # at Tp = Tf all the energy is in the primary system (r = 1)
    p1, p2 = torsethaugen_parameters(hs=hs, tp=tf)
    assert p1.hs == pytest.approx(hs) and p2.hs == pytest.approx(0.0, abs=1e-9)
    # wind sea: secondary (swell) peak at Tf + 2 s, energies add up to Hs^2
    p1, p2 = torsethaugen_parameters(hs=hs, tp=8.0)
    assert p2.tp == pytest.approx(tf + 2.0) and p1.hs**2 + p2.hs**2 == pytest.approx(hs**2)
    # long swell: r_ps -> 0.6, secondary wind sea at 6.6 H2^(1/3)
    p1, p2 = torsethaugen_parameters(hs=hs, tp=25.0)
    assert p1.hs / hs == pytest.approx(0.6, abs=1e-3)
    assert p2.tp == pytest.approx(6.6 * p2.hs ** (1 / 3))
    assert p1.gamma >= 1.0 and p2.gamma == 1.0


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("name", ["te", "t01", "t02"])
def test_period_conversions_round_trip(kind, name):
    for hs, tp in [(1.25, 9.0), (2.75, 11.0), (4.0, 14.0)]:
        value = spectrum_periods(kind=kind, hm0=hs, tp=tp)[name]
        back = peak_period(kind=kind, hm0=hs, **{name: value})
        # the Torsethaugen T(Tp) is not monotonic everywhere: the found Tp must reproduce the period
        assert spectrum_periods(kind=kind, hm0=hs, tp=back)[name] == pytest.approx(value, rel=1e-7)
        if kind != "torsethaugen":
            assert back == pytest.approx(tp, rel=1e-7)


def test_spectral_density_accepts_any_one_period():
    hs, tp = 2.0, 10.0
    ref = spectral_density(DEFAULT_OMEGA, kind="torsethaugen", hm0=hs, tp=tp)
    per = spectrum_periods(kind="torsethaugen", hm0=hs, tp=tp)
    for name in ("te", "t01", "t02"):
        s = spectral_density(DEFAULT_OMEGA, kind="torsethaugen", hm0=hs, **{name: per[name]})
        got = periods_from_moments(moments_on_grid(DEFAULT_OMEGA, s))[name]
        assert got == pytest.approx(periods_from_moments(moments_on_grid(DEFAULT_OMEGA, ref))[name], rel=1e-5)


def test_moment_conversion_fails_clearly_where_no_solution_and_ratio_works():
    with pytest.raises(InputError, match="no peak period") as exc:
        tp_from_te(te=16.0, hm0=0.75, kind="torsethaugen", method="moments")
    assert "te" in str(exc.value) and "moments-clipped" in str(exc.value) and "fixed ratio" in str(exc.value)
    assert tp_from_te(te=16.0, hm0=0.75, method="ratio") == pytest.approx(16.0 / 0.9)
    ss = SeaState.from_te(hs=0.75, te=16.0, spectrum="torsethaugen", tp_method="ratio")
    assert ss.tp_method == "ratio" and ss.to_dict()["tp_method"] == "ratio" and ss.te_target == 16.0
    # the state is defined by its Tp (the record's waves), Te is where it came from
    assert ss.period_name == "tp" and ss.tp == pytest.approx(16.0 / 0.9) and "te" not in ss.to_section()


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(kind="nope", hm0=1.0, tp=8.0), "unknown spectrum kind"),
        (dict(kind="jonswap", hm0=1.0), "exactly one"),
        (dict(kind="jonswap", hm0=1.0, tp=8.0, te=7.0), "exactly one"),
        (dict(kind="jonswap", hm0=-1.0, tp=8.0), "positive"),
        (dict(kind="pm", hm0=1.0, tp=8.0, gamma=3.3), "gamma"),
        (dict(kind="jonswap", hm0=1.0, tp=8.0, gamma=0.5), ">= 1"),
        (dict(kind="tabulated", hm0=1.0, table=([0.1, 0.2, 0.2], [0.0, 1.0, 0.0])), "strictly increasing"),
        (dict(kind="tabulated", hm0=1.0, table=([0.1, 0.2, 0.3], [0.0, -1.0, 0.0])), ">= 0"),
    ],
)
def test_bad_input_is_refused(kwargs, match):
    with pytest.raises(InputError, match=match):
        spectral_density(DEFAULT_OMEGA, **kwargs)


def test_inputs_are_not_mutated():
    w = DEFAULT_OMEGA.copy()
    spectral_density(w, kind="torsethaugen", hm0=2.0, tp=10.0)
    np.testing.assert_array_equal(w, DEFAULT_OMEGA)
    tw, ts = np.array([0.1, 0.5, 1.0]), np.array([0.0, 2.0, 0.0])
    spectral_density(w, kind="tabulated", hm0=1.0, table=(tw, ts))
    assert ts.tolist() == [0.0, 2.0, 0.0]


def test_cli_spectrum_draws_a_plot(tmp_path, capsys):
    from moorfat.cli import main

    out = tmp_path / "s.png"
    assert main(["spectrum", "--kind", "torsethaugen", "--hs", "2", "--tp", "10", "--plot", str(out)]) == 0
    assert out.stat().st_size > 1000
    assert "integrated  Hm0 = 1.99" in capsys.readouterr().out


def test_plot_spectrum_returns_axes():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from moorfat.waves.spectra import plot_spectrum

    fig, ax = plt.subplots()
    s = spectral_density(DEFAULT_OMEGA, kind="jonswap", hm0=1.0, tp=8.0)
    assert plot_spectrum(DEFAULT_OMEGA, s, ax=ax) is ax
    plt.close(fig)
