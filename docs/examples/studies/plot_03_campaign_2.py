"""
Campaign 2: the realistic device with end stops and tides (reduced)
===================================================================

``case-study-2.toml`` is the reference study's second campaign: the chamfered cylinder
with the study's damper end stops (5e7 N s/m, 2.5 m stroke), loss factor 0.5 and
400 kW rated power, 30 dampings over all 47 Douro cells, low and high tide weighted
equally with the mean level as the reference case, 15-minute records, extreme loads
with the IFORM contour and the ULS check (4 230 records plus 180 on the contour; its
full results are on :doc:`/guide/studies`). Reduced as CI runs it: the 18 cells above
1.4 % and three dampings around the optimum; the tides, the contour's design points and
the 15-minute records their upper-tail fits need are kept.
"""

import os
from pathlib import Path

import moorfat
from moorfat.cli import main
from moorfat.cli.study import print_study

work = Path(os.environ.get("MOORFAT_DOCS_OUT", "moorfat-out"))
work.mkdir(parents=True, exist_ok=True)
os.chdir(work)  # every block below starts with this: the gallery runs each in its own folder
assert main(["examples", "--copy", "examples"]) == 0

reduced = ["study.min_probability=1.4", "sweep.device.pto_damping=[4e5, 1.8e6, 3e6]"]  # as .ci/run
result = moorfat.Study.from_toml("examples/case-study-2.toml", reduced).run(out="case-study-2", evidence=True)
print_study(result, "case-study-2")

# %%
# Effective and absorbed annual energy, efficiency, the tide loss and the end-stop hits
# per year of each damping, and the damping steps 0-2:
os.chdir(work)
result.configurations[["configuration", "device.pto_damping", "aep_MWh", "aep_absorbed_MWh", "efficiency",
                       "tide_loss", "end_stop_hits_per_year", "peaks_over_threshold_per_year"]].round(4)

# %%
# The tide cases of every configuration: the translator's static position moves with
# the level against stops fixed in the power unit (``tides.csv``).
os.chdir(work)
result.tides.round(3)

# %%
# Extreme loads: the MPM of the governing cell, the 50-year tension long term and on the
# IFORM contour, and the ULS utilisation. The study's damper stop makes every contact a
# tension spike of stop damping x stroke rate, so no chain passes.
os.chdir(work)
result.configurations[["configuration", "device.pto_damping", "max_tension_N", "mpm_tension_N",
                       "return_tension_50y_N", "contour_tension_50y_N", "uls_utilisation"]].dropna(
    subset=["mpm_tension_N"])

# %%
# The largest snatch event of the weighted records, from the study's evidence
# (``excerpt.nc``): the tension, the stroke and the stop contacts
# (:func:`moorfat.report.figures.plot_tension_excerpt`).
os.chdir(work)
import xarray as xr

from moorfat.report.figures import plot_tension_excerpt

ex = xr.load_dataset("case-study-2/excerpt.nc")
ax = plot_tension_excerpt(ex["time"], ex["tension_fairlead"], stroke=ex["stroke"],
                          line_state=ex["line_state"] if "line_state" in ex else None)

# %%
# Step 1's damping per sea state at each tide case (``optimal_damping.csv``):
os.chdir(work)
import numpy as np
import pandas as pd

from moorfat.report.figures import plot_sea_state_values
from moorfat.waves.scatter import load_scatter_table
import matplotlib.pyplot as plt

table = load_scatter_table("douro")
opt = result.optimal_damping
step1 = opt[opt["step"] == "step1"]
tides = sorted(step1["tide"].unique())
fig, axes = plt.subplots(1, len(tides), figsize=(5 * len(tides), 3.6), squeeze=False)
for ax, tide in zip(axes[0], tides):
    grid = np.full((len(table.periods), len(table.heights)), np.nan)
    for _, row in step1[step1["tide"] == tide].iterrows():
        grid[np.argmin(abs(table.periods - row["period"])), np.argmin(abs(table.heights - row["hm0"]))] = \
            row["device.pto_damping"]
    plot_sea_state_values(table.heights, table.periods, grid, label="PTO damping [kN s/m]", scale=1e-3,
                          fmt="{:.0f}", cmap="viridis", title=f"step 1, tide case {tide}", ax=ax)
fig.tight_layout()

# %%
# `The study's report <../../reports/case-study-2/report.html>`_:
os.chdir(work)
assert main(["report", "case-study-2", "--no-pdf"]) == 0
