"""Tide cases: the stops stay in the power unit (model.md section 8, "Tide and the end stops").

The floater's rise ``u = (F_p' - F_p) / K`` pulls the translator up by ``u``, so the free
travel becomes ``up - u`` to the upper stop and ``down + u`` to the lower one, whatever way
the device gives its stroke limits.
"""

from __future__ import annotations

import numpy as np
import pytest

from moorfat.inputs.config import build_device
from moorfat.model.environment import Environment
from moorfat.errors import InputError
from moorfat.sim.simulation import SimulationSettings, simulate
from moorfat.waves.spectra import closest_tp, spectrum_periods
from moorfat.model.statics import equilibrium
from moorfat.model.tide import TideCase, check_tide_cases, tide_operating_points, with_mean_level_reference
from moorfat.waves import regular_wave

from conftest import CYLINDER

STOPS = {
    "stroke_total": {"stroke_total": 2.5},
    "stroke_up_down": {"stroke_up": 1.5, "stroke_down": 1.0},
    # travel F_p/K - 2 h_stop - h_stator = 5.556 - 0.3 - 2.756 = 2.5 m at the mean level
    "stator_height": {"stator_height": 1.0e6 / 1.8e5 - 0.3 - 2.5, "end_stop_height": 0.15},
}


WATER = Environment(water_depth=CYLINDER["water_depth"])


def device(stops: dict):
    return build_device({**CYLINDER, "end_stop_law": "spring_damper", **stops})


def at_level(dev, level: float, pretension: float | None = None):
    return equilibrium(dev, WATER.at_level(level), pretension=pretension)


@pytest.mark.parametrize("name", sorted(STOPS))
@pytest.mark.parametrize("level", [-0.8, 0.8])
def test_stops_stay_in_the_power_unit(name, level):
    dev = device(STOPS[name])
    lower, upper = dev.stroke_limits
    up, down = upper, -lower
    op = at_level(dev, level)
    u = (op.pretension - dev.pretension) / dev.spring_stiffness
    assert abs(u) > 0.7  # the floater follows most of the 0.8 m level change
    assert op.static_stroke == pytest.approx(u, rel=1e-12)
    lo_new, up_new = op.stroke_limits
    assert up_new == pytest.approx(up - u, rel=1e-9)
    assert -lo_new == pytest.approx(down + u, rel=1e-9)
    # the travel between the stops is geometry: unchanged (stator_height is not recomputed
    # from the new pretension)
    assert up_new - lo_new == pytest.approx(up + down, rel=1e-12)
    assert (op.stroke_up, op.stroke_down) == (pytest.approx(up - u, rel=1e-12), pytest.approx(down + u, rel=1e-12))
    # the device is never rewritten: the point holds the hardware as it was
    assert op.device is dev and op.environment.level == level


@pytest.mark.parametrize("name", sorted(STOPS))
def test_mean_level_point_is_the_design_point(name):
    dev = device(STOPS[name])
    op = at_level(dev, 0.0)
    assert op.at_design_point and op.static_stroke == 0.0 and op.pretension == dev.pretension
    assert op.stroke_limits == dev.stroke_limits  # bit for bit
    assert op.tether_length == dev.tether_length and op.nominal_immersion == dev.immersion
    d = op.device_dict()
    assert (d["stroke_total"], d["stator_height"]) == (dev.stroke_total, dev.stator_height)
    assert d["water_depth"] == WATER.water_depth and d["mass"] == dev.mass


def test_device_dict_at_a_tide_level_holds_the_point():
    """Away from the mean level the record's device dict is the device as the simulator sees it."""
    dev = device(STOPS["stator_height"])
    op = at_level(dev, 0.8)
    d = op.device_dict()
    assert d["water_depth"] == WATER.water_depth + 0.8 and d["pretension"] == op.pretension
    assert d["tether_length"] == op.tether_length and d["equilibrium_immersion"] == op.immersion
    assert (d["stroke_up"], d["stroke_down"], d["stroke_total"], d["stator_height"]) == \
        (op.stroke_up, op.stroke_down, None, None)
    assert d["mass"] == d["rigid_mass"] == op.mass
    # the simulated immersion balances the buoyancy at the new pretension
    fl = dev.floater
    assert WATER.rho * WATER.g * fl.submerged_volume(op.immersion) == pytest.approx(
        op.mass * WATER.g + op.pretension, rel=1e-10)


