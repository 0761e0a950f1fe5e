"""
Coefficients from a BEM file: a box barge
=========================================

A hull that is not axisymmetric takes its coefficients from a BEM result file instead of
moorfat's BEM: ``box-barge.toml`` runs a 20 m x 10 m x 4 m box barge from ``box-barge.nc``,
capytaine's own NetCDF of the barge (59 frequencies, 50 m of water). WAMIT and Nemoh
result files are read the same way (see :doc:`/guide/bem_files`).
"""

import os
from pathlib import Path

import matplotlib.pyplot as plt

from moorfat.cli import main
from moorfat.hydro.io import read_bem_file

work = Path(os.environ.get("MOORFAT_DOCS_OUT", "moorfat-out"))
work.mkdir(parents=True, exist_ok=True)
os.chdir(work)  # every block below starts with this: the gallery runs each in its own folder
assert main(["examples", "--copy", "examples"]) == 0

# %%
# The coefficients as moorfat reads them (SI, ``exp(+i w t)``, surge and heave).
os.chdir(work)
bem = read_bem_file("examples/box-barge.nc")
fig, axes = plt.subplots(1, 3, figsize=(10, 3))
for dof in ("surge", "heave"):
    axes[0].plot(bem.omega, bem.added_mass.sel(dof=dof) * 1e-3, label=dof)
    axes[1].plot(bem.omega, bem.radiation_damping.sel(dof=dof) * 1e-3, label=dof)
    axes[2].plot(bem.omega, abs(bem.excitation_force.sel(dof=dof)) * 1e-3, label=dof)
for ax, what in zip(axes, ("added mass [t]", "radiation damping [kN s/m]", "|excitation| [kN/m]")):
    ax.set_xlabel("omega [rad/s]")
    ax.set_ylabel(what)
    ax.grid(alpha=0.3)
axes[0].legend()
fig.tight_layout()

# %%
# The record runs from the file's coefficients exactly as from a BEM solve.
os.chdir(work)
assert main(["simulate", "examples/box-barge.toml", "--out", "box-barge"]) == 0
