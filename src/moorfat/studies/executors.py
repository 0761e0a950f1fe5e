"""Executors: where the records run, behind one small interface.

An executor prepares the hydrodynamic models of a set of records (one per distinct
geometry; the dask executor solves them on its workers) and maps records to their result rows,
yielding each row as it finishes::

    with executor_for("local", n_workers=2) as ex:
        keys, models, errors = ex.prepare_hydro(specs)
        for row in ex.map(specs, keys=keys, models=models, errors=errors):
            ...   # row["index"] is the position in specs

:class:`LocalExecutor` is the process pool of :func:`moorfat.studies.pool.iter_batch` (fork start,
restarts when a worker dies); :class:`DaskExecutor` runs on a ``dask.distributed`` cluster:
a ``LocalCluster`` of ``n_workers`` processes or an existing scheduler. Both call the
same worker function (:func:`moorfat.studies.pool.record_row`, which runs
:func:`moorfat.studies.pool.evaluate_record`), and a record's row is a
pure function of its spec, so the two give identical tables.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator, Sequence
from typing import Any, Protocol

from .pool import default_workers, iter_batch, prepare_hydro
from ..errors import InputError
from ..sim.record import RecordSpec

logger = logging.getLogger(__name__)

__all__ = ["Executor", "LocalExecutor", "DaskExecutor", "OnDemand", "executor_for", "EXECUTORS"]

EXECUTORS = ("local", "dask")


class Executor(Protocol):
    """What the study runner needs of an executor."""

    n_workers: int

    def prepare_hydro(self, specs: Sequence[RecordSpec]) -> tuple[list[str], dict, dict[str, str]]:
        """Hydro key per spec, models by key, errors by key."""

    def map(self, specs: Sequence[RecordSpec], *, keys: list[str], models: dict, errors: dict[str, str]
            ) -> Iterator[dict]:
        """Result rows as records finish (``row["index"]`` = position in ``specs``)."""


class LocalExecutor:
    """Process pool on this machine (``n_workers`` processes; 1 = in this process).

    ``hydro_seconds`` [s]: time its last :meth:`map` spent solving deferred geometries
    (overlapping the records).
    """

    hydro_seconds: float = 0.0

    def __init__(self, n_workers: int | None = None) -> None:
        self.n_workers = default_workers() if n_workers is None else int(n_workers)
        if self.n_workers < 1:
            raise InputError("must be >= 1", key="--workers", value=n_workers)

    def __enter__(self) -> "LocalExecutor":
        return self

    def __exit__(self, *exc: Any) -> None:
        return None

    def prepare_hydro(self, specs: Sequence[RecordSpec]):
        """Models memoised here; with more than one worker the others are :class:`moorfat.studies.pool.Deferred`:
        :meth:`map` solves them in this process while the workers run the records of the
        geometries already solved (the time goes to :attr:`hydro_seconds`)."""
        self.hydro_seconds = 0.0
        return prepare_hydro(specs, n_workers=self.n_workers, defer=self.n_workers > 1)

    def map(self, specs, *, keys, models, errors):
        """See :meth:`Executor.map`: the records on the process pool, deferred geometries solved here."""
        n = max(1, min(self.n_workers, len(specs)))
        timing: dict = {}
        try:
            for row, _ in iter_batch(specs, n_workers=n, keys=keys, models=models, errors=errors, timing=timing):
                yield row
        finally:
            self.hydro_seconds += timing.get("hydro_seconds", 0.0)


def _dask_row(index: int, spec: RecordSpec, hydro: Any, error: str | None) -> dict:
    from .pool import record_row

    return record_row(index, spec, hydro, error)


def _dask_hydro(spec: RecordSpec):
    from .pool import hydro_for_spec

    return hydro_for_spec(spec)


class DaskExecutor:
    """A ``dask.distributed`` cluster: a new ``LocalCluster`` or an existing scheduler.

    Parameters
    ----------
    n_workers : int, optional
        Worker processes of the ``LocalCluster`` (one thread each); default all cores.
    scheduler : str, optional
        Address of a running scheduler (``tcp://HOST:PORT``); no cluster is started.
    """

    def __init__(self, n_workers: int | None = None, scheduler: str | None = None) -> None:
        self.n_workers = default_workers() if n_workers is None else int(n_workers)
        self.scheduler = scheduler
        self._client = self._cluster = None

    def __enter__(self) -> "DaskExecutor":
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError as exc:  # pragma: no cover - dask is a dependency
            raise InputError("needs dask.distributed (pip install 'dask[distributed]')", key="--executor",
                             value="dask") from exc
        if self.scheduler:
            try:
                self._client = Client(self.scheduler, timeout=30)
            except OSError as exc:
                raise InputError(f"cannot reach the dask scheduler ({exc})", key="--scheduler",
                                 value=self.scheduler) from exc
            self.n_workers = max(1, len(self._client.scheduler_info().get("workers", {})))
        else:
            self._cluster = LocalCluster(n_workers=self.n_workers, threads_per_worker=1, processes=True,
                                         dashboard_address=None)
            self._client = Client(self._cluster)
        return self

    def __exit__(self, *exc: Any) -> None:
        if self._client is not None:
            self._client.close()
        if self._cluster is not None:
            self._cluster.close()
        self._client = self._cluster = None

    def prepare_hydro(self, specs):
        """See :meth:`Executor.prepare_hydro`: one model per distinct geometry, solved on the cluster."""
        from .pool import distinct_geometries

        keys, first, errors = distinct_geometries(specs)
        futures = {k: self._client.submit(_dask_hydro, s, pure=False) for k, s in first.items()}
        models = {}
        for k, fut in futures.items():
            try:
                models[k] = fut.result()
            except Exception as exc:  # noqa: BLE001 - reported in the rows of that geometry
                errors[k] = f"{type(exc).__name__}: {exc}"
        return keys, models, errors

    def map(self, specs, *, keys, models, errors):
        """See :meth:`Executor.map`: the models scattered to the workers once, rows as completed."""
        from dask.distributed import as_completed

        scattered = {k: self._client.scatter(m, broadcast=True, hash=False) for k, m in models.items()}
        futures = [self._client.submit(_dask_row, i, spec, scattered.get(key), errors.get(key), pure=False)
                   for i, (spec, key) in enumerate(zip(specs, keys))]
        try:
            for fut in as_completed(futures):
                row = fut.result()
                fut.release()
                yield row
        finally:
            for fut in futures:
                fut.cancel()


def executor_for(name: str, *, n_workers: int | None = None, scheduler: str | None = None):
    """The executor named ``"local"`` or ``"dask"`` (use it as a context manager)."""
    if name == "local":
        if scheduler:
            raise InputError("a scheduler address needs --executor dask", key="--scheduler", value=scheduler)
        return LocalExecutor(n_workers)
    if name == "dask":
        return DaskExecutor(n_workers, scheduler)
    raise InputError(f"allowed: {', '.join(EXECUTORS)}", key="--executor", value=name)


class OnDemand:
    """An executor started on its first use: a rerun that computes nothing starts no pool or cluster.

    Parameters
    ----------
    executor : Executor
        An executor context (:func:`executor_for`), entered when a record first needs it
        and exited with this object; or, with ``borrowed``, a caller's executor, used
        as it is and never closed here.
    borrowed : bool
    """

    def __init__(self, executor, *, borrowed: bool = False) -> None:
        self._ctx = executor
        self._ex = executor if borrowed else None
        self._borrowed = borrowed

    def __enter__(self) -> "OnDemand":
        return self

    def __exit__(self, *exc: Any) -> None:
        if self._ex is not None and not self._borrowed:
            self._ctx.__exit__(*exc)
        self._ex = None if not self._borrowed else self._ex

    def _started(self):
        if self._ex is None:
            self._ex = self._ctx.__enter__()
        return self._ex

    @property
    def n_workers(self) -> int:
        """Workers of the executor (as configured until it is started)."""
        return (self._ex or self._ctx).n_workers

    @property
    def hydro_seconds(self) -> float:
        """The started executor's ``hydro_seconds`` [s] (0 before it starts)."""
        return float(getattr(self._ex, "hydro_seconds", 0.0) or 0.0)

    def prepare_hydro(self, specs):
        """See :meth:`Executor.prepare_hydro` (starts the executor)."""
        return self._started().prepare_hydro(specs)

    def map(self, specs, **kwargs):
        """See :meth:`Executor.map` (starts the executor)."""
        return self._started().map(specs, **kwargs)
