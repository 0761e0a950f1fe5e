"""
End stops and snatch loads
==========================

The realistic chamfered cylinder of the reference study with a 2.5 m stroke between the
power unit's end stops (``cylinder-endstops.toml``: Hm0 4.25 m, the recommended
``spring_damper`` buffer stop, a 76 mm chain tether). When the translator reaches a
stop, or the line goes slack and re-tightens, the tension jumps: a snatch load. The
integrator records each event and the tension's turning points at every sub-step, so
the peaks are counted at their true height (see :doc:`/theory/end_stops`).
"""

import json
import os
from pathlib import Path

from moorfat.cli import main

work = Path(os.environ.get("MOORFAT_DOCS_OUT", "moorfat-out"))
work.mkdir(parents=True, exist_ok=True)
os.chdir(work)  # every block below starts with this: the gallery runs each in its own folder
assert main(["examples", "--copy", "examples"]) == 0
assert main(["simulate", "examples/cylinder-endstops.toml", "--out", "endstops"]) == 0

# %%
# The summary counts the stop hits and slack events and keeps the largest snatch peak.
os.chdir(work)
summary = json.loads(Path("endstops/summary.json").read_text())
{k: summary[k] for k in ("end_stop_hits_upper", "end_stop_hits_lower", "slack_events", "max_snatch_tension_N",
                         "max_tension_N", "mean_power_W", "mean_effective_power_W")}

# %%
# The record; its last panel zooms on the event with the largest peak: the stroke
# against the stop and the tension.
os.chdir(work)
import xarray as xr

from moorfat.report.plots import plot_record

ds = xr.load_dataset("endstops/timeseries.nc")
fig = plot_record(ds, variables=("eta", "heave", "stroke", "tension_fairlead"))

# %%
# The event table of the record: kind, start, end, peak tension and rise time of each,
# the largest first.
os.chdir(work)
events = ds[["event_kind", "event_start", "event_end", "event_peak_tension", "event_rise_time"]].to_dataframe()
events.sort_values("event_peak_tension", ascending=False).head(8)
