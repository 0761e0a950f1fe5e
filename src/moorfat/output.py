"""Writing outputs: every file atomically, the plain JSON of results, and the commit they
were made from.

A run directory holds ``timeseries.nc`` and ``summary.json``. Both are first written to
temporary names in the same directory and renamed when complete, so an interrupted or
failed run never leaves a half-written file behind; every other output goes through
:func:`atomic_write` too. :func:`git_commit` is the provenance the outputs record (a
study's ``study.json``, the benchmark's machine).
"""

from __future__ import annotations

import functools
import json
import math
import os
import subprocess
import sys
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any


def _umask() -> int:
    """The process umask, read without changing it (Linux ``/proc``; else the usual 022)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except OSError:
        pass
    return 0o022


def atomic_write(path: str | Path, write) -> None:
    """Write a file atomically: ``write(tmp)`` fills a temporary file beside ``path``, renamed when done.

    An interrupted or failed write leaves no partial file; the file gets the usual
    permissions (``0666`` less the umask), not ``mkstemp``'s private ``0600``.

    Parameters
    ----------
    path : path
        Destination (its directory is created).
    write : callable
        ``write(tmp_path)`` writes the content to ``tmp_path`` (a str).

    Raises
    ------
    moorfat.errors.InputError
        If the file cannot be written (rule ``output-path``, the path named).
    """
    from .errors import InputError

    path = Path(path)
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".part")
        os.close(fd)
        os.chmod(tmp, 0o666 & ~_umask())
        write(tmp)
        os.replace(tmp, path)
    except BaseException as exc:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(exc, OSError):  # a path under a file, no permission, disk full: the user's to fix
            reason = exc.strerror or type(exc).__name__
            raise InputError(f"cannot write this output file ({reason})", key=str(path), rule="output-path") from None
        raise


#: The rules of :func:`plain_json` for a float that is not finite (NaN, +inf, -inf).
NONFINITE_RULES = ("null", "missing", "raise", "text")


def plain_json(value: Any, *, nonfinite: str) -> Any:
    """A copy of ``value`` as plain JSON data, with an explicit rule for non-finite floats.

    Mappings become dicts with ``str`` keys, lists and tuples lists, numpy scalars Python
    numbers (numpy arrays nested lists); other values are kept as they are. The rule says
    what a NaN (also pandas ``NA`` / ``NaT``) and an infinite float become, because the
    callers truly differ there:

    ``"null"``
        NaN and +-inf -> ``None``: results whose missing and unbounded values are both
        ``null`` in their JSON (``study.json``, ``site_fatigue.json``, the journal's rows,
        the fatigue and verification fields).
    ``"missing"``
        NaN -> ``None``, +-inf kept: values read back from a study's files for the report
        and the extremes' estimates, where an infinite value (a life, a tension) is a value
        and only NaN means "none".
    ``"raise"``
        NaN raises ``ValueError`` naming where it is, +-inf -> ``None``: every file written
        by :func:`write_json` (an output never holds a NaN; that is a bug).
    ``"text"``
        NaN -> the string ``"nan"``, +-inf kept (``json.dumps`` writes ``Infinity``): the
        canonical JSON of a record key (:func:`moorfat.sim.record.record_key`), as the keys
        have always been made.

    Parameters
    ----------
    value : object
        Nested dicts, lists, tuples, numbers, strings, numpy scalars or arrays.
    nonfinite : str
        One of :data:`NONFINITE_RULES`.

    Returns
    -------
    object
        The plain copy (``value`` itself where nothing changes).
    """
    if nonfinite not in NONFINITE_RULES:
        raise ValueError(f"nonfinite = {nonfinite!r}: allowed {', '.join(NONFINITE_RULES)}")
    return _plain(value, nonfinite, "$")


def _plain(value: Any, rule: str, where: str) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _plain(v, rule, f"{where}.{k}" if rule == "raise" else where) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v, rule, f"{where}[{i}]" if rule == "raise" else where) for i, v in enumerate(value)]
    if value is None or isinstance(value, (str, bytes, bool)):
        return value
    if hasattr(value, "dtype") and hasattr(value, "item"):  # numpy scalars and arrays
        value = value.item() if getattr(value, "ndim", 0) == 0 else value.tolist()
        if isinstance(value, list):
            return _plain(value, rule, where)
    if isinstance(value, float):
        if value == value and value not in (math.inf, -math.inf):
            return value
        nan = value != value
    elif _is_na(value):
        nan = True
    else:
        return value
    if rule == "null":
        return None
    if rule == "missing":
        return None if nan else value
    if rule == "raise":
        if nan:
            raise ValueError(f"NaN in an output at {where}")
        return None
    return "nan" if nan else value  # "text"


def _is_na(value: Any) -> bool:
    """pandas' missing-value scalars (``NA``, ``NaT``), without importing pandas."""
    pd = sys.modules.get("pandas")
    return pd is not None and (value is pd.NA or value is pd.NaT)


