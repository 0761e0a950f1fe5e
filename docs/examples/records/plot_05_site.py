"""
A site: scatter table, spectra and the wave resource
====================================================

The bundled Douro table (occurrence of Hm0 x Te at the mouth of the Douro river,
Portugal, 47 sea states), the spectrum shapes a sea state can take, and the annual wave
resource that ``moorfat site`` prints.
"""

import matplotlib.pyplot as plt
import numpy as np

from moorfat.cli import main
from moorfat.report.figures import plot_scatter_occurrence
from moorfat.waves.scatter import load_scatter_table
from moorfat.waves.spectra import spectral_density

assert main(["site", "douro"]) == 0

# %%
# The table as a heat map; the cells above 0.5 % (the selection campaign 1 simulates)
# outlined.
table = load_scatter_table("douro")
percent = 100.0 * table.probability.T  # (period, height) [%]
ax = plot_scatter_occurrence(table.heights, table.periods, percent, simulated=percent > 0.5)

# %%
# The three spectrum shapes at Hm0 = 2 m, Tp = 10 s (DNV-RP-C205 Pierson-Moskowitz and
# JONSWAP, the two-peak Torsethaugen of the reference study).
omega = np.linspace(0.2, 2.0, 400)
fig, ax = plt.subplots(figsize=(7, 3.5))
for kind in ("pierson-moskowitz", "jonswap", "torsethaugen"):
    ax.plot(omega, spectral_density(omega, kind=kind, hm0=2.0, tp=10.0), label=kind)
ax.set_xlabel("omega [rad/s]")
ax.set_ylabel("S [m^2 s/rad]")
ax.legend()
ax.grid(alpha=0.3)
