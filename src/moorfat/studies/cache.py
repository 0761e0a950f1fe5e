"""What a rerun reuses: the fold of an unchanged store, and the report of unchanged tables.

A finished study run again with nothing changed computes no record (the journal,
:mod:`moorfat.studies.store`, has them all); this module lets it skip the rest too. Two
*stamps*, JSON files each written after the outputs it vouches for, hold a key (the
SHA-256 of everything the outputs are a function of) and the SHA-256 of every output:

``DIR/.moorfat/fold.json`` (with ``fold.pkl``)
    The fold of :meth:`moorfat.studies.Study.run`: its key (:func:`fold_key`) covers the
    code (:func:`code_fingerprint`: every file of the installed package, so also
    ``MODEL_VERSION`` and the bundled data), the package and library versions, the git
    commit, the study spec, the SHA-256 of its input files, the key of each
    configuration's resolved record (curves read from their files included), the site's
    selected cells and the journal's bytes. The records are a pure function of these, so
    a stored fold whose key matches was made from every one of them, journaled as they
    are now (it is stored only after a run without failed records): a rerun neither
    expands the records nor reads the journal's rows. ``fold.pkl`` is the pickled
    :class:`~moorfat.studies.StudyResult`, signed with an HMAC under a secret of this
    user (``study-cache.key`` in the moorfat cache directory), so a directory from
    elsewhere is folded again, never unpickled.
``DIR/report.manifest.json``
    The report (:func:`moorfat.report.build.write_report`): its key covers the code,
    the report libraries' versions and the SHA-256 of each file the report reads.

Outputs of another state beside these (an optional table, evidence or a report the
stored fold did not write) are removed or rebuilt, so a directory never mixes two.

A stamp is used only when its key equals the current one and its outputs are on disk
with their recorded hashes; a changed input, record, code or library version, or a
deleted or edited output rebuilds what depends on it. Nothing here decides *what* is
computed: the fold, the evidence and the report are the same functions either way.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import hmac
import json
import logging
import math
import os
import pickle
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from ..output import git_commit  # noqa: F401 (re-exported: the commit of the source tree, one helper)

logger = logging.getLogger(__name__)

__all__ = ["FOLD_STAMP", "code_fingerprint", "digest", "file_sha256", "git_commit", "library_versions",
           "read_stamp", "write_stamp", "changed_outputs", "fold_key", "save_fold", "load_fold", "reuse_fold"]

#: The fold's stamp and its pickled result, relative to the study directory.
FOLD_STAMP = Path(".moorfat") / "fold.json"
FOLD_PICKLE = Path(".moorfat") / "fold.pkl"
#: Libraries whose version can change a study's numbers or files.
FOLD_LIBRARIES = ("numpy", "scipy", "pandas", "xarray", "numba", "capytaine", "h5netcdf", "h5py")


# ============================================================================ digests
def file_sha256(path: str | os.PathLike) -> str | None:
    """``"sha256:<hex>"`` of a file's bytes; ``None`` if it is not a file."""
    try:
        with open(path, "rb") as fh:
            return "sha256:" + hashlib.file_digest(fh, "sha256").hexdigest()
    except (FileNotFoundError, IsADirectoryError, NotADirectoryError):
        return None


def _canonical(value: Any) -> Any:
    """Plain JSON data of a value, the same in every process (sets sorted, floats exact)."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {"__type__": type(value).__name__,
                **{f.name: _canonical(getattr(value, f.name)) for f in dataclasses.fields(value)}}
    if isinstance(value, dict):
        return [[_canonical(k), _canonical(v)] for k, v in sorted(value.items(), key=lambda kv: repr(kv[0]))]
    if isinstance(value, (list, tuple)):
        return [_canonical(v) for v in value]
    if isinstance(value, (set, frozenset)):
        return sorted(repr(_canonical(v)) for v in value)
    if isinstance(value, float):
        return repr(value) if not math.isfinite(value) else value
    if value is None or isinstance(value, (bool, int, str)):
        return value
    if hasattr(value, "tolist"):  # numpy scalars and arrays
        return _canonical(value.tolist())
    return repr(value)  # an object without a plain form: its repr (an address in it only misses the cache)


def digest(value: Any) -> str:
    """SHA-256 of a value's canonical JSON (dicts in key order, sets sorted, dataclasses by field)."""
    text = json.dumps(_canonical(value), separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


@functools.lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """SHA-256 over every file of the installed ``moorfat`` package (code, templates, data).

    Any edit of the code (``MODEL_VERSION`` included), a template or a bundled data file
    changes it; ``__pycache__`` is left out. Computed once per process (about 15 ms), at the
    start of a study run (:meth:`moorfat.studies.Study.run`), so that it is the code the run
    loaded, not the files as they are when the fold is stored.
    """
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for path in sorted(p for p in root.rglob("*") if p.is_file() and "__pycache__" not in p.parts
                       and p.suffix not in (".pyc", ".pyo")):
        h.update(path.relative_to(root).as_posix().encode() + b"\0")
        h.update(hashlib.sha256(path.read_bytes()).digest())
    return h.hexdigest()


def library_versions(names: Iterable[str]) -> dict[str, str | None]:
    """Version of each library (``None`` if absent): an imported module's ``__version__``, else the
    installed distribution's (read without importing it)."""
    import sys
    from importlib.metadata import PackageNotFoundError, version

    out = {}
    for name in names:
        v = getattr(sys.modules.get(name), "__version__", None)
        if not isinstance(v, str):
            try:
                v = version(name)
            except PackageNotFoundError:
                v = None
        out[name] = v
    return out


# ============================================================================ stamps
def read_stamp(path: str | os.PathLike) -> dict | None:
    """A stamp's content (``None`` if missing or unreadable)."""
    try:
        data = json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) and isinstance(data.get("key"), str) else None