def write_json(path: str | Path, data: dict, *, default=None) -> Path:
    """Write ``data`` as indented, strictly valid JSON, atomically; returns the path.

    Infinite values (no rated-power cap, an infinite fatigue life) are written as
    ``null``; a NaN raises ``ValueError`` (a bug: outputs never hold NaN): the ``"raise"``
    rule of :func:`plain_json`, which also turns numpy scalars into numbers. ``default``
    is passed to :func:`json.dumps` (e.g. ``str`` for non-JSON values).
    """
    path = Path(path)
    text = json.dumps(plain_json(data, nonfinite="raise"), indent=2, sort_keys=False, default=default,
                      allow_nan=False) + "\n"
    atomic_write(path, lambda tmp: Path(tmp).write_text(text))
    return path


def write_figure(path: str | Path, fig, *, dpi: int = 110) -> Path:
    """Save a matplotlib figure atomically, the format from the file's extension.

    Raises
    ------
    moorfat.errors.InputError
        For an image format matplotlib cannot write (names the allowed ones) or a path
        that cannot be written.
    """
    from .errors import InputError

    path = Path(path)
    fmt = path.suffix.lower().lstrip(".") or "png"
    supported = fig.canvas.get_supported_filetypes()
    if fmt not in supported:
        raise InputError(f"unknown image format {fmt!r}; allowed extensions: {', '.join(sorted(supported))}",
                         key=str(path), rule="output-path")
    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=dpi, format=fmt))
    return path


def write_timeseries(path: str | Path, ds) -> Path:
    """Write an xarray Dataset to NetCDF-4 (h5netcdf engine), atomically; returns the path."""
    path = Path(path)
    atomic_write(path, lambda tmp: ds.to_netcdf(tmp, engine="h5netcdf"))
    return path


def write_run(out_dir: str | Path, ds, summary: dict) -> tuple[Path, Path]:
    """Write ``timeseries.nc`` and ``summary.json`` into ``out_dir``.

    Returns
    -------
    (pathlib.Path, pathlib.Path)
        The two files.
    """
    out_dir = Path(out_dir)
    return write_timeseries(out_dir / "timeseries.nc", ds), write_json(out_dir / "summary.json", summary)


@functools.lru_cache(maxsize=1)
def git_commit() -> str | None:
    """The git commit of the installed source tree, when it is a checkout.

    Returns
    -------
    str or None
        The short hash of ``HEAD``, with ``"+dirty"`` appended when tracked files of the
        package differ from it; ``None`` when the package is not in a git checkout (an
        installed wheel) or git is missing. Read once per process.
    """
    here = Path(__file__).resolve().parent  # the package
    try:
        head = subprocess.run(["git", "-C", str(here), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, timeout=10)
        if head.returncode != 0 or not head.stdout.strip():
            return None
        status = subprocess.run(["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no", "--", "."],
                                capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return head.stdout.strip() + ("+dirty" if status.returncode == 0 and status.stdout.strip() else "")
