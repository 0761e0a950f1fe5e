"""One writer per study directory, and the rerun of a finished study.

The lock (:mod:`moorfat.studies.lock`): a second ``moorfat study`` / ``report`` /
``site-fatigue`` on a directory another process is writing exits 2 naming it, having
written nothing; a SIGKILLed run's lock is taken over and the study finishes with the
uninterrupted tables. The caches (:mod:`moorfat.studies.cache`): a rerun of an unchanged
finished study computes no record and keeps the fold's files and the report (by their
modification times), and every kind of change rebuilds what depends on it.
"""

from __future__ import annotations

import json
import logging
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from moorfat.datafiles import examples_folder
from moorfat.studies import Study
from moorfat.studies.cache import FOLD_PICKLE
from moorfat.studies.lock import LOCK_FILE, DirectoryBusy, directory_lock, lock_owner

from test_studies import write_study

ENV = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
TABLES = ("cases.csv", "configurations.csv", "tides.csv", "annual.csv", "damage_by_sea_state.csv", "study.nc",
          "study.json")


def _cli(*args: str) -> list[str]:
    return [sys.executable, "-m", "moorfat.cli", *args]


def _wait_for(predicate, what: str, timeout: float = 300.0) -> None:
    deadline = time.time() + timeout
    while time.time() < deadline:
        if predicate():
            return
        time.sleep(0.01)
    raise AssertionError(f"timed out waiting for {what}")


def _owner_pid(out: Path) -> int | None:
    try:  # read as a bystander (this process holds no lock on it)
        return json.loads((out / LOCK_FILE).read_text()).get("pid")
    except (OSError, ValueError):
        return None


def _snapshot(out: Path) -> dict:
    """Every file under ``out`` with its size, modification time and bytes."""
    return {str(p.relative_to(out)): (p.stat().st_size, p.stat().st_mtime_ns, p.read_bytes())
            for p in sorted(out.rglob("*")) if p.is_file()}


def _journal_keys(out: Path) -> list[str]:
    return [json.loads(line)["key"] for line in (out / "records.jsonl").read_text().splitlines() if line.strip()]


def _mtimes(out: Path, names) -> dict:
    return {n: (out / n).stat().st_mtime_ns for n in names}


# ------------------------------------------------------------------- the lock in one process
def test_lock_is_reentrant_names_its_owner_and_is_released(tmp_path):
    out = tmp_path / "d"
    assert lock_owner(out) is None
    with directory_lock(out) as owner:
        assert owner["pid"] == os.getpid() and owner["started"] and "command" in owner
        with directory_lock(out):  # the CLI, then the library call it makes
            assert lock_owner(out)["pid"] == os.getpid()
        assert lock_owner(out)["pid"] == os.getpid()  # still held after the inner block
    assert lock_owner(out) is None
    assert (out / LOCK_FILE).read_text() == ""  # released normally: nothing to take over


HOLD = """
import sys, time
from moorfat.studies.lock import directory_lock
with directory_lock(sys.argv[1]):
    print("locked", flush=True)
    time.sleep(600)
"""


