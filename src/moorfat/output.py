"""Writing run outputs: time series (NetCDF) and summary (JSON), atomically.

A run directory holds ``timeseries.nc`` and ``summary.json``. Both are first written to
temporary names in the same directory and renamed when complete, so an interrupted or
failed run never leaves a half-written file behind.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path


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
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".part")
    os.close(fd)
    os.chmod(tmp, 0o666 & ~_umask())
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_json(path: str | Path, data: dict) -> Path:
    """Write ``data`` as indented JSON, atomically; returns the path."""
    path = Path(path)
    atomic_write(path, lambda tmp: Path(tmp).write_text(json.dumps(data, indent=2, sort_keys=False) + "\n"))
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
