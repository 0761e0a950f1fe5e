"""Design studies: sweeps of configurations over a site, one resumable runner, trade-offs.

A study is data in, tables out: :mod:`.sweep` expands configurations x sea states x tide
cases x seeds into records and a case table; :mod:`.runner` runs them through an
executor (:mod:`.executors`: local process pool or dask) into the append-only result
store (:mod:`.store`); :mod:`.postprocess` and :mod:`.tradeoffs` fold the store into the
per-configuration numbers and the trade-off tables. ``moorfat site-fatigue`` is the
one-configuration case.
"""

from .spec import StudySpec, load_study  # noqa: E402
from .study import Study, StudyResult  # noqa: E402

__all__ = ["Study", "StudyResult", "StudySpec", "load_study", "run_study"]


def run_study(path, *, out=None, executor: str = "local", n_workers=None, scheduler=None, overrides=None,
              progress: bool = False, report: bool = False) -> StudyResult:
    """Load a study file and run it (see :meth:`Study.run`)."""
    return Study.from_toml(path, overrides).run(out=out, executor=executor, n_workers=n_workers,
                                                scheduler=scheduler, progress=progress, report=report)
