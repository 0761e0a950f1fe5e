"""
Campaign 1: immersion x damping x control (reduced)
===================================================

``case-study-1.toml`` is the reference study's first campaign: the 7.5 m sphere at six
centre depths x five PTO dampings x no control or latching over the 24 Douro cells
above 0.5 %, 30-minute records (1 440 records, about 50 s on 2 cores from a cold BEM
cache; its full results are on :doc:`/guide/studies`). Here it is reduced as CI runs it:
the 18 cells above 1.4 % (a cell whose Tp is clipped among them), two immersions, two
dampings and 10-minute records, every code path of the full study kept (steps 0-2,
step 2 choosing otherwise than step 1 where every damping has peaks over the
threshold).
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

# the reductions of .ci/run, as --set options of `moorfat study`
reduced = ["study.min_probability=1.4", "simulation.duration=600", "sweep.device.immersion=[0.0, 3.75]",
           "sweep.device.pto_damping=[1.25e5, 3.75e5]"]
result = moorfat.Study.from_toml("examples/case-study-1.toml", reduced).run(out="case-study-1", evidence=True)
print_study(result, "case-study-1")

# %%
# Efficiency by immersion, damping and control (the study's first table):
os.chdir(work)
import pandas as pd

conf = result.configurations
designs = conf[pd.to_numeric(conf["configuration"], errors="coerce").notna()].copy()
designs["damping [kN s/m]"] = designs["device.pto_damping"] * 1e-3
designs.pivot_table(index="device.immersion", columns=["device.control", "damping [kN s/m]"],
                    values="efficiency").round(3)

# %%
# Effective annual energy and the tether's fatigue life of every design, and the damping
# steps: step 0 the best single damping, step 1 the best damping per sea state, step 2
# the same without peaks of ``T - F_p`` above the threshold where it can.
os.chdir(work)
conf[["configuration", "device.immersion", "device.pto_damping", "device.control", "aep_MWh", "efficiency",
      "fatigue_life_years", "max_tension_N", "peaks_over_threshold_per_year", "pareto"]].round(4)

# %%
# The trade-off of damage against energy, with the Pareto front:
os.chdir(work)
from moorfat.report.figures import plot_tradeoff

ax = plot_tradeoff(designs["aep_MWh"], designs["annual_damage"], labels=designs["configuration"].astype(str),
                   pareto=designs["pareto"].astype(bool), passed=designs["fatigue_pass"].astype(bool))

# %%
# The study's sea states on the Douro table: the 18 simulated cells outlined.
os.chdir(work)
import numpy as np

from moorfat.report.figures import plot_scatter_occurrence
from moorfat.waves.scatter import load_scatter_table

table = load_scatter_table("douro")
cells = result.cases[["hm0", "period"]].drop_duplicates()
simulated = np.zeros((len(table.periods), len(table.heights)), bool)
for _, c in cells.iterrows():
    simulated[np.argmin(abs(table.periods - c["period"])), np.argmin(abs(table.heights - c["hm0"]))] = True
ax = plot_scatter_occurrence(table.heights, table.periods, 100.0 * table.probability.T, simulated=simulated)

# %%
# `The study's report <../../reports/case-study-1/report.html>`_:
os.chdir(work)
assert main(["report", "case-study-1", "--no-pdf"]) == 0
