"""
The demo study
==============

``moorfat demo`` runs ``demo.toml``, a reduced campaign 1 of the reference study: the
half-immersed 7.5 m sphere at two centre depths (0 and 7.5 m) x three PTO dampings x no
control or latching, over the six most frequent Douro sea states (Torsethaugen spectra,
10-minute records): 72 records, from the BEM to the energy yield, the tether's rainflow
fatigue (76 mm R4 studless chain, DNV-OS-E301 curve), extreme loads and the ULS check.

From the command line the same study is ``moorfat demo`` (or ``moorfat study
examples/demo.toml --out demo``), which also prints the PDF of the report. Here it runs
from Python, :class:`moorfat.Study`, into the directory ``demo``: a rerun of the finished
study computes nothing and returns its stored tables.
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
print(Path("examples/demo.toml").read_text())

# %%
# Run the study (with the report's evidence: the verification checks, the counted ranges
# of the governing records) and print its summary as ``moorfat study`` does.
os.chdir(work)
result = moorfat.Study.from_toml("examples/demo.toml").run(out="demo", evidence=True)
print_study(result, "demo")

# %%
# One row per configuration of ``configurations.csv`` (the damping-step rows left out):
# effective annual energy, efficiency, the tether's annual damage and fatigue life, the
# largest tension, the 3-hour MPM of the governing sea state, the 50-year tension and the
# ULS utilisation.
os.chdir(work)
import pandas as pd

conf = result.configurations
designs = conf[pd.to_numeric(conf["configuration"], errors="coerce").notna()]
designs[["configuration", "device.immersion", "device.pto_damping", "device.control", "aep_MWh", "efficiency",
         "annual_damage", "fatigue_life_years", "max_tension_N", "mpm_tension_N", "return_tension_50y_N",
         "uls_utilisation", "pareto"]].round(4)

# %%
# Efficiency (absorbed annual energy / available energy per metre of crest x the 15 m
# diameter) by damping, for each immersion and control.
os.chdir(work)
import matplotlib.pyplot as plt

fig, ax = plt.subplots(figsize=(7, 3.5))
for (immersion, control), group in designs.groupby(["device.immersion", "device.control"]):
    ax.plot(group["device.pto_damping"] * 1e-3, group["efficiency"], "o-",
            label=f"immersion {immersion:g} m, {control}")
ax.set_xlabel("PTO damping [kN s/m]")
ax.set_ylabel("efficiency [-]")
ax.legend(fontsize=8)
ax.grid(alpha=0.3)

# %%
# Annual damage against energy: the Pareto front (most energy for the least damage) and
# the recommended design (:func:`moorfat.report.figures.plot_tradeoff`).
os.chdir(work)
from moorfat.report.figures import plot_tradeoff

rec = (result.meta.get("recommended") or {}).get("configuration")
ax = plot_tradeoff(designs["aep_MWh"], designs["annual_damage"], labels=designs["configuration"].astype(str),
                   pareto=designs["pareto"].astype(bool), passed=designs["fatigue_pass"].astype(bool),
                   recommended=None if rec is None else str(rec))

# %%
# The tether's annual damage of the most powerful no-control design over the sea states
# (``damage_by_sea_state.csv``), as a share of its total, on the scatter table's bins.
os.chdir(work)
import numpy as np

from moorfat.report.figures import plot_sea_state_values
from moorfat.waves.scatter import load_scatter_table

table = load_scatter_table("douro")
best = designs[designs["device.control"] == "none"].sort_values("aep_MWh").iloc[-1]["configuration"]
d = result.damage_by_sea_state
d = d[(d["configuration"].astype(str) == str(best)) & (d["component"] == "tether")]
grid = np.full((len(table.periods), len(table.heights)), np.nan)
for _, row in d.iterrows():
    grid[np.argmin(abs(table.periods - row["period"])), np.argmin(abs(table.heights - row["hm0"]))] = \
        row["damage_per_year"] / d["damage_per_year"].sum()
ax = plot_sea_state_values(table.heights, table.periods, grid, label="share of the annual damage [%]", scale=100,
                           title=f"configuration {best}: tether damage by sea state")

# %%
# Extremes of the same design: the MPM of the 3-hour maximum per sea state
# (``extremes.csv``) and the ULS check per component (``uls.csv``).
os.chdir(work)
from moorfat.report.figures import plot_mpm

e = result.extremes[result.extremes["configuration"].astype(str) == str(best)]
ax = plot_mpm(e["hm0"], e["tp"], e["mpm_N"])
result.uls[["configuration", "component", "T_mean_N", "T_dyn_N", "T_design_N", "S_C_N", "utilisation", "pass"]]

# %%
# The verification checks the study ran on its base device (``verification.json``; all
# of them, with their references, on :doc:`/generated/verification`):
os.chdir(work)
import json

checks = json.loads(Path("demo/verification.json").read_text())["checks"]
pd.DataFrame(checks)[["name", "value", "expected", "relative_error", "tolerance", "pass"]]

# %%
# The study's report
# ------------------
# ``moorfat report demo --no-pdf`` writes the self-contained ``report.html`` (``moorfat
# report demo`` the PDF beside it): `the demo's report <../../reports/demo/report.html>`_.
os.chdir(work)
assert main(["report", "demo", "--no-pdf"]) == 0
