"""``moorfat spectrum``: evaluate and optionally plot one wave spectrum.

``moorfat spectrum --kind torsethaugen --hs 2 --tp 10 --plot out.png``
"""

from __future__ import annotations

import argparse
import logging

import numpy as np

from ..errors import InputError

logger = logging.getLogger(__name__)


def run(args: argparse.Namespace) -> int:
    """Execute ``moorfat spectrum``; returns the exit status."""
    from ..waves.spectra import (
        DEFAULT_OMEGA,
        moments_on_grid,
        normalise_kind,
        periods_from_moments,
        plot_spectrum,
        spectral_density,
        tp_from_te,
    )

    kind = normalise_kind(args.kind)
    if kind == "tabulated":
        raise InputError("the CLI draws analytic spectra only", key="--kind", value=args.kind)
    periods = {"tp": args.tp, "te": args.te, "t02": args.tz, "t01": args.t01}
    given = {k: v for k, v in periods.items() if v is not None}
    if len(given) != 1:
        raise InputError("give exactly one of --tp, --te, --tz, --t01", key="period", value=sorted(given) or None)
    if args.te is not None and args.tp_method == "ratio":
        given = {"tp": tp_from_te(te=args.te, hm0=args.hs, method="ratio", ratio=args.ratio)}
    omega = DEFAULT_OMEGA if args.omega_max is None else np.linspace(0.01, args.omega_max, 5000)
    s = spectral_density(omega, kind=kind, hm0=args.hs, gamma=args.gamma, normalisation=args.normalisation, **given)
    per = periods_from_moments(moments_on_grid(omega, s))
    peak = float(omega[int(np.argmax(s))])
    print(f"spectrum    {kind}, Hm0 = {args.hs:g} m, " + ", ".join(f"{k} = {v:g} s" for k, v in given.items()))
    print(f"integrated  Hm0 = {per['hm0']:.4f} m, Te = {per['te']:.3f} s, T01 = {per['t01']:.3f} s, "
          f"T02 = {per['t02']:.3f} s, peak at {peak:.4f} rad/s ({2 * np.pi / peak:.3f} s)")
    if args.plot:
        from .main import use_file_backend

        use_file_backend()
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7, 4))
        plot_spectrum(omega, s, ax=ax, label=f"{kind}, Hm0 = {args.hs:g} m")
        ax.set_xlim(0, min(float(omega[-1]), 8 * peak))
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        from ..report.plots import save_figure

        save_figure(fig, args.plot)
        print(f"plot        {args.plot}")
    return 0


def register(subparsers) -> None:
    """Add the ``spectrum`` sub-command to the CLI."""
    from ..inputs.options import number_option

    p = subparsers.add_parser(
        "spectrum",
        help="evaluate (and plot) a wave spectrum",
        description="Evaluate a JONSWAP, Pierson-Moskowitz or Torsethaugen spectrum (DNV-RP-C205) and print its "
                    "integrated Hm0 and periods; --plot draws it.",
    )
    p.add_argument("--kind", default="torsethaugen", help="jonswap, pierson-moskowitz (pm) or torsethaugen")
    p.add_argument("--hs", type=number_option(low=0.0, high=1e3, low_open=True, what="a positive wave height [m]"), required=True, help="significant wave height Hm0 [m]")
    p.add_argument("--tp", type=number_option(low=0.0, high=1e3, low_open=True, what="a positive period [s]"), default=None, help="peak period [s]")
    p.add_argument("--te", type=number_option(low=0.0, high=1e3, low_open=True, what="a positive period [s]"), default=None, help="energy period Tm-1,0 [s]")
    p.add_argument("--tz", type=number_option(low=0.0, high=1e3, low_open=True, what="a positive period [s]"), default=None, help="zero-crossing period T02 [s]")
    p.add_argument("--t01", type=number_option(low=0.0, high=1e3, low_open=True, what="a positive period [s]"), default=None, help="mean period T01 [s]")
    p.add_argument("--gamma", type=number_option(low=1.0, high=20.0, what="a peak enhancement factor"), default=None, help="JONSWAP peak enhancement (default DNV-RP-C205 3.5.5.5)")
    p.add_argument("--tp-method", choices=("moments-clipped", "moments", "ratio"), default="moments-clipped",
                   help="Te -> Tp conversion: the shape's moments (default) or Tp = Te / ratio")
    p.add_argument("--ratio", type=number_option(low=0.0, high=10.0, low_open=True, what="a positive ratio Te/Tp"), default=0.9, help="Te/Tp of --tp-method ratio (default 0.9)")
    p.add_argument("--normalisation", choices=("exact", "dnv"), default="exact",
                   help="A_gamma by integration (exact, default) or DNV's closed form")
    p.add_argument("--omega-max", type=number_option(low=0.0, high=1e3, low_open=True, what="a positive frequency [rad/s]"), default=None, help="upper end of the frequency grid [rad/s]")
    p.add_argument("--plot", default=None, metavar="PNG", help="draw the spectrum to this image file")
    p.set_defaults(func=run)
