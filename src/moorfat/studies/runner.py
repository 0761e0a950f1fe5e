"""The one runner: records -> result store -> rows, through an executor.

:func:`run_records` is the only place records are run for a site or a study: it keys
every record (:func:`moorfat.sim.record.record_key`), takes the finished ones from the result
store, runs the rest (each distinct input once) on the executor, journals each row the
moment it arrives, and returns the rows in the records' order.
"""

from __future__ import annotations

import logging
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError
from ..sim.record import RecordSpec, record_key
from .store import ResultStore, json_safe

logger = logging.getLogger(__name__)

__all__ = ["RunOutcome", "run_records"]


@dataclass(frozen=True)
class RunOutcome:
    """Rows of a run.

    Attributes
    ----------
    rows : list of dict
        One result row per record, in the records' order (``error`` set where it failed).
    keys : list of str
        Record keys.
    n_computed, n_reused : int
        Records run now / taken from the store (records with equal inputs count once).
    wall_seconds, hydro_seconds : float
        Wall time of the call and of the hydrodynamic models in it [s].
    """

    rows: list
    keys: list
    n_computed: int
    n_reused: int
    wall_seconds: float
    hydro_seconds: float

    def results(self) -> list:
        """The rows as :class:`moorfat.sim.reducers.RecordResult` (``None`` for a failed record)."""
        from ..sim.reducers import RecordResult

        return [None if row.get("error") else RecordResult.from_dict(row) for row in self.rows]


def run_records(records: Sequence[RecordSpec], *, out: str | Path | None = None, executor=None,
                progress: bool = False) -> RunOutcome:
    """Run records through an executor, resumably.

    Parameters
    ----------
    records : sequence of RecordSpec
    out : path, optional
        Directory of the result store (``records.jsonl``); without it nothing is stored.
    executor : Executor, optional
        Default a :class:`moorfat.studies.executors.LocalExecutor` on all cores.
    progress : bool
        Show a progress bar (count, rate, ETA) on stderr when it is a terminal.

    Returns
    -------
    RunOutcome
    """
    from .executors import LocalExecutor

    t0 = time.perf_counter()
    keys = [record_key(r) for r in records]
    store = ResultStore(out) if out is not None else None
    done = store.read(set(keys)) if store is not None else {}
    todo_keys: dict[str, int] = {}  # key -> first record with it
    for i, k in enumerate(keys):
        if k not in done and k not in todo_keys:
            todo_keys[k] = i
    todo = list(todo_keys.values())
    if done:
        logger.info("%d of %d records taken from %s", sum(k in done for k in keys), len(keys), store.path)
    results: dict[str, dict] = dict(done)
    hydro_seconds = 0.0
    if todo:
        executor = executor if executor is not None else LocalExecutor()
        sub = [records[i] for i in todo]
        th = time.perf_counter()
        hkeys, models, errors = executor.prepare_hydro(sub)
        hydro_seconds = time.perf_counter() - th
        bar = _progress(len(sub), progress)
        try:
            if store is not None:
                store.__enter__()
            for row in executor.map(sub, keys=hkeys, models=models, errors=errors):
                i = todo[int(row["index"])]
                row = json_safe({**row, "index": i, "label": records[i].label})
                results[keys[i]] = row
                if store is not None:
                    try:
                        store.append(keys[i], row)
                    except OSError as exc:  # disk full, lost mount: stop, keep what is journaled
                        kept = len(store.read(set(keys)))
                        raise InputError(
                            f"cannot write the result store ({exc.strerror or exc}); the {kept} records finished so "
                            "far are kept: free space and rerun with the same output directory to compute the rest",
                            source=str(store.path), key="--out") from exc
                if bar is not None:
                    bar.update(1)
        finally:
            if store is not None:
                store.__exit__(None, None, None)
            if bar is not None:
                bar.close()
        # geometries a local pool solved while it ran the first records (overlapping them)
        hydro_seconds += float(getattr(executor, "hydro_seconds", 0.0) or 0.0)
    rows = []
    for i, k in enumerate(keys):
        row = dict(results[k])
        row["index"], row["label"] = i, records[i].label
        rows.append(row)
    return RunOutcome(rows=rows, keys=keys, n_computed=len(todo), n_reused=len(set(keys)) - len(todo),
                      wall_seconds=time.perf_counter() - t0, hydro_seconds=hydro_seconds)


def _progress(total: int, wanted: bool):
    """A tqdm bar on a terminal (count, rate, ETA), else None."""
    if not wanted or not sys.stderr.isatty():
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit="record", dynamic_ncols=True, file=sys.stderr)
