"""The compiled kernel against its references and against the record around it.

:func:`uncompiled_integrator` is the plain-Python twin of the compiled RK4 loop (its own
source run by the interpreter), :func:`reference_record` a record run with it (or with
the convolution reference); :func:`integrator_share` splits a record's wall time into the
compiled :func:`moorfat.sim.integrator.integrate` call and the rest, and
:func:`kernel_fraction` gives ``record_kernel_fraction``, the bare kernel over the
worker's whole record as a study's worker runs it (:func:`study_worker`:
:func:`moorfat.sim.reducers.evaluate_record` without the xarray dataset, the reducers the
spec asks for included), timed in the same calls. :mod:`moorfat.bench.benchmark` re-exports them.
"""

from __future__ import annotations

import contextlib
import math
import statistics
import time
import types
from collections.abc import Callable, Iterator
from typing import Any

from ..sim import integrator
from ..studies.pool import RecordSpec, run_record

__all__ = ["uncompiled_integrator", "integrator_share", "kernel_fraction", "reference_record", "timed_calls",
           "study_worker"]


def study_worker(spec: RecordSpec, hydro: Any) -> Any:
    """One record as a study's worker evaluates it (:func:`moorfat.studies.pool.record_row`):
    :func:`moorfat.sim.reducers.evaluate_record` with ``dataset=False`` (the record's arrays,
    the summary and the reducers of ``spec``; no xarray dataset) and the result's store row."""
    from ..sim.reducers import evaluate_record

    result, _ = evaluate_record(spec, hydro, dataset=False)
    return result.to_dict()


def timed_calls(fn: Callable[[], Any], repeats: int = 1) -> tuple[list[float], Any]:
    """Wall times [s] of ``repeats`` calls of ``fn`` and the last result."""
    times, result = [], None
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return times, result


def uncompiled_integrator() -> dict[str, Any]:
    """Plain-Python twins of the compiled functions of :mod:`moorfat.sim.integrator`.

    Every numba dispatcher in the module's namespace (``integrate`` and the model and event
    helpers it imports from :mod:`moorfat.sim.dynamics` and :mod:`moorfat.sim.tracking`:
    ``derivative``, ``forces``, ``track_turning_point`` ...) is replaced by its Python source
    (``py_func``) bound to a copy of the module's globals, so that the uncompiled
    ``integrate`` calls the uncompiled helpers: the
    same loops, the same physics and the same arithmetic, run by the interpreter on NumPy
    arrays. It follows any change of the compiled code by construction.

    Returns
    -------
    dict
        Name -> plain function (and the module's other globals).
    """
    from numba.core.registry import CPUDispatcher

    env: dict[str, Any] = dict(vars(integrator))
    for name, obj in list(env.items()):
        if isinstance(obj, CPUDispatcher):
            f = obj.py_func
            env[name] = types.FunctionType(f.__code__, env, name, f.__defaults__, f.__closure__)
    return env


def integrator_share(spec: RecordSpec, hydro: Any, repeats: int = 5, *,
                     worker: Callable[[RecordSpec, Any], Any] = run_record) -> dict:
    """Split the wall time of a record into the compiled RK4 loop and everything else.

    Each call of ``worker(spec, hydro)`` is timed whole and the compiled
    :func:`moorfat.sim.integrator.integrate` call inside it on its own (the same record,
    side by side); the share is the ratio of the best of each. Wall time and this thread's
    CPU time are both taken (on a shared machine the wall time of a call includes the time
    the thread waited for a core; its CPU time does not).

    Parameters
    ----------
    spec : RecordSpec
    hydro : moorfat.hydro.radiation.HydroModel
    repeats : int
        Calls timed.
    worker : callable
        :func:`moorfat.studies.pool.run_record` (the record) or :func:`study_worker` (the
        record and its reducers, as a study's worker runs it).

    Returns
    -------
    dict
        ``record_seconds``, ``integrate_seconds`` [s] (best of ``repeats``),
        ``integrate_share`` [-] (their ratio), ``record_seconds_all`` and
        ``integrate_seconds_all`` [s] (every call), and the same CPU times
        ``record_cpu_seconds_all``, ``integrate_cpu_seconds_all`` [s].
    """
    compiled = integrator.integrate
    spent: list[float] = []
    spent_cpu: list[float] = []

    def timed(*args: Any) -> Any:
        t0, c0 = time.perf_counter(), time.thread_time()
        try:
            return compiled(*args)
        finally:
            spent.append(time.perf_counter() - t0)
            spent_cpu.append(time.thread_time() - c0)

    total_cpu: list[float] = []

    def call() -> Any:
        c0 = time.thread_time()
        try:
            return worker(spec, hydro)
        finally:
            total_cpu.append(time.thread_time() - c0)

    integrator.integrate = timed
    try:
        total, _ = timed_calls(call, repeats=repeats)
    finally:
        integrator.integrate = compiled
    if not spent:
        return {"record_seconds": min(total), "integrate_seconds": None, "integrate_share": None,
                "record_seconds_all": total, "integrate_seconds_all": []}
    return {"record_seconds": min(total), "integrate_seconds": min(spent), "integrate_share": min(spent) / min(total),
            "record_seconds_all": total, "integrate_seconds_all": spent,
            "record_cpu_seconds_all": total_cpu, "integrate_cpu_seconds_all": spent_cpu}


