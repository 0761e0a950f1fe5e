"""Plots of records, scatter tables and site damage.

The functions drawing one panel take ``ax=None`` (a new figure's axes) and return the
axes; those drawing several panels return the figure. None saves, shows or chooses a
matplotlib backend: :func:`save_figure` is the one place that writes a file, and the
caller (the command line) picks the backend.
"""

from __future__ import annotations


def plot_record(ds, *, variables=("eta", "heave", "surge", "stroke", "tension_fairlead", "pto_power")):
    """Stacked time series of a record from :func:`moorfat.sim.simulation.simulate`.

    If the record has snatch events (end stops, slack line), a last panel zooms on the
    one with the largest peak tension: stroke with the stop positions, and tension.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    has_events = "event_peak_tension" in ds and ds.sizes.get("event", 0) > 0
    n = len(variables) + (1 if has_events else 0)
    fig, axes = plt.subplots(n, 1, figsize=(10, 2.0 * n))
    for ax, name in zip(axes, variables):
        da = ds[name]
        scale, unit = (1e-3, "k" + da.attrs.get("units", "")) if da.attrs.get("units") in ("N", "W") else (1.0, da.attrs.get("units", ""))
        ax.plot(ds["time"].values, da.values * scale, lw=0.6)
        ax.set_ylabel(f"{name}\n[{unit}]")
        ax.grid(alpha=0.3)
    axes[len(variables) - 1].set_xlabel("time [s]")
    if has_events:
        import numpy as np

        k = int(np.argmax(ds["event_peak_tension"].values))
        t_peak = float(ds["event_start"].values[k] + ds["event_rise_time"].values[k])
        win = ds.sel(time=slice(t_peak - 15.0, t_peak + 15.0))
        ax = axes[-1]
        ax.plot(win["time"].values, win["tension_fairlead"].values * 1e-3, "C3", lw=0.9, label="tension [kN]")
        ax.set_ylabel("tension [kN]")
        ax.set_title(f"largest snatch: {ds['event_kind'].values[k]} at t = {t_peak:.1f} s, "
                     f"{ds['event_peak_tension'].values[k] * 1e-6:.2f} MN", fontsize=9)
        ax2 = ax.twinx()
        ax2.plot(win["time"].values, win["stroke"].values, "C0", lw=0.9)
        ax2.set_ylabel("stroke [m]", color="C0")
        ax.set_xlabel("time [s]")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def plot_scatter(table, *, ax=None, percent: bool = True):
    """Draw a scatter table as a labelled heat map.

    Parameters
    ----------
    table : moorfat.waves.table.ScatterTable
        Table to draw.
    ax : matplotlib.axes.Axes, optional
        Axes (a new figure's if None).
    percent : bool
        Show percent (else probability).

    Returns
    -------
    matplotlib.axes.Axes
    """
    import numpy as np

    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    values = table.percent if percent else table.probability
    im = ax.pcolormesh(table.heights, table.periods, np.ma.masked_equal(values.T, 0), shading="nearest")
    ax.figure.colorbar(im, ax=ax, label="occurrence [%]" if percent else "probability [-]")
    ax.set_xlabel(f"{table.height_label} [m]")
    ax.set_ylabel(f"{table.period_label} [s]")
    ax.set_title(table.site)
    return ax


def save_figure(fig, path) -> None:
    """Save a figure to ``path`` atomically (directories created) and close it.

    Raises :class:`moorfat.errors.InputError` for an unknown image format or a path that
    cannot be written (see :func:`moorfat.output.write_figure`).
    """
    import matplotlib.pyplot as plt

    from ..output import write_figure

    try:
        write_figure(path, fig, dpi=110)
    finally:
        plt.close(fig)


def plot_site_damage(damage, *, component: str | None = None, ax=None):
    """Where the annual damage of a site comes from: a heat map over the sea-state bins.

    Each selected sea state of a :func:`moorfat.studies.site_fatigue.run_site_fatigue` result is
    drawn at its (Hm0, period) bin with its share of the component's annual damage
    (summed over tide cases), the number printed in the cell.

    Parameters
    ----------
    damage : xarray.Dataset
        ``SiteFatigue.damage`` (``damage_per_year`` over ``sea_state``, ``tide``,
        ``component``; coordinates ``hm0`` [m] and ``period`` [s]).
    component : str, optional
        Component name (default the first).
    ax : matplotlib.axes.Axes, optional
        Axes (a new figure's if None).

    Returns
    -------
    matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt
    import numpy as np

    name = str(damage["component"].values[0]) if component is None else component
    per = damage["damage_per_year"].sel(component=name).sum("tide").values
    total = float(np.nansum(per))
    hm0, period = damage["hm0"].values, damage["period"].values
    heights, periods = np.unique(hm0), np.unique(period)
    grid = np.full((periods.size, heights.size), np.nan)
    for h, t, d in zip(hm0, period, per):
        grid[np.searchsorted(periods, t), np.searchsorted(heights, h)] = d / total * 100.0 if total > 0 else np.nan
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 4.5))
    im = ax.pcolormesh(heights, periods, np.ma.masked_invalid(grid), shading="nearest", cmap="magma_r")
    ax.figure.colorbar(im, ax=ax, label="share of the annual damage [%]")
    top = np.nanmax(grid) if np.isfinite(grid).any() else 1.0
    for i, t in enumerate(periods):
        for j, h in enumerate(heights):
            if np.isfinite(grid[i, j]) and grid[i, j] >= 0.5:
                ax.text(h, t, f"{grid[i, j]:.0f}", ha="center", va="center", fontsize=7,
                        color="white" if grid[i, j] > 0.6 * top else "black")
    label = damage["period"].attrs.get("long_name", "period").replace(" bin", "")
    ax.set_xlabel("Hm0 [m]")
    ax.set_ylabel(f"{label} [s]")
    ax.set_title(f"{damage.attrs.get('site', '')}: {name}, {total:.3g} per year", fontsize=9)
    return ax


def site_damage_figure(damage, *, components=None):
    """One :func:`plot_site_damage` panel per component, stacked.

    Parameters
    ----------
    damage : xarray.Dataset
        ``SiteFatigue.damage``.
    components : sequence of str, optional
        Components to draw (default all).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    names = [str(c) for c in damage["component"].values] if components is None else list(components)
    fig, axes = plt.subplots(len(names), 1, figsize=(7, 4.0 * len(names)), squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        plot_site_damage(damage, component=name, ax=ax)
    fig.tight_layout()
    return fig
