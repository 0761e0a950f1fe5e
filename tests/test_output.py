"""Tests of moorfat.output: the one plain-JSON function and its rules, atomic JSON, the commit."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pandas as pd
import pytest

from moorfat.output import NONFINITE_RULES, git_commit, plain_json, write_json

DATA = {"a": (1, np.float64(2.5), np.int64(3), np.bool_(True)), 4: {"nan": math.nan, "inf": math.inf,
                                                                     "ninf": -math.inf, "s": "x", "none": None},
        "arr": np.array([[1.0, 2.0]]), "np_nan": np.float64("nan")}


def test_plain_json_converts_containers_and_numpy_the_same_under_every_rule():
    for rule in ("null", "missing", "text"):
        out = plain_json(DATA, nonfinite=rule)
        assert out["a"] == [1, 2.5, 3, True] and [type(v) for v in out["a"]] == [int, float, int, bool]
        assert out["arr"] == [[1.0, 2.0]] and isinstance(out["arr"][0][0], float)
        assert set(out) == {"a", "4", "arr", "np_nan"} and out["4"]["s"] == "x" and out["4"]["none"] is None
        json.dumps(out)  # plain data (infinities and NaN aside)


@pytest.mark.parametrize("rule, nan, inf", [("null", None, None), ("missing", None, math.inf), ("text", "nan", math.inf)])
def test_plain_json_rules_for_non_finite_floats(rule, nan, inf):
    out = plain_json(DATA, nonfinite=rule)
    assert out["4"]["nan"] == nan and out["np_nan"] == nan  # a numpy NaN like a Python one
    assert out["4"]["inf"] == inf and out["4"]["ninf"] == (None if inf is None else -inf)
    assert plain_json(pd.NA, nonfinite=rule) == nan and plain_json(pd.NaT, nonfinite=rule) == nan


def test_the_raise_rule_names_where_the_nan_is_and_writes_infinities_as_null(tmp_path):
    assert plain_json({"x": [1.0, math.inf]}, nonfinite="raise") == {"x": [1.0, None]}
    with pytest.raises(ValueError, match=re.escape("NaN in an output at $.x[1]")):
        plain_json({"x": [1.0, np.float64("nan")]}, nonfinite="raise")
    path = write_json(tmp_path / "out.json", {"life": math.inf, "n": np.int64(2)})
    assert json.loads(path.read_text()) == {"life": None, "n": 2}
    with pytest.raises(ValueError, match="NaN in an output at"):
        write_json(tmp_path / "bad.json", {"d": math.nan})
    assert not (tmp_path / "bad.json").exists()
    with pytest.raises(ValueError, match="allowed"):
        plain_json(1.0, nonfinite="zero")
    assert NONFINITE_RULES == ("null", "missing", "raise", "text")


def test_the_record_key_json_is_the_text_rule():
    from moorfat.sim.record import _plain

    assert _plain({"t": (1, math.nan, math.inf)}) == {"t": [1, "nan", math.inf]}


def test_git_commit_is_a_short_hash_or_none():
    commit = git_commit()
    assert commit is None or re.fullmatch(r"[0-9a-f]{4,40}(\+dirty)?", commit)