def kernel_fraction(spec: RecordSpec, hydro: Any, repeats: int = 5) -> dict:
    """``record_kernel_fraction``: the bare kernel's time over the worker's record time.

    The bare kernel is the compiled :func:`moorfat.sim.integrator.integrate` call of one
    record (its forcing built, no output assembled); the worker's record is
    :func:`study_worker` of the same spec (waves, forcing, the kernel, the record's arrays
    and summary, the reducers the spec asks for: with fatigue components the rainflow
    count and damage, as a study's worker computes them, and the store row). Both are
    timed in the same calls (:func:`integrator_share`).

    Returns
    -------
    dict
        ``record_kernel_fraction`` [-] (best kernel / best worker record),
        ``record_kernel_fraction_median`` [-] (median of the per-call ratios),
        ``worker_record_seconds``, ``kernel_seconds`` [s] (best), ``worker_rest_seconds``
        [s] (their difference: waves, forcing, arrays, summary, reducers, row), and in CPU
        time of the thread ``record_kernel_fraction_cpu`` [-] (best over best),
        ``record_kernel_fraction_cpu_median`` [-], ``worker_record_cpu_seconds``,
        ``kernel_cpu_seconds`` [s] (best).
    """
    share = integrator_share(spec, hydro, repeats=repeats, worker=study_worker)
    if share["integrate_share"] is None:
        return {"record_kernel_fraction": None}
    ratios = [k / r for k, r in zip(share["integrate_seconds_all"], share["record_seconds_all"])]
    cpu_k, cpu_r = share["integrate_cpu_seconds_all"], share["record_cpu_seconds_all"]
    return {"record_kernel_fraction": share["integrate_share"],
            "record_kernel_fraction_median": statistics.median(ratios),
            "worker_record_seconds": share["record_seconds"], "kernel_seconds": share["integrate_seconds"],
            "worker_rest_seconds": share["record_seconds"] - share["integrate_seconds"],
            "record_kernel_fraction_cpu": min(cpu_k) / min(cpu_r) if min(cpu_r) > 0 else None,
            "record_kernel_fraction_cpu_median": statistics.median([k / r for k, r in zip(cpu_k, cpu_r) if r > 0]
                                                                   or [math.nan]),
            "worker_record_cpu_seconds": min(cpu_r), "kernel_cpu_seconds": min(cpu_k)}


@contextlib.contextmanager
def _plain_python_integrator() -> Iterator[None]:
    """Run :func:`moorfat.sim.simulation.simulate` with the uncompiled integrator inside."""
    compiled = integrator.integrate
    integrator.integrate = uncompiled_integrator()["integrate"]
    try:
        yield
    finally:
        integrator.integrate = compiled


def reference_record(spec: RecordSpec, hydro: Any, *, method: str = "state_space") -> Any:
    """Run a record with a straightforward NumPy/Python integrator (wave synthesis, outputs included).

    Parameters
    ----------
    spec : moorfat.studies.pool.RecordSpec
    hydro : moorfat.hydro.radiation.HydroModel
    method : str
        ``"state_space"``: the record of :func:`moorfat.studies.pool.run_record` with the compiled
        RK4 loop replaced by its own source run uncompiled (:func:`uncompiled_integrator`:
        same model, plain loops); ``"convolution"``: the radiation memory by direct
        convolution of the kernel (:func:`moorfat.sim.reference_integrator.integrate_convolution`, the
        package's own reference; slightly different radiation model).

    Returns
    -------
    xarray.Dataset
        The record (summary in ``attrs["summary"]``).
    """
    if method == "state_space":
        with _plain_python_integrator():
            return run_record(spec, hydro)
    if method == "convolution":
        return run_record(spec.with_settings(radiation="convolution"), hydro)
    raise ValueError(f"method = {method!r}: allowed state_space, convolution")
