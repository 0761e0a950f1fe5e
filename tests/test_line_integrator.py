"""The elastic tether's translator mode integrated exactly (ETD-RK4, issue 22's speed).

An elastic tether in series with the massless translator makes the stroke a stiff mode,
``s' = (EA/L (ell - s) - K s) / C``, rate ``lam = (EA/L + K) / C`` (76 1/s for the 100 mm
chain at C = 2e5 N s/m). :func:`moorfat.sim.dynamics.etd_step` takes the linear part of the
tether's stretch ``w = ell - s`` exactly (Cox & Matthews 2002) and RK4's stages for the
rest; the tests check the scheme's coefficients against the exact solution for a constant
and a linear forcing and the records (their extremes, spread, power and rainflow damage)
against RK4 with sub-steps 8 times finer than the ETD steps (an independent reference:
the other scheme, converged), up to one step of ``lam h = 7.7``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from moorfat.fatigue.counting import rainflow_arrays, tension_history
from moorfat.sim import dynamics, integrator
from moorfat.sim.simulation import SimulationSettings, simulate, summarize
from moorfat.waves import irregular_wave
from moorfat.waves.spectra import spectral_density


def _phi(z):
    return (math.expm1(z) / z, (math.expm1(z) - z) / z ** 2, (math.expm1(z) - z - 0.5 * z * z) / z ** 3)


@pytest.mark.parametrize("lam_h", [0.0, 1e-6, 0.3, 0.75, 0.999999, 1.000001, 7.6, 40.0])
def test_etd_coefficients_are_exact_for_constant_and_linear_forcing(lam_h):
    h = 0.1
    lam = lam_h / h
    co = np.zeros(6)
    dynamics.etd_coefficients(lam, h, co)
    if lam_h == 0.0:  # classic RK4
        assert co == pytest.approx([1.0, 1.0, h / 2, h / 6, h / 3, h / 6], rel=1e-14)
        return
    z = -lam_h
    p1, p2, _ = _phi(z)
    assert co[0] == pytest.approx(math.exp(z), rel=1e-14)
    assert co[1] == pytest.approx(math.exp(z / 2), rel=1e-14)
    assert co[2] == pytest.approx(0.5 * h * _phi(z / 2)[0], rel=1e-12)
    # s' = -lam s + N0 + N1 t: exact s(h) = e^z s0 + h phi1 N0 + h^2 phi2 N1; the scheme's stages see N at
    # 0, h/2, h/2, h
    n0, n1, s0 = 3.0, -2.0, 0.7
    s_h = co[0] * s0 + co[3] * n0 + co[4] * 2 * (n0 + n1 * h / 2) + co[5] * (n0 + n1 * h)
    assert s_h == pytest.approx(math.exp(z) * s0 + h * p1 * n0 + h * h * p2 * n1, rel=1e-11, abs=1e-13)


def test_phi_functions_join_at_the_series_bound():
    for z in (-1.0, 1.0):
        lo = dynamics._phi123(z * (1 - 1e-9))
        hi = dynamics._phi123(z * (1 + 1e-9))
        assert lo == pytest.approx(hi, rel=1e-8)


@pytest.fixture(scope="module")
def chain_point(cylinder_point):
    # the realistic device on the 100 mm R4 chain with the Uppsala progressive stops, at the stiffest
    # translator mode of case-study-2 (C = 2e5 N s/m: lam = 76 1/s, lam dt = 7.6 at dt = 0.1 s)
    return cylinder_point.with_device(pto_damping=2.0e5, tether_material="studless-chain", tether_diameter=0.1,
                                      tether_grade="R4", end_stop_law="progressive", end_stop_table="uu-wec-moody",
                                      stroke_total=2.5, end_stop_height=0.6)


def _run(point, hydro, waves, monkeypatch, *, reference):
    compiled = integrator.integrate
    seen = {}

    def wrapped(*a):
        a = list(a)
        p = a[4].copy()
        if reference:  # RK4 everywhere, sub-steps 8x finer than the ETD run's (lam h <= 0.094)
            p[integrator.P_LINE_EXACT] = 0.0
            p[integrator.P_DT_LINE] /= 8.0
            p[integrator.P_DT_FINE] /= 8.0
        a[4] = p
        out = compiled(*a)
        seen["intervals"] = a[12][integrator.S_INTERVALS]
        seen["exact"] = p[integrator.P_LINE_EXACT]
        return out

    monkeypatch.setattr(integrator, "integrate", wrapped)
    try:
        ds = simulate(point, hydro, waves, SimulationSettings(duration=300.0, dt=0.1, output_step=0.1))
    finally:
        monkeypatch.setattr(integrator, "integrate", compiled)
    summary = summarize(ds)
    history = tension_history(ds, start=float(summary["summary_start_s"] - ds.time[0]))
    ranges, _, counts = rainflow_arrays(history.value)
    summary["damage_m3"] = float(np.sum(ranges ** 3 * counts))  # Miner's sum of a slope-3 curve, to a factor
    return summary, seen


def test_compliant_record_matches_rk4_with_8x_finer_substeps(chain_point, cylinder_hydro, monkeypatch):
    waves = irregular_wave(lambda w: spectral_density(w, kind="torsethaugen", hm0=4.25, te=12.0), duration=300.0,
                           seed=2)
    etd, seen = _run(chain_point, cylinder_hydro, waves, monkeypatch, reference=False)
    ref, seen_ref = _run(chain_point, cylinder_hydro, waves, monkeypatch, reference=True)
    assert seen["exact"] == 1.0 and seen_ref["exact"] == 0.0
    # ETD-RK4 at the progressive stops too (lam h <= 3 with the stop's slope): 4 intervals per
    # 0.1 s step here, where RK4 at the stops needed 11 (lam h <= 1/4: 47 sub-steps a step there)
    assert seen["intervals"] < 5 * 3000 and seen["intervals"] * 20 < seen_ref["intervals"]
    assert etd["end_stop_hits_upper"] + etd["end_stop_hits_lower"] > 5  # contacts are in the record
    assert etd["end_stop_engaged_fraction"] > 0.02
    for key in ("max_tension_N", "std_tension_N", "mean_power_W", "damage_m3", "max_snatch_tension_N"):
        assert etd[key] == pytest.approx(ref[key], rel=2e-3), key


@pytest.mark.parametrize("damping, lam_h", [(2.0e5, 3.0), (6.0e5, 3.0), (6.0e6, 3.0), (2.0e5, 100.0)])
def test_one_step_per_dt_holds_against_rk4_with_8x_finer_substeps(chain_point, cylinder_hydro, monkeypatch, damping,
                                                                  lam_h):
    """The stretch's ETD step at the bundled bound (lam h <= 3: 3 steps of 0.1 s at C = 2e5,
    one above 5.2e5 N s/m) against RK4 8x finer: the largest tension to 2e-4, the rainflow
    damage to 1e-3, the mean power to 2e-3. These need the dense output: at one step per
    0.1 s without it the largest tension is up to 3.5e-4 low and the damage up to 1.9e-3
    (C = 6e5, 6e6). One step of lam h = 7.7 (C = 2e5) stays stable, its power 1e-2 off."""
    from moorfat.sim import assembly

    monkeypatch.setattr(assembly, "ETD_LAMBDA_H", lam_h)
    point = chain_point.with_device(pto_damping=damping)
    waves = irregular_wave(lambda w: spectral_density(w, kind="torsethaugen", hm0=2.75, te=9.0), duration=300.0,
                           seed=5)
    etd, seen = _run(point, cylinder_hydro, waves, monkeypatch, reference=False)
    ref, _ = _run(point, cylinder_hydro, waves, monkeypatch, reference=True)
    lam = (point.device.tether_ea / point.tether_length + point.device.spring_stiffness) / damping
    assert seen["exact"] == 1.0
    # the former bound: lam h <= 0.75 and 30 tension samples per period of the floater on the chain (2 per step)
    assert seen["intervals"] < 0.6 * 3000 * max(math.ceil(0.1 * lam / 0.75), 2)
    at_bound = lam_h <= 3.0
    tolerance = {"max_tension_N": 2e-4, "min_tension_N": 2e-4, "std_tension_N": 2e-4, "damage_m3": 1e-3,
                 "mean_power_W": 2e-3} if at_bound else {"max_tension_N": 1e-3, "std_tension_N": 1e-3,
                                                        "damage_m3": 3e-3, "mean_power_W": 1.5e-2}
    for key, rel in tolerance.items():
        assert etd[key] == pytest.approx(ref[key], rel=rel), key
