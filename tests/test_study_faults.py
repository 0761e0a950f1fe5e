"""Study faults: a worker killed by the OS, a dask worker lost mid-record, a write that fails.

Each: the study says so, keeps every finished record, and a rerun completes the rest with
the tables of an uninterrupted run; failed records are error rows, never dropped."""

from __future__ import annotations

import errno
import os
import signal
import threading
import time

import pandas as pd
import psutil
import pytest

from moorfat.errors import InputError
from moorfat.studies import Study
from moorfat.studies.store import ResultStore

from test_studies import write_study

def _study(tmp_path, seeds: int = 12):
    p = write_study(tmp_path, duration=900.0)
    p.write_text(p.read_text().replace("n_seeds = 2", f"n_seeds = {seeds}"))
    return p


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("faults")
    path = _study(tmp)
    Study.from_toml(path).run(out=tmp / "whole", n_workers=1)
    return tmp, path, pd.read_csv(tmp / "whole" / "cases.csv")


def _kill_after(journal, n_lines: int, kill) -> threading.Thread:
    def watch():
        deadline = time.time() + 120
        while time.time() < deadline:
            if journal.is_file() and journal.read_text().count("\n") >= n_lines:
                kill()
                return
            time.sleep(0.002)

    t = threading.Thread(target=watch, daemon=True)
    t.start()
    return t


@pytest.mark.slow
def test_worker_killed_by_the_os(reference, tmp_path, monkeypatch):
    """One record's worker process dies (SIGKILL, as the OOM killer does) while it runs."""
    from moorfat.studies import pool as batch

    tmp, path, whole = reference
    out = tmp_path / "killed"
    real = batch.evaluate_record
    target = "c001-ss001-tide0-seed3"

    def dying(spec, hydro, **kwargs):
        if spec.label == target:  # runs in the forked pool worker: the OS takes it down
            os.kill(os.getpid(), signal.SIGKILL)
        return real(spec, hydro, **kwargs)

    monkeypatch.setattr(batch, "evaluate_record", dying)
    first = Study.from_toml(path).run(out=out, n_workers=2)
    monkeypatch.setattr(batch, "evaluate_record", real)
    failed = first.cases["error"].notna()
    # the records in flight when the worker died are error rows, named, not dropped
    assert failed.any() and first.cases.loc[failed, "label"].eq(target).any()
    assert first.meta["n_failed"] == int(failed.sum()) and len(first.cases) == len(whole)
    assert first.cases.loc[failed, "error"].str.contains("BrokenProcessPool|worker pool").all()
    assert int(failed.sum()) < len(whole) // 2  # the pool was restarted for the rest
    again = Study.from_toml(path).run(out=out, n_workers=2)
    assert again.meta["n_failed"] == 0 and again.meta["n_computed"] == int(failed.sum())
    pd.testing.assert_frame_equal(pd.read_csv(out / "cases.csv"), whole)


@pytest.mark.slow
def test_dask_worker_lost_mid_record(reference, tmp_path):
    from moorfat.studies.executors import DaskExecutor

    tmp, path, whole = reference
    out = tmp_path / "dask"
    with DaskExecutor(n_workers=2) as ex:
        pids = list(ex._client.run(os.getpid).values())

        def kill():
            os.kill(pids[0], signal.SIGKILL)  # the nanny restarts it; the scheduler reassigns its tasks

        watcher = _kill_after(out / "records.jsonl", 3, kill)
        res = Study.from_toml(path).run(out=out, executor=ex)
        watcher.join(5)
    assert res.meta["n_failed"] == 0
    pd.testing.assert_frame_equal(pd.read_csv(out / "cases.csv"), whole)


def test_failing_write_keeps_the_finished_records(reference, tmp_path, monkeypatch):
    tmp, path, whole = reference
    out = tmp_path / "full"
    real = ResultStore.append
    calls = {"n": 0}

    def append(self, key, row):
        if calls["n"] >= 5:
            raise OSError(errno.ENOSPC, "No space left on device")
        calls["n"] += 1
        return real(self, key, row)

    monkeypatch.setattr(ResultStore, "append", append)
    with pytest.raises(InputError, match=r"No space left on device.*5 records finished so far are kept"):
        Study.from_toml(path).run(out=out, n_workers=2)
    assert (out / "records.jsonl").read_text().count("\n") == 5
    monkeypatch.setattr(ResultStore, "append", real)
    again = Study.from_toml(path).run(out=out, n_workers=2)
    assert again.meta["n_reused"] == 5
    pd.testing.assert_frame_equal(pd.read_csv(out / "cases.csv"), whole)


def test_one_and_two_workers_give_identical_cases(reference, tmp_path):
    tmp, path, whole = reference
    Study.from_toml(path).run(out=tmp_path / "two", n_workers=2)
    two = pd.read_csv(tmp_path / "two" / "cases.csv")
    pd.testing.assert_frame_equal(two, whole)
    assert {"key", "seed", "moorfat_version", "model_version"} <= set(two.columns)
