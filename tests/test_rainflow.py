"""The compiled rainflow count (moorfat.fatigue.rainflow) against the ``rainflow`` package.

The package (ASTM E1049-85 5.4.4) is the reference: the compiled count must give its
cycles exactly -- the same ranges, means and counts in the same order, so every sum over
them (the Miner damage, the DEL) is the package's bit for bit -- on the standard's example,
on degenerate series and on generated histories.
"""

from __future__ import annotations

import numpy as np
import pytest
import rainflow
from hypothesis import given
from hypothesis import strategies as st

from generated import profile
from moorfat.fatigue import counting
from moorfat.fatigue.curves import make_component
from moorfat.fatigue.miner import damage_equivalent_load, miner_sum
from moorfat.fatigue.rainflow import extract_cycles, history_cycles


def _reference(series) -> list[tuple[float, float, float, int, int]]:
    """``rainflow.extract_cycles`` as plain tuples (range, mean, count, start, end)."""
    return [(float(r), float(m), float(c), int(i), int(j)) for r, m, c, i, j in rainflow.extract_cycles(list(series))]


def _compiled(series) -> list[tuple[float, float, float, int, int]]:
    r, m, c, i, j = extract_cycles(np.asarray(series, dtype=float))
    return [(float(a), float(b), float(k), int(p), int(q)) for a, b, k, p, q in zip(r, m, c, i, j)]


def _same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def test_astm_e1049_example_cycle_by_cycle():
    # ASTM E1049-85 (2011) figure 6 / table 4: the example history and its cycles, in the
    # package's order (half cycles of the starting point and of the residue included)
    series = [-2, 1, -3, 5, -1, 3, -4, 4, -2]
    expected = _reference(series)
    assert _compiled(series) == expected
    table: dict[float, float] = {}
    for r, _, c, _, _ in _compiled(series):
        table[r] = table.get(r, 0.0) + c
    assert table == {3.0: 0.5, 4.0: 1.5, 6.0: 0.5, 8.0: 1.0, 9.0: 0.5}
    cyc = counting.rainflow_cycles(series)
    assert list(cyc.columns) == ["range", "mean", "count"]
    assert [tuple(row) for row in cyc.itertuples(index=False)] == [e[:3] for e in expected]


@pytest.mark.parametrize("series", [[], [1.0], [1.0, 1.0], [1.0, 2.0], [2.0, 1.0], [1.0, 1.0, 1.0],
                                    [0.0, 0.0, 1.0, 1.0, 0.0], [0.0, 1.0, 1.0, 0.0, 0.0, 2.0],
                                    [3.0, 3.0, 3.0, 1.0], [0.0, 1.0, 0.0, 1.0, 0.0, 1.0]])
def test_degenerate_series(series):
    # short series, plateaus at the start, the end and at reversals: the package's reversal
    # rule (first and last points kept, repeats skipped) taken as it is
    assert _compiled(series) == _reference(series)


_values = st.floats(min_value=-1e7, max_value=1e7, allow_nan=False, allow_infinity=False)


@profile(max_examples=300)
@given(st.lists(st.one_of(_values, st.integers(-3, 3).map(float)), max_size=120))
def test_generated_series_match_the_package(series):
    # any series (repeats, plateaus and ties between ranges included), then its turning
    # points as the counting layer passes them: the package's cycles exactly
    assert _compiled(series) == _reference(series)
    tp = counting.turning_points(series)
    assert _compiled(tp) == _reference(tp)


@profile(max_examples=100)
@given(st.integers(0, 2**32 - 1), st.integers(3, 3000), st.sampled_from([0.0, 1e5, 1e6]))
def test_generated_tension_histories_damage_bit_for_bit(seed, n, mean):
    # tension-like histories (a random walk around a mean tension, values rounded so that
    # ranges tie): the cycles, the Miner damage and the DEL of the compiled count equal
    # those of the package's cycles bit for bit
    rng = np.random.default_rng(seed)
    x = mean + np.round(np.cumsum(rng.normal(scale=3e4, size=n)), -3)
    tp = counting.turning_points(x)
    ref = np.array([c[:3] for c in rainflow.extract_cycles(tp)], dtype=float).reshape(-1, 3)
    r, m, c = counting.rainflow_arrays(x)
    assert _same_bits(r, ref[:, 0]) and _same_bits(m, ref[:, 1]) and _same_bits(c, ref[:, 2])
    chain = make_component(curve="dnv-studless-chain", diameter=0.076, grade="R4")
    d_ref = miner_sum(ref[:, 0], ref[:, 2], curve=chain, means=ref[:, 1])
    assert miner_sum(r, c, curve=chain, means=m) == d_ref
    if r.size:
        assert damage_equivalent_load(r, c, m=3.0, n_ref=1800.0) == damage_equivalent_load(ref[:, 0], ref[:, 2],
                                                                                            m=3.0, n_ref=1800.0)
    cyc = counting.rainflow_cycles(x)
    assert _same_bits(cyc["range"].to_numpy(), ref[:, 0]) and _same_bits(cyc["count"].to_numpy(), ref[:, 2])


@profile(max_examples=300)
@given(st.lists(st.one_of(_values, st.integers(-3, 3).map(float)), max_size=120))
def test_compiled_turning_points_and_count_of_a_history(series):
    # the history's turning points taken in the compiled call (plateaus collapsed, the
    # first and last points kept) are turning_points' and the cycles those of its output
    x = np.asarray(series, dtype=float)
    from moorfat.fatigue.rainflow import _turning_points

    assert _same_bits(_turning_points(x), counting.turning_points(x))
    ref = _reference(counting.turning_points(x))
    r, m, c = history_cycles(x)
    assert [(float(a), float(b), float(k)) for a, b, k in zip(r, m, c)] == [e[:3] for e in ref]


def test_non_finite_history_is_refused_as_before():
    with pytest.raises(counting.InputError, match="NaN or infinite"):
        counting.rainflow_arrays([0.0, np.nan, 1.0])
    with pytest.raises(counting.InputError, match="NaN or infinite"):
        counting.turning_points([0.0, np.inf, 1.0])
    assert counting.rainflow_arrays([np.nan])[0].size == 0  # one point: no cycle, as turning_points gives it
