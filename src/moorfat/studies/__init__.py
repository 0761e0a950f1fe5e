"""Design studies: sweeps of configurations over a site, one resumable runner, trade-offs.

A study is data in, tables out: :mod:`.sweep` expands configurations x sea states x tide
cases x seeds into records and a case table; :mod:`.runner` runs them through an
executor (:mod:`.executors`: local process pool or dask) into the append-only result
store (:mod:`.store`); :mod:`.postprocess` and :mod:`.tradeoffs` fold the store into the
per-configuration numbers and the trade-off tables. ``moorfat site-fatigue`` is the
one-configuration case.
"""