def test_pretension_override_gets_the_same_stop_geometry():
    dev = device(STOPS["stroke_total"])
    cases = [TideCase(-0.8, 0.5), TideCase(0.8, 0.5)]
    pairs = tide_operating_points(dev, WATER, cases, pretensions=[0.855e6, 1.145e6])
    base = at_level(dev, 0.0)
    for (case, op), fp in zip(pairs, (0.855e6, 1.145e6)):
        assert op.pretension == fp
        # floater rise from the geometry: level minus the immersion change
        u = case.level - (op.immersion - base.immersion)
        lo, up = op.stroke_limits
        assert up == pytest.approx(1.25 - u, rel=1e-9) and -lo == pytest.approx(1.25 + u, rel=1e-9)


def test_static_position_past_a_stop_runs_and_warns(caplog):
    dev = device({"stroke_up": 0.5, "stroke_down": 2.0})
    with caplog.at_level("WARNING", logger="moorfat.model.tide"):
        (_, op), = tide_operating_points(dev, WATER, [TideCase(0.8, 1.0)])
    lo, up = op.stroke_limits
    assert up < 0 < -lo  # the translator rests past the upper stop
    assert "rests on it" in caplog.text and "upper" in caplog.text


def test_reference_cases_and_mean_level():
    cases = check_tide_cases([(-0.8, 0.5), (0.8, 0.5)])
    with_ref = with_mean_level_reference(cases)
    assert [c.level for c in with_ref] == [-0.8, 0.0, 0.8]
    assert [c.reference for c in with_ref] == [False, True, False]
    assert with_mean_level_reference(with_ref) == with_ref
    with pytest.raises(InputError, match="total 1"):
        check_tide_cases([(0.0, 0.0)])


def test_regular_waves_hit_the_near_stop_more_often(cylinder_hydro):
    """At high tide the translator sits closer to the upper stop: more upper hits; at low tide the lower."""
    dev = device({"stroke_total": 2.5, "pto_damping": 2.4e6})
    waves = regular_wave(amplitude=1.6, period=9.0)
    settings = SimulationSettings(duration=300.0, dt=0.05)
    hits = {}
    for level in (-0.8, 0.0, 0.8):
        # the mean-level BEM is used at every level here: the test is about where the stops are
        s = simulate(at_level(dev, level), cylinder_hydro, waves, settings).attrs["summary"]
        import json

        summary = json.loads(s)
        hits[level] = (summary["end_stop_hits_upper"], summary["end_stop_hits_lower"])
    up_hi, lo_hi = hits[0.8]
    up_lo, lo_lo = hits[-0.8]
    assert up_hi > lo_hi and up_hi > 0
    assert lo_lo > up_lo and lo_lo > 0
    assert sum(hits[0.0]) < up_hi + lo_hi  # the mean level sits in the middle of the travel


# ------------------------------------------------------------- Te -> Tp clipped
def test_moments_clipped_against_a_brute_force_scan():
    kind = "torsethaugen"
    # reachable: exact inversion
    tp, te = closest_tp(te=9.0, hm0=2.0, kind=kind)
    assert te == pytest.approx(9.0, abs=1e-6)
    # out of reach (a low, long-period sea: the wind-sea peak keeps Te short)
    target = 14.0
    tp, te = closest_tp(te=target, hm0=0.75, kind=kind)
    grid = np.arange(1.0, 30.0 + 1e-9, 0.01)
    scan = np.array([spectrum_periods(kind=kind, hm0=0.75, tp=t)["te"] for t in grid])
    best = np.min(np.abs(scan - target))
    assert abs(te - target) <= best + 1e-6
    assert abs(te - target) > 1e-3  # really clipped
    assert 1.0 <= tp <= 30.0
    assert spectrum_periods(kind=kind, hm0=0.75, tp=tp)["te"] == pytest.approx(te, abs=1e-12)


@pytest.mark.slow
def test_douro_torsethaugen_moments_clipped_runs_every_cell():
    from moorfat.waves.scatter import load_scatter_table, sea_states

    table = load_scatter_table("douro")
    with pytest.raises(InputError, match="moments-clipped"):
        sea_states(table, kind="torsethaugen", tp_method="moments")
    pairs = sea_states(table, kind="torsethaugen", tp_method="moments-clipped")
    assert len(pairs) == 47
    n_clipped = 0
    for ss, cell in pairs:
        te = ss.periods()["te"]
        try:
            from moorfat.waves.spectra import peak_period

            peak_period(kind="torsethaugen", hm0=cell.hm0, te=cell.period)
            assert te == pytest.approx(cell.period, abs=1e-6)
        except InputError:
            n_clipped += 1
            grid = np.arange(1.0, 30.0 + 1e-9, 0.05)
            scan = np.array([spectrum_periods(kind="torsethaugen", hm0=cell.hm0, tp=t)["te"] for t in grid])
            assert abs(te - cell.period) <= np.min(np.abs(scan - cell.period)) + 1e-6
    assert n_clipped >= 1
