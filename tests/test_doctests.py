"""The examples in the package's docstrings run (doctest), so the API reference shows
code that works and output that is the code's.

Every module of the package that is its own (not an old flat alias of a moved module,
whose doctests are its target's) is searched; the examples must exist (a count that can
fail) and every one must give the output its docstring shows.
"""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import moorfat


def _modules() -> list[str]:
    names = ["moorfat"]
    for info in pkgutil.walk_packages(moorfat.__path__, "moorfat."):
        if info.name.startswith("moorfat.examples") or info.name.endswith("__main__"):
            continue
        module = importlib.import_module(info.name)
        if module.__name__ == info.name:  # not an alias (sys.modules holds the moved module)
            names.append(info.name)
    return sorted(set(names))


def _tests() -> list[doctest.DocTest]:
    finder = doctest.DocTestFinder(exclude_empty=True)
    out = []
    for name in _modules():
        module = importlib.import_module(name)
        out += [t for t in finder.find(module, name) if t.examples and t.name.startswith(name)]
    return out


TESTS = _tests()


def test_the_docstrings_hold_examples():
    """Not an empty run: the docstrings of the counting, DEL and sea-state periods have examples."""
    names = {t.name for t in TESTS}
    for wanted in ("moorfat.fatigue.counting.rainflow_cycles", "moorfat.fatigue.counting.turning_points",
                   "moorfat.fatigue.miner.damage_equivalent_load", "moorfat.waves.periods.spectrum_periods"):
        assert wanted in names, sorted(names)


@pytest.mark.parametrize("test", TESTS, ids=[t.name for t in TESTS])
def test_docstring_example(test):
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    test.globs = {**test.globs}
    result = runner.run(test, out=lambda s: print(s, end=""))
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples of {test.name} failed (see stdout)"
