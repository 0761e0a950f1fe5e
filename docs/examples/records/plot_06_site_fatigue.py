"""
Site fatigue of one configuration
=================================

``moorfat site-fatigue``: the chamfered cylinder of ``cylinder-irregular.toml`` over every
Douro sea state and both tide cases of the table (47 x 2 ten-minute records; the table's
Te converted to Tp by ``Tp = Te / 0.9``): the annual damage of its two fatigue components
(the tether and a corroded chain at the power unit), their lives and the energy yield,
with the linear frequency-domain (Dirlik) screening beside the rainflow count. A rerun
computes nothing: every record is in the run's journal.
"""

import os
from pathlib import Path

from moorfat.cli import main

work = Path(os.environ.get("MOORFAT_DOCS_OUT", "moorfat-out"))
work.mkdir(parents=True, exist_ok=True)
os.chdir(work)  # every block below starts with this: the gallery runs each in its own folder
assert main(["examples", "--copy", "examples"]) == 0
assert main(["site-fatigue", "examples/cylinder-irregular.toml", "--site", "douro", "--tp-method", "ratio",
      "--set", "simulation.duration=600", "--out", "site-fatigue"]) == 0

# %%
# Each component's share of the annual damage over the sea-state bins
# (:func:`moorfat.report.plots.site_damage_figure` on the run's ``damage.nc``).
os.chdir(work)
import xarray as xr

from moorfat.report.plots import site_damage_figure

fig = site_damage_figure(xr.load_dataset("site-fatigue/damage.nc"))
