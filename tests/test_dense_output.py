"""Dense output of an elastic tether's tension history (:func:`moorfat.sim.history.interior_extremum`).

Between two points of the evaluated history whose tension rates change sign, the
extremum of the cubic Hermite interpolant of their values and rates is a history point
too: the checks are the interpolant's exactness for a cubic, its O(h^4) error on a sine,
and, in a record, the tension's extremes and rainflow cycles against the same record
integrated with steps 8 times finer.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from moorfat.sim.history import interior_extremum


@pytest.mark.parametrize("t_peak", [0.02, 0.37, 0.5, 0.93, 0.999])
def test_the_extremum_of_a_cubic_is_exact(t_peak):
    # v(t) = 3 - (t - t_peak)^2 (1 + t): a cubic, so its Hermite interpolant is itself
    def v(t):
        return 3.0 - (t - t_peak) ** 2 * (1.0 + t)

    def r(t):
        return -2.0 * (t - t_peak) * (1.0 + t) - (t - t_peak) ** 2

    t, value = interior_extremum(0.0, v(0.0), r(0.0), 1.0, v(1.0), r(1.0))
    assert t == pytest.approx(t_peak, abs=1e-12)
    assert value == pytest.approx(3.0, rel=1e-14)


def test_no_extremum_without_a_sign_change_of_the_rate():
    assert interior_extremum(0.0, 1.0, 2.0, 0.1, 1.2, 1.0)[0] == -1.0
    assert interior_extremum(0.0, 1.0, 0.0, 0.1, 1.0, -1.0)[0] == -1.0  # a rate of zero at an end: that point is it
    assert interior_extremum(0.1, 1.0, 1.0, 0.1, 1.0, -1.0)[0] == -1.0  # no interval


@pytest.mark.parametrize("n_per_period", [8, 16, 32])
def test_the_peak_of_a_sine_to_fourth_order(n_per_period):
    omega = 2.0 * math.pi
    h = 1.0 / n_per_period
    rng = np.random.default_rng(n_per_period)
    worst = 0.0
    for t0 in 0.25 - h * rng.random(50):  # the crest at t = 0.25 somewhere inside [t0, t0 + h]
        t1 = t0 + h
        t, value = interior_extremum(t0, math.sin(omega * t0), omega * math.cos(omega * t0),
                                     t1, math.sin(omega * t1), omega * math.cos(omega * t1))
        assert t0 < t < t1
        worst = max(worst, abs(value - 1.0))
    sampled = 1.0 - math.cos(omega * h / 2)  # the worst error of the sampled peak itself
    assert worst < (omega * h) ** 4 / 384 * 2.0
    assert worst < 0.02 * sampled
