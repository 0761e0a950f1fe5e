"""Batch API: many independent time-domain records on all cores, reduced as they finish.

A batch is a sequence of :class:`RecordSpec` (device, ``[hydrodynamics]``, ``[waves]``,
simulation settings and seed: everything one ``moorfat simulate`` run needs, frozen and
picklable). :func:`simulate_batch` runs them and returns one summary row per record::

    from moorfat.studies.pool import RecordSpec, simulate_batch

    base = RecordSpec.from_file("sphere-irregular.toml")
    records = [base.with_waves(hs=hs, tp=tp).with_device(pto_damping=c)
               for hs, tp in sea_states for c in (1.25e5, 2.5e5)]
    result = simulate_batch(records)          # all cores
    result.summaries                          # pandas.DataFrame, one row per record

How it runs
-----------
* The hydrodynamic model (BEM, disk-cached, plus the radiation state-space fit) is built
  **once per distinct geometry** in the calling process by the hydro library
  (:func:`moorfat.hydro.library.hydro_model`, memoised in memory as well) and handed to every worker once, by the pool initializer; records
  only carry the key of their geometry.
* Workers are processes of a :class:`concurrent.futures.ProcessPoolExecutor` (``fork``
  start where available: no re-import, workers start in milliseconds). Each worker warms
  the numba JIT once (a one-second record) before taking records.
* At most ``max_in_flight`` tasks are queued at any time and every finished record is
  reduced to its summary row at once (its time series is dropped unless
  ``keep_timeseries``), so the memory held does not grow with the batch beyond one small
  row per record.
* A record runs exactly the code of ``moorfat simulate`` (:func:`moorfat.sim.reducers.run_record`
  on the same validated inputs), and a record is a pure function of its inputs, so its
  summary and time series are bit-identical to the command's whatever the worker, the
  number of workers or the order of the records. An exception inside a record (bad input,
  :class:`moorfat.sim.simulation.SimulationError`, a failed BEM solve) is caught and reported
  in that record's row (``error``); the batch carries on.
"""

from __future__ import annotations

import logging
import math
import multiprocessing
import os
import resource
import time
import traceback
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..hydro import library as _library
from ..hydro.radiation import HydroModel
from ..sim.record import RecordSpec
from ..sim.reducers import (ROW_META, evaluate_record, fatigue_columns, flat_row, run_record,  # noqa: F401
                            threshold_columns)
from ..sim.simulation import SimulationSettings

logger = logging.getLogger(__name__)

__all__ = ["RecordSpec", "BatchResult", "Deferred", "simulate_batch", "iter_batch", "prepare_hydro", "run_record",
           "evaluate_record", "hydro_for_spec", "default_workers", "fatigue_columns", "threshold_columns", "record_row"]



# ===================================================================== hydrodynamics
def hydro_for_spec(spec: RecordSpec) -> HydroModel:
    """Hydrodynamic model of a record: :func:`moorfat.hydro.library.hydro_model` of its operating point and BEM table.

    Memoised in this process by :meth:`RecordSpec.hydro_key`; the same call as
    ``moorfat simulate`` makes.

    Returns
    -------
    moorfat.hydro.radiation.HydroModel
    """
    return _library.hydro_model(spec.operating_point, spec.bem, key=spec.hydro_key())


def record_row(index: int, spec: RecordSpec, hydro: HydroModel | None, error: str | None = None) -> dict:
    """One record's result row (errors caught into ``row["error"]``), as every executor returns it:
    the run's keys (:data:`ROW_META`) and the :meth:`RecordResult.to_dict` of the record."""
    return _row(index, spec, hydro, error, False)[0]