def changed_outputs(directory: str | os.PathLike, outputs: dict[str, str]) -> list[str]:
    """Names of the recorded outputs (``{name: sha256}``) missing from ``directory`` or changed."""
    d = Path(directory)
    return [name for name, sha in outputs.items() if file_sha256(d / name) != sha]


def write_stamp(path: str | os.PathLike, key: str, directory: str | os.PathLike,
                groups: dict[str, Iterable[str] | None], **extra: Any) -> dict:
    """Write a stamp: ``key`` and, per group, the SHA-256 of each named output in ``directory``.

    Returns
    -------
    dict
        The stamp written (``{"key": ..., group: {name: sha256} or None, **extra}``).
    """
    from ..output import write_json

    d = Path(directory)
    stamp: dict[str, Any] = {"key": key}
    for group, names in groups.items():
        stamp[group] = None if names is None else {n: file_sha256(d / n) for n in names if (d / n).is_file()}
    stamp.update(extra)
    write_json(path, stamp)
    return stamp


# ============================================================================ the fold
def fold_key(study, out: str | os.PathLike) -> str:
    """The key of a study's fold: everything its records, tables and evidence are a function of.

    Parameters
    ----------
    study : moorfat.studies.Study
    out : path
        The study directory (its journal's bytes are part of the key).
    """
    from .._version import __version__
    from ..sim.record import MODEL_VERSION, record_key
    from .store import JOURNAL

    return digest({
        "code": code_fingerprint(), "moorfat": __version__, "model_version": MODEL_VERSION,
        "libraries": library_versions(FOLD_LIBRARIES), "commit": git_commit(),
        "spec": study.spec, "inputs": input_hashes(study.spec, study.table),
        "configurations": [record_key(rs) for rs in study.records_by_configuration],
        "cells": study.cells, "tide": study.table.tide,
        "journal": file_sha256(Path(out) / JOURNAL),
    })


def input_hashes(spec, table) -> dict[str, str]:
    """SHA-256 of the study's input files by name: the study file, its base file, the scatter table."""
    files = {}
    for path in (spec.source, spec.base_source, table.path):
        if path and Path(path).is_file():
            files[Path(path).name] = file_sha256(path)
    return files


def _secret() -> bytes | None:
    """This user's key for signing the fold cache (created once, mode 0600); ``None`` if unavailable."""
    from ..hydro.bem import default_cache_dir

    path = default_cache_dir() / "study-cache.key"
    try:
        return path.read_bytes()
    except FileNotFoundError:
        pass
    except OSError as exc:
        logger.debug("fold cache key %s not readable (%s): no fold cache", path, exc)
        return None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
        with os.fdopen(fd, "wb") as fh:
            fh.write(os.urandom(32))
    except FileExistsError:  # another process made it meanwhile
        pass
    except OSError as exc:
        logger.debug("cannot create the fold cache key %s (%s): no fold cache", path, exc)
        return None
    try:
        return path.read_bytes()
    except OSError:
        return None


def save_fold(out: str | os.PathLike, key: str, result, tables: Iterable[str], evidence: Iterable[str] | None
              ) -> None:
    """Store a study's fold in its directory: ``fold.pkl`` (signed), then the stamp over its outputs.

    Parameters
    ----------
    out : path
    key : str
        :func:`fold_key` of the fold.
    result : moorfat.studies.StudyResult
    tables, evidence : iterable of str
        Names of the files written from it (``evidence`` ``None`` if none was written).
    """
    from ..output import atomic_write

    secret = _secret()
    d = Path(out)
    (d / FOLD_STAMP).unlink(missing_ok=True)
    if secret is None:
        return
    data = pickle.dumps(result, protocol=pickle.HIGHEST_PROTOCOL)
    atomic_write(d / FOLD_PICKLE, lambda tmp: Path(tmp).write_bytes(data))
    groups = {"tables": list(tables), "evidence": None if evidence is None else list(evidence)}
    write_stamp(d / FOLD_STAMP, key, d, groups, hmac=hmac.new(secret, data, "sha256").hexdigest())


