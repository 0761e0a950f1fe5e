"""
A record in a regular wave
==========================

The half-immersed 7.5 m sphere of the reference study (60 m of water, 1 MN
pretension, a 150 kN/m spring and a 250 kN s/m PTO damper in the seabed unit) in a
regular wave of 1 m amplitude and 10 s period: ``moorfat simulate`` on the bundled
``sphere-regular.toml``. The first run solves the sphere's BEM (a few seconds, cached
afterwards, see :doc:`/theory/hydrodynamics`); the record itself takes well under a
second.
"""

import os
from pathlib import Path

from moorfat.cli import main

# a working directory (the docs build keeps its own between builds)
work = Path(os.environ.get("MOORFAT_DOCS_OUT", "moorfat-out"))
work.mkdir(parents=True, exist_ok=True)
os.chdir(work)  # every block below starts with this: the gallery runs each in its own folder
assert main(["examples", "--copy", "examples"]) == 0  # the bundled configurations and studies
print(Path("examples/sphere-regular.toml").read_text())

# %%
# Run it: one command, ``moorfat simulate examples/sphere-regular.toml --out
# sphere-regular``. It prints the summary (power, tension statistics) and writes
# ``timeseries.nc`` and ``summary.json``.
os.chdir(work)
assert main(["simulate", "examples/sphere-regular.toml", "--out", "sphere-regular"]) == 0

# %%
# The time series are an xarray Dataset with SI units in the attributes.
os.chdir(work)
import xarray as xr

ds = xr.load_dataset("sphere-regular/timeseries.nc")
ds

# %%
# :func:`moorfat.report.plots.plot_record` draws the free surface, the floater's heave and
# surge, the PTO stroke, the fairlead tension and the absorbed power. The forcing ramps up
# over four wave periods (a half cosine); the response is steady well before the end.
os.chdir(work)
from moorfat.report.plots import plot_record

fig = plot_record(ds)