def _max_rss_mb() -> float:
    """Peak resident set size of this process [MB] (``ru_maxrss`` is in kB on Linux)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _row(index: int, spec: RecordSpec, hydro: HydroModel | None, hydro_error: str | None, keep: bool):
    """Run one record into its summary row (errors caught); returns ``(row, dataset or None)``."""
    row: dict[str, Any] = {"index": index, "label": spec.label, "seed": None, "error": None}
    ds = None
    t0 = time.perf_counter()
    try:
        row["seed"] = spec.effective_seed
        if hydro is None:
            raise RuntimeError(f"hydrodynamic model failed: {hydro_error}")
        result, ds = evaluate_record(spec, hydro, dataset=keep)  # no xarray dataset unless it is kept
        row.update(result.to_dict())
    except Exception as exc:  # noqa: BLE001 - a failing record is reported, not raised
        row["error"] = f"{type(exc).__name__}: {exc}"
        logger.debug("record %d failed:\n%s", index, traceback.format_exc())
        ds = None
    row["wall_seconds"] = time.perf_counter() - t0
    row["worker_pid"] = os.getpid()
    return row, (ds if keep else None)


# ===================================================================== workers
_WORKER: dict[str, Any] = {}


def _warm_up(hydro: HydroModel) -> None:
    """Compile (or load from numba's cache) the integrator with a one-second record."""
    from ..model.devices import Device
    from ..model.environment import Environment
    from ..model.geometry import Floater
    from ..model.statics import equilibrium
    from ..sim.simulation import simulate
    from ..waves.synthesis import regular_wave

    device = Device(floater=Floater("sphere", radius=7.5), immersion=0.0, tether_length=60.0, pretension=1e6,
                    spring_stiffness=1.5e5, pto_damping=2.5e5)
    point = equilibrium(device, Environment(water_depth=60.0))
    simulate(point, hydro, regular_wave(amplitude=0.5, period=8.0), SimulationSettings(duration=1.0, dt=0.1))


def _init_worker(models: dict[str, HydroModel], errors: dict[str, str], warm: bool) -> None:
    _WORKER["models"] = models
    _WORKER["errors"] = errors
    t0 = time.perf_counter()
    if warm and models:
        try:
            _warm_up(next(iter(models.values())))
        except Exception:  # noqa: BLE001 - warm-up is an optimisation only
            logger.debug("JIT warm-up failed:\n%s", traceback.format_exc())
    _WORKER["warm_seconds"] = time.perf_counter() - t0


def _run_chunk(chunk: list[tuple[int, RecordSpec, str]], keep: bool, late: dict | None = None,
               late_errors: dict | None = None) -> tuple[list, float]:
    """Run a chunk in a worker; ``late``/``late_errors``: models (errors) of the chunk's
    geometries made after the pool started (:class:`Deferred`), sent with the chunk."""
    models, errors = _WORKER["models"], _WORKER["errors"]
    if late:
        models.update(late)
    if late_errors:
        errors.update(late_errors)
    out = [_row(i, spec, models.get(key), errors.get(key), keep) for i, spec, key in chunk]
    return out, _max_rss_mb()


def _failed_rows(chunk: list, text: str) -> list:
    return [({"index": i, "label": spec.label, "seed": None, "error": text, "wall_seconds": math.nan,
              "worker_pid": None}, None) for i, spec, _ in chunk]


#: Times a broken worker pool (a worker killed by the OS, e.g. out of memory) is restarted.
MAX_POOL_RESTARTS = 3


#: Records given to a worker, as one task, before the parent blocks in a deferred
#: geometry's solve (longer than a solve at about 24 records/s on one core). All workers
#: but one run beside the solves, which get the cores left (:func:`_solve_threads`).
QUEUE_AHEAD = 160


def _deferred_keys(models: dict) -> list[str]:
    return [k for k, m in models.items() if isinstance(m, Deferred)]


def _solve_threads(busy_workers: int) -> int:
    """Threads for a BEM solve beside ``busy_workers`` record workers: the cores they leave."""
    return max(1, (os.cpu_count() or 1) - busy_workers)


def _resolve(key: str, models: dict, errors: dict, timing: dict, threads: int | None = None) -> None:
    """Make a deferred model in this process (BEM solve or disk cache), timed into ``timing``.

    ``threads`` limits the OpenMP threads of the solve (capytaine's Green function) while
    record workers run beside it: a parallel region whose threads share a core with a
    busy worker waits for its slowest thread (measured: two threads beside one worker
    made the six solves of campaign 1 take twice as long as alone).
    """
    spec = models[key].spec
    t0 = time.perf_counter()
    try:
        if threads is None:
            models[key] = hydro_for_spec(spec)
        else:
            from threadpoolctl import threadpool_limits

            with threadpool_limits(limits=threads, user_api="openmp"):
                models[key] = hydro_for_spec(spec)
    except Exception as exc:  # noqa: BLE001 - reported in the rows of that geometry
        del models[key]
        errors[key] = f"{type(exc).__name__}: {exc}"
        logger.warning("hydrodynamic model failed for %s: %s", spec.label or spec.device.name, exc)
    timing["hydro_seconds"] = timing.get("hydro_seconds", 0.0) + time.perf_counter() - t0


def _run_pool(ctx, n_workers, models, errors, warm_up, keep, limit, tasks, carry, worker_rss, held, timing):
    """Feed ``tasks`` (and ``carry``) through one pool, at most ``limit`` in flight; yields ``(row, ds)``.

    ``models`` may hold :class:`Deferred` geometries: their chunks wait in ``held`` while
    this process makes the models one after another, all workers but one running up to
    :data:`QUEUE_AHEAD` records each of the geometries already made beside each solve, and
    the solve limited to the cores left (:func:`_solve_threads`); each model then travels
    with its chunks. Rows finished during a solve are yielded (and journaled by the
    caller) when it ends. A pool of one worker runs nothing beside the solves.

    Returns (as the generator's value) ``None`` when every task is done, else the text of
    the error that broke the pool (the chunks in flight then get error rows; chunks not
    yet submitted stay in ``carry`` / ``tasks`` / ``held``).
    """
    order = _deferred_keys(models)
    if order and len(order) == len(models):
        _resolve(order[0], models, errors, timing)  # nothing to run before the first geometry
    ready = {k: m for k, m in models.items() if not isinstance(m, Deferred)}
    initial = set(ready)
    initial_errors = set(errors)
    pool = ProcessPoolExecutor(n_workers, mp_context=ctx, initializer=_init_worker, initargs=(ready, errors, warm_up))
    pending: dict[Future, list] = {}
    broken: str | None = None

    def waiting(chunk) -> bool:
        return any(isinstance(models.get(key), Deferred) for _, _, key in chunk)

    def next_ready():
        """The next chunk whose models exist (chunks waiting for a deferred one go to ``held``)."""
        while True:
            chunk = carry.pop(0) if carry else next(tasks, None)
            if chunk is None or not waiting(chunk):
                return chunk
            held.append(chunk)

    def submit_next() -> bool:
        nonlocal broken
        chunk = next_ready()
        if chunk is None:
            return False
        late = {key: models[key] for _, _, key in chunk if key in models and key not in initial}
        late_errors = {key: errors[key] for _, _, key in chunk if key in errors and key not in initial_errors}
        try:
            pending[pool.submit(_run_chunk, chunk, keep, late, late_errors)] = chunk
        except BrokenProcessPool as exc:
            carry.insert(0, chunk)
            broken = broken or str(exc) or type(exc).__name__
            return False
        return True

    def collect(block: bool):
        """Yield the rows of finished chunks (waiting for one if ``block``); refill after the solves."""
        nonlocal broken
        if not pending:
            return
        done = wait(pending, return_when=FIRST_COMPLETED)[0] if block else [f for f in pending if f.done()]
        for fut in done:
            chunk = pending.pop(fut)
            try:
                out, rss = fut.result()
            except BrokenProcessPool as exc:
                broken = str(exc) or type(exc).__name__
                out, rss = _failed_rows(chunk, f"BrokenProcessPool: {broken}"), math.nan
            except Exception as exc:  # noqa: BLE001 - reported in the rows
                out, rss = _failed_rows(chunk, f"{type(exc).__name__}: {exc}"), math.nan
            for row, ds in out:
                pid = row["worker_pid"]
                if pid is not None and math.isfinite(rss):
                    worker_rss[pid] = max(worker_rss.get(pid, 0.0), rss)
                yield row, ds
            if broken is None and not _deferred_keys(models):
                submit_next()

    try:
        # the solves: the workers but one run records of the solved geometries beside each
        # solve, which gets the remaining cores' threads
        beside = n_workers - 1
        while broken is None and _deferred_keys(models):
            if len(pending) < beside:
                merged = []
                while len(merged) < QUEUE_AHEAD and (c := next_ready()) is not None:
                    merged.extend(c)
                if merged:
                    carry.insert(0, merged)
                    submit_next()
            busy = min(len(pending), n_workers)
            _resolve(_deferred_keys(models)[0], models, errors, timing,
                     threads=_solve_threads(busy) if busy else None)
            carry[0:0] = [c for c in held if not waiting(c)]
            held[:] = [c for c in held if waiting(c)]
            yield from collect(block=False)
        # every model made: all workers
        while broken is None and len(pending) < limit and submit_next():
            pass
        while pending:
            yield from collect(block=True)
    except BaseException:
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
    return broken


def distinct_geometries(specs: Sequence[RecordSpec]) -> tuple[list[str], dict[str, RecordSpec], dict[str, str]]:
    """Hydro key of every spec, the first spec of each distinct geometry, and invalid devices.

    Returns
    -------
    keys : list of str
        :meth:`RecordSpec.hydro_key` per spec (a placeholder for an invalid device).
    first : dict
        Key -> the first spec with it.
    errors : dict
        Placeholder key -> error text.
    """
    keys: list[str] = []
    first: dict[str, RecordSpec] = {}
    errors: dict[str, str] = {}
    for spec in specs:
        try:
            key = spec.hydro_key()
        except Exception as exc:  # noqa: BLE001 - reported in the rows of that record
            key = f"<invalid device {id(spec)}>"
            errors[key] = f"{type(exc).__name__}: {exc}"
        keys.append(key)
        if key not in errors:
            first.setdefault(key, spec)
    return keys, first, errors


@dataclass(frozen=True)
class Deferred:
    """A geometry's hydrodynamic model not made yet (``prepare_hydro(..., defer=True)``):
    :func:`iter_batch` makes it from ``spec`` while the records of the others run."""

    spec: RecordSpec


def prepare_hydro(specs: Sequence[RecordSpec], *, n_workers: int = 1, mp_context: str | None = None,
                  defer: bool = False) -> tuple[list[str], dict[str, HydroModel], dict[str, str]]:
    """One hydrodynamic model per distinct geometry of ``specs``, in this process.

    Models already memoised here are reused; the others are solved (or read from the BEM
    disk cache) one after another. Each capytaine solve already runs on every core (its
    threads): two geometries take the same 12.9 s solved in one process or in two, and
    solving them in forked pool workers can deadlock once the parent has started its
    OpenMP threads, so no process pool is used here (the dask executor solves on its own
    workers). ``n_workers`` and ``mp_context`` are accepted for the callers' symmetry.
    With ``defer`` the models not memoised here are returned as :class:`Deferred`, in the
    order their geometries first appear, for :func:`iter_batch` to make while the first
    geometries' records run (the capytaine solve leaves part of the two cores idle: two
    geometries solved beside one record process took 16.8 s and ran 350 records, against
    12.1 s alone plus 7 s for those records on both cores).

    Returns
    -------
    keys : list of str
        :meth:`RecordSpec.hydro_key` of each spec (or a placeholder for an invalid device).
    models : dict
        Key -> :class:`moorfat.hydro.radiation.HydroModel`.
    errors : dict
        Key -> error text for geometries that failed.
    """
    keys, first, errors = distinct_geometries(specs)
    if defer:
        return keys, {k: _library.memoised(k) or Deferred(s) for k, s in first.items()}, errors
    models: dict[str, HydroModel] = {k: m for k in first if (m := _library.memoised(k)) is not None}
    for k in (k for k in first if k not in models):
        try:
            models[k] = hydro_for_spec(first[k])
        except Exception as exc:  # noqa: BLE001 - reported in the rows of that geometry
            errors[k] = f"{type(exc).__name__}: {exc}"
            logger.warning("hydrodynamic model failed for %s: %s", first[k].label or first[k].device.name, exc)
    return keys, models, errors


def iter_batch(specs: Sequence[RecordSpec], *, n_workers: int, keys: list[str], models: dict[str, HydroModel],
               errors: dict[str, str], keep_timeseries: bool = False, chunk_size: int = 1,
               max_in_flight: int | None = None, mp_context: str | None = None, warm_up: bool = True,
               worker_rss: dict[int, float] | None = None, timing: dict | None = None):
    """Run records and yield ``(row, dataset or None)`` as each finishes (completion order).

    The local process-pool executor behind :func:`simulate_batch` and the study runner:
    ``n_workers == 1`` runs in this process; otherwise a ``ProcessPoolExecutor`` (restarted
    up to :data:`MAX_POOL_RESTARTS` times when a worker dies) holds at most
    ``max_in_flight`` chunks. ``row["index"]`` is the position in ``specs``.

    ``models`` values may be :class:`Deferred` (``prepare_hydro(..., defer=True)``): those
    models are made here, in this process, while the workers run the records of the
    geometries already made (``models`` and ``errors`` are completed in place;
    ``timing["hydro_seconds"]`` receives the time spent making them).
    """
    worker_rss = {} if worker_rss is None else worker_rss
    timing = {} if timing is None else timing
    if n_workers == 1:
        for i, (spec, key) in enumerate(zip(specs, keys)):
            if isinstance(models.get(key), Deferred):
                _resolve(key, models, errors, timing)
            yield _row(i, spec, models.get(key), errors.get(key), keep_timeseries)
        return
    from ..sim import integrator  # noqa: F401 - numba and the kernels imported once here, before the workers fork

    ctx = multiprocessing.get_context(mp_context or _default_context())
    limit = max_in_flight or 2 * n_workers
    tasks = ([(i, specs[i], keys[i]) for i in range(j, min(j + chunk_size, len(specs)))]
             for j in range(0, len(specs), chunk_size))
    restarts = 0
    carry: list[list] = []  # chunks taken from ``tasks`` but not yet submitted
    held: list[list] = []  # chunks waiting for a deferred model
    while True:
        broken = yield from _run_pool(ctx, n_workers, models, errors, warm_up, keep_timeseries, limit, tasks, carry,
                                      worker_rss, held, timing)
        if not broken:
            return
        restarts += 1
        logger.warning("worker pool broke (%s); %s", broken,
                    "restarting it" if restarts <= MAX_POOL_RESTARTS else "giving up on the remaining records")
        if restarts > MAX_POOL_RESTARTS:
            for chunk in [*carry, *held, *tasks]:
                yield from _failed_rows(chunk, f"not run: worker pool broke ({broken})")
            return


# ===================================================================== batch
@dataclass
class BatchResult:
    """Outcome of :func:`simulate_batch`.

    Attributes
    ----------
    summaries : pandas.DataFrame
        One row per record in input order, index ``index`` (position in the input):
        ``label``, ``seed``, ``error`` (``None`` on success, else the exception text), the
        summary values of :func:`moorfat.sim.simulation.summarize` (``mean_power_W`` [W],
        ``max_tension_N``, ``min_tension_N``, ``mean_tension_N``, ``std_tension_N`` [N],
        ``time_of_max_tension_s`` [s], ``slack_fraction`` [-], ``pretension_N`` [N],
        ``ramp_duration_s``, ``summary_start_s`` [s]), ``wall_seconds`` [s] of the record
        and ``worker_pid``.
    timeseries : list of xarray.Dataset or None, or None
        With ``keep_timeseries``: the records in input order (``None`` for failed ones).
    wall_seconds : float
        Wall time of the whole call [s] (hydrodynamics, pool start-up and all records).
    hydro_seconds : float
        Part of it spent building or loading the hydrodynamic models [s].
    n_workers : int
        Worker processes used (1 = run in the calling process).
    peak_rss_MB : float
        Upper bound of the memory held at once [MB]: peak resident set of the calling
        process plus the sum of the workers' peaks (pages shared after ``fork`` counted
        in each).
    parent_rss_MB, worker_rss_MB : float
        Peak resident set of the calling process [MB] (over its lifetime) and the largest
        of the workers' [MB].
    """

    summaries: Any
    timeseries: list | None
    wall_seconds: float
    hydro_seconds: float
    n_workers: int
    peak_rss_MB: float
    parent_rss_MB: float
    worker_rss_MB: float

    @property
    def n_failed(self) -> int:
        """Number of records whose row holds an error."""
        return int(self.summaries["error"].notna().sum())

    def records_per_second(self) -> float:
        """Records per wall second of the whole call [1/s]."""
        return len(self.summaries) / self.wall_seconds if self.wall_seconds > 0 else math.inf


def default_workers() -> int:
    """Cores available to this process (``os.sched_getaffinity`` where it exists)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


def _default_context() -> str:
    return "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"


def simulate_batch(
    records: Iterable[RecordSpec],
    *,
    n_workers: int | None = None,
    keep_timeseries: bool = False,
    chunk_size: int = 1,
    max_in_flight: int | None = None,
    on_result: Callable[[dict, Any], None] | None = None,
    mp_context: str | None = None,
    warm_up: bool = True,
) -> BatchResult:
    """Simulate many independent records on all cores and reduce them to summary rows.

    Parameters
    ----------
    records : iterable of RecordSpec
        The records (materialised into a list; each is a few hundred bytes).
    n_workers : int, optional
        Worker processes; default :func:`default_workers` (all cores). ``1`` runs the
        records one after another in the calling process (no pool).
    keep_timeseries : bool
        Also return every record's :class:`xarray.Dataset` (memory then grows with the
        batch: about 0.8 MB per 30-minute record at ``dt = 0.1`` s).
    chunk_size : int
        Records per task sent to a worker (raise it for very short records, where the
        per-task overhead of about 1 ms matters).
    max_in_flight : int, optional
        Tasks queued or running at once; default ``2 * n_workers``. Bounds the memory of
        pending results.
    on_result : callable, optional
        ``on_result(row, dataset)`` called in the calling process as each record finishes
        (completion order); ``dataset`` is ``None`` unless ``keep_timeseries``. Use it to
        stream results to disk.
    mp_context : str, optional
        Process start method; default ``"fork"`` where available, else ``"spawn"``.
    warm_up : bool
        Compile or load the JIT in each worker before it takes records.

    Returns
    -------
    BatchResult

    Notes
    -----
    A record's result depends only on its spec: it equals ``moorfat simulate`` with the
    same configuration and ``--set waves.seed=SEED``, bit for bit.
    """
    import pandas as pd

    t_start = time.perf_counter()
    specs = list(records)
    for i, spec in enumerate(specs):
        if not isinstance(spec, RecordSpec):
            raise TypeError(f"records[{i}] is {type(spec).__name__}, expected moorfat.studies.pool.RecordSpec")
    n_workers = default_workers() if n_workers is None else int(n_workers)
    if n_workers < 1:
        raise ValueError(f"n_workers = {n_workers!r}: must be >= 1")
    if chunk_size < 1:
        raise ValueError(f"chunk_size = {chunk_size!r}: must be >= 1")
    n_workers = min(n_workers, max(1, math.ceil(len(specs) / chunk_size)))

    # one hydrodynamic model per distinct geometry, built before the records run
    keys, models, errors = prepare_hydro(specs, n_workers=n_workers, mp_context=mp_context)
    hydro_seconds = time.perf_counter() - t_start
    logger.info("batch: %d records, %d geometries, %d workers", len(specs), len(models) + len(errors), n_workers)

    rows: list[dict | None] = [None] * len(specs)
    series: list | None = [None] * len(specs) if keep_timeseries else None
    worker_rss: dict[int, float] = {}
    for row, ds in iter_batch(specs, n_workers=n_workers, keys=keys, models=models, errors=errors,
                              keep_timeseries=keep_timeseries, chunk_size=chunk_size, max_in_flight=max_in_flight,
                              mp_context=mp_context, warm_up=warm_up, worker_rss=worker_rss):
        row = flat_row(row)
        rows[row["index"]] = row
        if series is not None:
            series[row["index"]] = ds
        if on_result is not None:
            on_result(row, ds)

    for i, row in enumerate(rows):
        if row is None:  # pragma: no cover - defensive: every record gets a row
            rows[i] = flat_row(_failed_rows([(i, specs[i], keys[i])], "not run")[0][0])
    frame = pd.DataFrame.from_records(rows)
    if len(frame):
        head, tail = ["label", "seed", "error"], ["wall_seconds", "worker_pid"]
        values = [c for c in frame.columns if c not in ROW_META]
        frame = frame.set_index("index")[head + values + tail]
    parent = _max_rss_mb()
    wall = time.perf_counter() - t_start
    result = BatchResult(
        summaries=frame,
        timeseries=series,
        wall_seconds=wall,
        hydro_seconds=hydro_seconds,
        n_workers=n_workers,
        peak_rss_MB=parent + sum(worker_rss.values()),
        parent_rss_MB=parent,
        worker_rss_MB=max(worker_rss.values(), default=0.0),
    )
    logger.info("batch: %d records in %.2f s (%d failed)", len(specs), wall, result.n_failed if len(frame) else 0)
    return result


def records_from_files(paths: Sequence[str | os.PathLike], overrides: list[str] | None = None) -> list[RecordSpec]:
    """One :class:`RecordSpec` per configuration file (labelled with the file name)."""
    return [RecordSpec.from_file(p, overrides, label=Path(p).stem) for p in paths]
