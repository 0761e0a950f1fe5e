"""
Fatigue and extremes of irregular seeds
=======================================

The same sphere in a JONSWAP sea (Hm0 2 m, Tp 8 s), two 30-minute seeds
(``sphere-irregular.toml`` and ``--set waves.seed=2``). ``moorfat fatigue`` counts the
tether's rainflow cycles and its damage against the DNV-OS-E301 studless-chain curve
(76 mm R4 chain); ``moorfat extremes`` fits the peaks of both seeds pooled and gives the
most probable maximum of a 3-hour storm (see :doc:`/theory/extremes`).
"""

import os
from pathlib import Path

from moorfat.cli import main

work = Path(os.environ.get("MOORFAT_DOCS_OUT", "moorfat-out"))
work.mkdir(parents=True, exist_ok=True)
os.chdir(work)  # every block below starts with this: the gallery runs each in its own folder
assert main(["examples", "--copy", "examples"]) == 0
assert main(["simulate", "examples/sphere-irregular.toml", "--out", "seed1"]) == 0
assert main(["simulate", "examples/sphere-irregular.toml", "--out", "seed2", "--set", "waves.seed=2"]) == 0

# %%
# Rainflow fatigue of the two records (mean and spread over the seeds):
os.chdir(work)
assert main(["fatigue", "seed1", "seed2", "--curve", "dnv-studless-chain", "--diameter", "0.076", "--grade", "R4"]) == 0

# %%
# Short-term extremes of the pooled peaks: Weibull of the peaks between mean up-crossings,
# the Gumbel of the storm maximum, its 37 % quantile (the MPM) and the Rayleigh value of a
# linear response beside it.
os.chdir(work)
assert main(["extremes", "seed1", "seed2"]) == 0

# %%
# The tension of the first record and the rainflow range histogram of the record after
# its start-up transient (:func:`moorfat.sim.timeseries.transient_start`,
# :func:`moorfat.fatigue.counting.rainflow_cycles`,
# :func:`moorfat.report.figures.plot_range_histogram`).
os.chdir(work)
import matplotlib.pyplot as plt
import xarray as xr

from moorfat.fatigue.counting import rainflow_cycles
from moorfat.report.figures import plot_range_histogram
from moorfat.sim.timeseries import transient_start

ds = xr.load_dataset("seed1/timeseries.nc")
fig, (a, b) = plt.subplots(2, 1, figsize=(8, 5.5))
a.plot(ds.time, ds.tension_fairlead * 1e-3, lw=0.5)
a.set_xlabel("time [s]")
a.set_ylabel("fairlead tension [kN]")
cycles = rainflow_cycles(ds.tension_fairlead.values[ds.time.values >= transient_start(ds)])
plot_range_histogram(cycles["range"], cycles["count"], ax=b)
fig.tight_layout()