def test_lock_held_by_another_process_then_taken_over_after_sigkill(tmp_path, caplog):
    out = tmp_path / "d"
    holder = subprocess.Popen([sys.executable, "-c", HOLD, str(out)], env=ENV, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        with pytest.raises(DirectoryBusy) as err:
            with directory_lock(out):
                pytest.fail("entered a directory another process holds")
        assert err.value.owner["pid"] == holder.pid and err.value.rule == "busy"
        text = str(err.value)
        assert "\n" not in text and f"pid {holder.pid}" in text and "started" in text and str(out) in text
        assert lock_owner(out)["pid"] == holder.pid
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait()
    assert _owner_pid(out) == holder.pid  # the killed process left its lock file behind ...
    with caplog.at_level(logging.WARNING, logger="moorfat.studies.lock"):
        with directory_lock(out) as owner:  # ... and the kernel dropped its lock: taken over
            assert owner["pid"] == os.getpid()
    assert any(f"taking over from pid {holder.pid}" in r.getMessage() for r in caplog.records)


# ------------------------------------------------------------------- two processes, one directory
@pytest.mark.slow
def test_second_process_on_a_running_study_exits_2_having_written_nothing(tmp_path):
    path = write_study(tmp_path)
    out = tmp_path / "out"
    first = subprocess.Popen(_cli("study", str(path), "--out", str(out), "--workers", "2", "--no-report"), env=ENV,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        _wait_for(lambda: _owner_pid(out) == first.pid, "the first run to lock its directory")
        os.kill(first.pid, signal.SIGSTOP)  # it holds the lock, frozen, while the others try
        before = _snapshot(out)
        others = {
            "study": _cli("study", str(path), "--out", str(out), "--workers", "2"),
            "report": _cli("report", str(out)),
            "site-fatigue": _cli("site-fatigue", str(examples_folder() / "sphere-irregular.toml"), "--site",
                                 str(tmp_path / "toy.csv"), "--out", str(out), "--set", "simulation.duration=150"),
        }
        for name, cmd in others.items():
            proc = subprocess.run(cmd, env=ENV, capture_output=True, text=True, timeout=300)
            lines = proc.stderr.strip().splitlines()
            assert proc.returncode == 2, (name, proc.stderr)
            assert len(lines) == 1 and f"pid {first.pid}" in lines[0] and "started" in lines[0], (name, lines)
            assert "another moorfat process is writing this directory" in lines[0]
            assert "records" not in proc.stdout, (name, proc.stdout)  # it did not start
            assert _snapshot(out) == before, f"{name} wrote into the directory"
        assert first.poll() is None  # the first was running (stopped) all along
    finally:
        os.kill(first.pid, signal.SIGCONT)
    _, err = first.communicate(timeout=600)
    assert first.returncode == 0, err
    keys = _journal_keys(out)
    assert len(keys) == len(set(keys)) == 16  # one row per record: nobody else ran them
    assert all((out / n).is_file() for n in TABLES)


@pytest.mark.slow
def test_sigkilled_run_leaves_its_lock_and_the_next_run_takes_it_over(tmp_path):
    path = write_study(tmp_path, duration=1800.0)
    path.write_text(path.read_text().replace("n_seeds = 2", "n_seeds = 6"))  # 48 records of 30 minutes
    out = tmp_path / "killed"
    killed = subprocess.Popen(_cli("study", str(path), "--out", str(out), "--workers", "2", "--no-report"), env=ENV,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        _wait_for(lambda: (out / "records.jsonl").is_file() and len(_journal_keys(out)) >= 3, "three records")
        killed.send_signal(signal.SIGKILL)  # the runner only: its workers may outlive it
        killed.wait()
        assert _owner_pid(out) == killed.pid  # its lock file is left, naming it
        n_before = len(_journal_keys(out))
        assert 3 <= n_before < 48
        again = subprocess.run(_cli("study", str(path), "--out", str(out), "--workers", "2", "--no-report"),
                               env=ENV, capture_output=True, text=True, timeout=600)
    finally:
        try:
            os.killpg(killed.pid, signal.SIGKILL)  # orphaned workers of the killed run, if any
        except ProcessLookupError:
            pass
    assert again.returncode == 0, again.stderr
    assert f"taking over from pid {killed.pid}" in again.stderr
    assert f"{48 - n_before} computed, {n_before} reused" in again.stdout
    whole = tmp_path / "whole"
    Study.from_toml(path).run(out=whole, n_workers=2)
    for name in ("cases.csv", "configurations.csv", "annual.csv", "damage_by_sea_state.csv"):
        pd.testing.assert_frame_equal(pd.read_csv(out / name), pd.read_csv(whole / name))
    assert _owner_pid(out) is None  # released at the end


# ------------------------------------------------------------------- the rerun of a finished study
@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("finished")
    path = write_study(tmp, dampings="[2.5e5]")  # 2 configurations x 2 sea states x 2 seeds
    result = Study.from_toml(path).run(out=tmp / "out", n_workers=2, report=True)
    return tmp, path, result


def _run(path, out, caplog, overrides=None, **kw):
    caplog.clear()
    with caplog.at_level(logging.INFO, logger="moorfat"):
        return Study.from_toml(path, overrides).run(out=out, n_workers=2, **kw)


def _logged(caplog, text: str) -> bool:
    return any(text in r.getMessage() for r in caplog.records)


def test_rerun_computes_nothing_and_keeps_tables_evidence_and_report(finished, caplog):
    tmp, path, first = finished
    out = tmp / "out"
    names = [*TABLES, "verification.json", "report.html", "report.pdf", "report.manifest.json", "records.jsonl"]
    before = _mtimes(out, names)
    again = _run(path, out, caplog, report=True)
    assert again.reused and again.meta["n_computed"] == 0 and again.meta["n_reused"] == 8
    assert _mtimes(out, names) == before  # nothing written
    assert _logged(caplog, "the stored fold is used") and _logged(caplog, "is current")
    pd.testing.assert_frame_equal(again.configurations, first.configurations)
    pd.testing.assert_frame_equal(again.cases, first.cases)
    assert again.meta["created"] == first.meta["created"]


def test_rerun_through_the_cli_prints_that_nothing_changed(finished, capsys):
    from moorfat.cli import main

    tmp, path, _ = finished
    out = tmp / "out"
    before = _mtimes(out, [*TABLES, "report.pdf"])
    assert main(["study", str(path), "--out", str(out), "--workers", "2"]) == 0
    text = capsys.readouterr().out
    assert "finished before, nothing changed" in text and "0 computed, 8 reused" in text
    assert _mtimes(out, [*TABLES, "report.pdf"]) == before


def test_deleted_report_pdf_rebuilds_the_report_only(finished, caplog):
    tmp, path, _ = finished
    out = tmp / "out"
    tables = _mtimes(out, TABLES)
    (out / "report.pdf").unlink()
    again = _run(path, out, caplog, report=True)
    assert again.reused and (out / "report.pdf").stat().st_size > 0
    assert _mtimes(out, TABLES) == tables
    pdf = _mtimes(out, ["report.pdf"])
    assert _run(path, out, caplog, report=True).reused and _mtimes(out, ["report.pdf"]) == pdf  # current again


def test_deleted_or_edited_table_is_written_again_from_the_stored_fold(finished, caplog):
    tmp, path, _ = finished
    out = tmp / "out"
    original = (out / "cases.csv").read_bytes()
    conf = (out / "configurations.csv").read_bytes()
    report = _mtimes(out, ["report.html", "report.pdf"])
    (out / "cases.csv").unlink()
    (out / "configurations.csv").write_text("edited by hand\n")
    again = _run(path, out, caplog, report=True)
    assert again.reused and again.meta["n_computed"] == 0
    assert (out / "cases.csv").read_bytes() == original and (out / "configurations.csv").read_bytes() == conf
    assert _logged(caplog, "written again from the stored fold")
    assert _mtimes(out, ["report.html", "report.pdf"]) == report  # its inputs are as they were


def test_changed_study_input_refolds_without_recomputing_records_and_rebuilds_the_report(finished, tmp_path,
                                                                                        caplog):
    import shutil

    tmp, path, first = finished
    out = tmp_path / "copy"
    shutil.copytree(tmp / "out", out)
    journal = (out / "records.jsonl").read_bytes()
    report = _mtimes(out, ["report.html", "report.pdf"])
    changed = _run(path, out, caplog, ["study.design_life_years=25"], report=True)
    assert not changed.reused and changed.meta["n_computed"] == 0 and changed.meta["n_reused"] == 8
    assert (out / "records.jsonl").read_bytes() == journal  # no record computed
    assert json.loads((out / "study.json").read_text())["design_life_years"] == 25
    assert list(first.configurations["fatigue_pass"]) != list(changed.configurations["fatigue_pass"])
    assert all(v != report[k] for k, v in _mtimes(out, ["report.html", "report.pdf"]).items())  # rebuilt
    again = _run(path, out, caplog, ["study.design_life_years=25"], report=True)
    assert again.reused  # the new state is stored in turn
    # the original inputs again, now without the report: folded again (the stored fold is the
    # 25-year one), and neither the report nor the evidence of the other tables is left
    back = _run(path, out, caplog, report=False)
    assert not back.reused and back.meta["n_computed"] == 0
    assert not (out / "report.html").exists() and not (out / "verification.json").exists()  # no stale report


def test_changed_record_code_or_model_version_refolds(finished, tmp_path, caplog, monkeypatch):
    import shutil

    import moorfat.sim.record
    from moorfat.studies import cache

    tmp, path, first = finished
    out = tmp_path / "copy"
    shutil.copytree(tmp / "out", out)
    assert _run(path, out, caplog).reused
    # a record's row changed in the journal (its last line wins): folded again from it
    lines = (out / "records.jsonl").read_text().splitlines()
    item = json.loads(lines[0])
    item["row"]["summary"]["mean_power_W"] *= 2.0
    (out / "records.jsonl").write_text("\n".join(lines + [json.dumps(item)]) + "\n")
    edited = _run(path, out, caplog)
    assert not edited.reused and edited.meta["n_computed"] == 0
    assert not edited.configurations["aep_absorbed_MWh"].equals(first.configurations["aep_absorbed_MWh"])
    assert _run(path, out, caplog).reused
    # the code changed (any file of the package): folded again, no record computed
    monkeypatch.setattr(cache, "code_fingerprint", lambda: "another code")
    code = _run(path, out, caplog)
    assert not code.reused and code.meta["n_computed"] == 0
    # MODEL_VERSION changed: every record key changes, every record is computed again
    monkeypatch.setattr(moorfat.sim.record, "MODEL_VERSION", moorfat.sim.record.MODEL_VERSION + 1000)
    model = _run(path, out, caplog)
    assert not model.reused and model.meta["n_computed"] == 8


def test_a_stored_fold_not_signed_by_this_user_is_not_unpickled(finished, tmp_path, caplog, monkeypatch):
    import shutil

    tmp, path, _ = finished
    out = tmp_path / "copy"
    shutil.copytree(tmp / "out", out)
    data = (out / FOLD_PICKLE).read_bytes()
    (out / FOLD_PICKLE).write_bytes(data[:-1] + bytes([data[-1] ^ 1]))  # tampered
    assert not _run(path, out, caplog).reused and _logged(caplog, "not signed by this user's key")
    assert _run(path, out, caplog).reused
    from moorfat.studies import cache

    monkeypatch.setattr(cache, "_secret", lambda: b"another user's key")
    assert not _run(path, out, caplog).reused


def test_report_command_keeps_a_current_report_and_rebuilds_on_force_or_change(finished, tmp_path, capsys):
    import shutil

    from moorfat.cli import main

    tmp, path, _ = finished
    out = tmp_path / "copy"
    shutil.copytree(tmp / "out", out)
    report = _mtimes(out, ["report.html", "report.pdf"])
    assert main(["report", str(out)]) == 0
    assert "report: kept" in capsys.readouterr().out and _mtimes(out, ["report.html", "report.pdf"]) == report
    assert main(["report", str(out), "--no-pdf"]) == 0  # the current report has its HTML: kept too
    assert "report: kept" in capsys.readouterr().out and _mtimes(out, ["report.html", "report.pdf"]) == report
    assert main(["report", str(out), "--force"]) == 0
    assert "report: wrote" in capsys.readouterr().out
    assert all(v != report[k] for k, v in _mtimes(out, ["report.html", "report.pdf"]).items())
    # an input of the report changed: rebuilt; without the PDF, the PDF of the other inputs is removed
    (out / "tides.csv").write_text((out / "tides.csv").read_text() + "\n")
    html = _mtimes(out, ["report.html"])
    assert main(["report", str(out), "--no-pdf"]) == 0
    assert "report: wrote" in capsys.readouterr().out
    assert _mtimes(out, ["report.html"]) != html and not (out / "report.pdf").exists()


def test_the_fold_stamp_hashes_the_code_when_the_run_starts(tmp_path, monkeypatch):
    """The code fingerprint in the fold's key is taken before the first record is computed:
    a file edited while a first run goes on makes the rerun fold again (the stamp vouches
    for the code the run loaded), instead of reusing a fold of the old code."""
    from moorfat.studies import cache, runner

    seen = {}
    real = runner.run_records

    def spy(*args, **kwargs):
        seen["hashed"] = cache.code_fingerprint.cache_info().currsize
        return real(*args, **kwargs)

    monkeypatch.setattr(runner, "run_records", spy)
    cache.code_fingerprint.cache_clear()
    path = write_study(tmp_path, dampings="[2.5e5]")
    Study.from_toml(path).run(out=tmp_path / "out", n_workers=1)
    assert seen == {"hashed": 1}
