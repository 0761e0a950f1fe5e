"""The old flat module names of moorfat, kept importable for one release.

Before the package's folders followed the pipeline, every stage was a module at the top
level (``moorfat.batch``, ``moorfat.config``, ``moorfat.hydrodynamics``, ...). Each old
name now resolves to the module it moved to: ``import moorfat.batch`` returns
:mod:`moorfat.studies.pool` itself (one module object under two names, so
``moorfat.batch.simulate_batch is moorfat.studies.pool.simulate_batch``). One finder on
``sys.meta_path`` does it, so the package's folder shows only the modules it has.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import sys
import types

#: old top-level name -> the module it moved to (under ``moorfat.``)
MOVED: dict[str, str] = {
    "batch": "studies.pool",
    "bem_capytaine": "hydro.io_capytaine",
    "bem_engine": "hydro.engine",
    "bem_files": "hydro.io",
    "bem_mesh": "hydro.mesh",
    "bem_nemoh": "hydro.io_nemoh",
    "bem_wamit": "hydro.io_wamit",
    "benchmark": "bench.benchmark",
    "benchmark_moordyn": "bench.moordyn",
    "benchmark_report": "bench.report",
    "benchmark_studies": "bench.campaigns",
    "budget": "inputs.budget",
    "config": "inputs.config",
    "control": "sim.control",
    "counting": "fatigue.counting",
    "curves": "fatigue.curves",
    "devices": "model.devices",
    "drift": "sim.drift",
    "dynamics": "sim.dynamics",
    "environment": "model.environment",
    "extreme_value": "extremes.distributions",
    "extremes_verdict": "extremes.verdict",
    "frequency_domain": "sim.frequency_domain",
    "geometry": "model.geometry",
    "hydrodynamics": "hydro.bem",
    "integrator": "sim.integrator",
    "line_properties": "lines.materials",
    "load_bands": "fatigue.load_bands",
    "long_term": "extremes.long_term",
    "moordyn_coupling": "sim.moordyn",
    "moordyn_line": "lines.moordyn",
    "plotting": "report.plots",
    "radiation": "hydro.radiation",
    "record": "sim.record",
    "reducers": "sim.reducers",
    "reference_integrator": "sim.reference_integrator",
    "simulation": "sim.simulation",
    "site_fatigue": "studies.site_fatigue",
    "sites": "waves.scatter",
    "snatch_extremes": "extremes.snatch",
    "spectra": "waves.spectra",
    "spectral_fatigue": "fatigue.spectral",
    "statics": "model.statics",
    "tide": "model.tide",
    "timeseries": "sim.timeseries",
    "tracking": "sim.tracking",
    "uls": "extremes.uls",
    "validation": "inputs.validation",
    "verification": "studies.verification",
}


class _Alias(importlib.abc.Loader):
    """Loads an old name as the moved module itself (the target module is left untouched)."""

    def __init__(self, target: str) -> None:
        self.target = target

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> None:
        return None  # a placeholder module; exec_module replaces it

    def exec_module(self, module: types.ModuleType) -> None:
        # the import system returns what sys.modules holds under the name after this call
        sys.modules[module.__name__] = importlib.import_module(self.target)


class MovedFinder(importlib.abc.MetaPathFinder):
    """Finds ``moorfat.<old name>`` and hands out the moved module (:data:`MOVED`)."""

    def find_spec(self, fullname: str, path=None, target=None) -> importlib.machinery.ModuleSpec | None:
        """The spec of an old name (``moorfat.batch``), or None for any other module.

        Parameters
        ----------
        fullname : str
            The dotted module name being imported.
        path, target
            Unused (the ``importlib.abc.MetaPathFinder`` protocol).
        """
        package, _, name = fullname.rpartition(".")
        if package != "moorfat" or name not in MOVED:
            return None
        return importlib.machinery.ModuleSpec(fullname, _Alias(f"moorfat.{MOVED[name]}"))


def install() -> None:
    """Put the finder on ``sys.meta_path`` once (called by ``moorfat/__init__``)."""
    if not any(isinstance(f, MovedFinder) for f in sys.meta_path):
        sys.meta_path.append(MovedFinder())
