"""Where and how a benchmark ran: the machine, the library versions and the commit, and the
share of the machine's CPU other processes used meanwhile.

Split from :mod:`moorfat.bench.benchmark`, which re-exports every name.
"""

from __future__ import annotations

import datetime as _dt
import os
import platform
import time
from pathlib import Path

import numpy as np

from ..output import git_commit
from ..studies.pool import default_workers

__all__ = ["machine_info", "cpu_counters", "other_cpu_share"]


def machine_info() -> dict:
    """CPU model, cores, load, Python and library versions, git commit, date (UTC)."""
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import numba

    from .. import __version__

    info = {
        "cpu_model": cpu,
        "cores": os.cpu_count(),
        "cores_available": default_workers(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "numba": numba.__version__,
        "moorfat": __version__,
        "platform": platform.platform(),
        "date_utc": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "git_commit": git_commit(),
    }
    try:
        info["load_average_start"] = [round(v, 2) for v in os.getloadavg()]
    except OSError:  # pragma: no cover
        pass
    return info


def cpu_counters() -> tuple[float, float, float] | None:
    """(machine busy CPU seconds from /proc/stat, this process + waited children CPU s, wall s)."""
    try:
        fields = Path("/proc/stat").read_text().splitlines()[0].split()[1:]
        ticks = os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError):
        return None
    vals = [int(v) for v in fields]
    busy = sum(vals) - vals[3] - (vals[4] if len(vals) > 4 else 0)  # all but idle and iowait
    t = os.times()
    return busy / ticks, t.user + t.system + t.children_user + t.children_system, time.perf_counter()


def other_cpu_share(start: tuple[float, float, float] | None) -> float | None:
    """Share of the machine's CPU capacity used by other processes since ``start`` [-].

    0 means the benchmark had the machine to itself; 0.5 on two cores means one core's worth
    of other work ran beside it.
    """
    end = cpu_counters()
    if start is None or end is None:
        return None
    busy, own, wall = (e - s for e, s in zip(end, start))
    return max(0.0, (busy - own) / (wall * (os.cpu_count() or 1)))