def load_fold(out: str | os.PathLike, key: str):
    """The stored fold of a study directory if its key is ``key`` (else ``None``).

    Returns
    -------
    tuple or None
        ``(result, stamp)``: the :class:`~moorfat.studies.StudyResult` and the stamp
        (``tables``, ``evidence``: ``{name: sha256}`` of the outputs it was written to).
    """
    d = Path(out)
    stamp = read_stamp(d / FOLD_STAMP)
    if stamp is None or stamp["key"] != key or not isinstance(stamp.get("tables"), dict):
        return None
    secret = _secret()
    try:
        data = (d / FOLD_PICKLE).read_bytes()
    except OSError:
        return None
    if secret is None or not hmac.compare_digest(hmac.new(secret, data, "sha256").hexdigest(),
                                                 str(stamp.get("hmac", ""))):
        logger.info("%s: the stored fold is not signed by this user's key: folded again", d / FOLD_PICKLE)
        return None
    try:
        return pickle.loads(data), stamp
    except Exception as exc:  # noqa: BLE001 - a cache that does not load is folded again
        logger.info("%s: the stored fold does not load (%s): folded again", d / FOLD_PICKLE, exc)
        return None


def reuse_fold(study, out: str | os.PathLike, *, evidence: bool):
    """The stored fold of an unchanged study, its deleted or edited outputs written again.

    Call it holding the directory's lock (:func:`moorfat.studies.lock.directory_lock`); the
    caller brings the report up to date (:meth:`moorfat.studies.Study.run`).

    Parameters
    ----------
    study : moorfat.studies.Study
    out : path
    evidence : bool
        As :meth:`Study.run`: the evidence is written if the stored fold has none or it
        was removed.

    Returns
    -------
    moorfat.studies.StudyResult or None
        With ``reused`` set and its ``meta`` that of ``study.json`` but for this call's
        ``n_computed`` (0), ``n_reused`` and times; ``None`` when there is no stored fold
        for the current key.
    """
    import time

    from .evidence import EVIDENCE_FILES, discard_evidence, write_evidence
    from .tables import OPTIONAL_TABLES, write_study

    t0 = time.perf_counter()
    if not (Path(out) / FOLD_STAMP).is_file():  # a first run: no key to compute
        return None
    key = fold_key(study, out)
    hit = load_fold(out, key)
    if hit is None:
        return None
    result, stamp = hit
    d = Path(out)
    tables, proofs = stamp["tables"], stamp.get("evidence")
    rewritten = False
    # a file of this fold deleted or edited, or one of another fold's beside it: written again
    stale = changed_outputs(d, tables) + [n for n in OPTIONAL_TABLES if n not in tables and (d / n).exists()]
    if stale:
        logger.info("%s: %s deleted, edited or of other tables: written again from the stored fold", d,
                    ", ".join(stale))
        tables, rewritten = write_study(result, d, study.table), True
    proofs_stale = proofs is None or bool(changed_outputs(d, proofs)) or any(
        n not in proofs and (d / n).exists() for n in EVIDENCE_FILES)
    if evidence and proofs_stale:
        proofs, rewritten = write_evidence(study, result, study.expand()[0], d), True
    elif not evidence and proofs_stale:  # no evidence asked for: none that is not this fold's
        rewritten = rewritten or proofs is not None
        proofs = discard_evidence(d)
    if rewritten:
        save_fold(d, key, result, tables, proofs)
    logger.info("%s: journal, inputs and code unchanged since %s: the stored fold is used", d,
                result.meta.get("created"))
    meta = result.meta
    meta = {**meta, "n_computed": 0, "n_reused": meta["n_computed"] + meta["n_reused"], "bem_seconds": 0.0,
            "records_seconds": 0.0, "wall_seconds": time.perf_counter() - t0}
    if isinstance(meta.get("sizing"), dict):  # the sizing's re-simulations: nothing computed either
        sizing = meta["sizing"]
        meta["sizing"] = {**sizing, "n_computed": 0,
                          "n_reused": int(sizing.get("n_computed", 0)) + int(sizing.get("n_reused", 0))}
    return dataclasses.replace(result, meta=meta, reused=True)
