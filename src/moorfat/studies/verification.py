"""Verification checks of a study's base device, for the report's verification section.

Each ``check_*`` function computes one family of checks against an independent reference
and returns a list of check dicts; :func:`verify` runs them all for a study and returns
the content of the study's ``verification.json``::

    {"checks": [{"name", "what", "reference", "value", "expected", "relative_error",
                 "tolerance", "pass", "units"}, ...],
     "skipped": [{"name", "reason"}, ...], "wall_seconds": float}

``value`` is moorfat's number, ``expected`` the reference's, ``relative_error`` is
``|value - expected| / |expected|`` and ``pass`` is ``relative_error <= tolerance``.
Non-finite numbers are written as ``None`` (JSON ``null``).

The checks
----------
* BEM against Hulme (1982), floating hemisphere in deep water: added mass and radiation
  damping in heave and surge (:func:`check_bem_hulme`), with the study's BEM mesh size.
* Time domain against the linear frequency domain (:func:`check_time_vs_frequency`):
  heave, tension amplitude and mean power of the device in a small regular wave.
* Step convergence (:func:`check_step_convergence`): rainflow damage per component and
  the largest snatch (or tension) peak of one short irregular record at the study's step
  and at half of it.
* Spectral against rainflow damage (:func:`check_spectral_vs_rainflow`): the linear
  frequency-domain Dirlik estimate of the annual damage against the time-domain rainflow
  result, both read from the study's ``annual.csv`` table (valid for a linear response
  only: end-stop contact and slack make them differ, which this check then shows).
* MoorDyn against the spring line (:func:`check_moordyn`): a device whose tether is a
  described line (``device.tether_material``) with a ``translator_mass`` runs one record
  both ways, moorfat's massless spring line and the MoorDyn lumped-mass line
  (:func:`moorfat.sim.line_reference.compare_with_spring_line`): largest tension and damage per
  component within 10 %, with the line's axial travel time against the snatch rise times
  stated (when the travel time approaches a rise time the line's own dynamics explain a
  difference). Skipped without the optional ``moordyn`` package.

All of it takes a few seconds once the BEM results are cached.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..constants import G, RHO
from ..datafiles import package_data
from ..output import plain_json

logger = logging.getLogger(__name__)

__all__ = ["verify", "check_bem_hulme", "check_time_vs_frequency", "check_step_convergence",
           "check_spectral_vs_rainflow", "check_moordyn", "make_check", "hulme_table"]



#: Longest record of the MoorDyn check [s] (its record runs at about 15 x real time).
MOORDYN_RECORD_SECONDS = 300.0


def _moordyn_available() -> bool:
    from ..lines.moordyn import moordyn_available

    return moordyn_available()


def _num(value: Any) -> float | None:
    try:
        v = float(value)
    except (TypeError, ValueError):
        return None
    return plain_json(v, nonfinite="null")


def make_check(name: str, *, what: str, reference: str, value: float, expected: float, tolerance: float,
               units: str) -> dict[str, Any]:
    """One check as a plain dict (the ``verification.json`` entry).

    Parameters
    ----------
    name : str
        Short identifier, e.g. ``"bem_hulme.heave.added_mass"``.
    what : str
        What was compared, in words (conditions, where the worst point sits).
    reference : str
        The independent reference (publication, solver, setting).
    value, expected : float
        moorfat's result and the reference value [``units``].
    tolerance : float
        Largest allowed relative error [-].
    units : str
        Units of ``value`` and ``expected``.

    Returns
    -------
    dict
        With ``relative_error`` ``|value - expected| / |expected|`` [-] and ``pass``.
    """
    value_f, expected_f = float(value), float(expected)
    if expected_f != 0 and math.isfinite(expected_f) and math.isfinite(value_f):
        rel = abs(value_f - expected_f) / abs(expected_f)
    elif value_f == expected_f:
        rel = 0.0
    else:
        rel = math.nan
    return {"name": name, "what": what, "reference": reference, "value": _num(value_f),
            "expected": _num(expected_f), "relative_error": _num(rel), "tolerance": float(tolerance),
            "pass": bool(math.isfinite(rel) and rel <= tolerance), "units": units}


# ============================================================================ BEM vs Hulme
def hulme_table() -> dict[str, np.ndarray]:
    """Hulme (1982) Tables 1 (heave) and 2 (surge), floating hemisphere in deep water.

    Returns
    -------
    dict
        ``{"heave": array, "surge": array}``, each of shape (n, 3): ``kR`` [-], added
        mass ``mu = A / (rho 2/3 pi R^3)`` [-], damping
        ``lambda = B / (rho 2/3 pi R^3 omega)`` [-] (NaN where not tabulated).
    """
    out: dict[str, list] = {}
    rows = [ln.split(",") for ln in package_data("hulme1982_hemisphere.csv").read_text().splitlines()
            if ln.strip() and not ln.startswith("#")]
    head, body = rows[0], rows[1:]
    if head != ["mode", "kR", "mu", "lambda"]:  # pragma: no cover - the bundled file
        raise RuntimeError(f"unexpected header of the Hulme table: {head}")
    for mode, kr, mu, lam in body:
        out.setdefault(mode, []).append((float(kr), float(mu), float(lam) if lam else math.nan))
    return {m: np.array(v) for m, v in out.items()}


def check_bem_hulme(*, radius: float = 7.5, panel_size: float | None = None, omega_max: float | None = None,
                    rho: float = RHO, g: float = G, cache_dir: str | None = None,
                    tolerance: float = 0.05) -> list[dict[str, Any]]:
    """moorfat's BEM (capytaine) against Hulme (1982) for the floating hemisphere.

    The half-immersed sphere of ``radius`` in deep water is solved at the tabulated
    ``kR = omega^2 R / g`` (0.1 <= kR <= 2, below ``omega_max``), with the lid; for each
    of heave and surge added mass and damping the point of largest relative deviation is
    reported (points where the coefficient is below 0.02 are left out of the relative
    measure: there an absolute error of the table's last digit dominates).

    Parameters
    ----------
    radius : float
        Sphere radius [m] (the coefficients are dimensionless; the mesh is not).
    panel_size : float, optional
        BEM panel size [m] (the study's; default the solver's).
    omega_max : float, optional
        Highest frequency to check [rad/s] (the study's BEM grid).
    rho, g : float
        Water density [kg/m^3] and gravity [m/s^2].
    cache_dir : str, optional
        BEM cache directory.
    tolerance : float
        Relative tolerance [-] (5 %, as the project's test).

    Returns
    -------
    list of dict
        Four checks (heave and surge, added mass and damping), units ``"1"``.
    """
    from ..model.geometry import Floater
    from ..hydro.bem import solve_bem

    ref = hulme_table()
    kr_all = np.union1d(ref["heave"][:, 0], ref["surge"][:, 0])
    keep = (kr_all >= 0.1) & (kr_all <= 2.0)
    if omega_max is not None:
        keep &= np.sqrt(kr_all * g / radius) <= omega_max * (1 + 1e-12)
    kr = kr_all[keep]
    omega = np.sqrt(kr * g / radius)
    kw = {} if panel_size is None else {"panel_size": float(panel_size)}
    ds = solve_bem(Floater("sphere", radius=radius), immersion=0.0, water_depth=np.inf, omega=omega, rho=rho, g=g,
                   lid=True, cache_dir=cache_dir, **kw)
    norm = rho * 2.0 / 3.0 * math.pi * radius**3
    mesh = f"{ds.attrs.get('n_panels')} hull + {ds.attrs.get('n_lid_panels')} lid panels"
    checks = []
    for dof in ("heave", "surge"):
        table = ref[dof]
        table = table[np.isin(table[:, 0], kr)]
        idx = np.searchsorted(kr, table[:, 0])
        mu = ds["added_mass"].sel(dof=dof).values[idx] / norm
        lam = ds["radiation_damping"].sel(dof=dof).values[idx] / (norm * omega[idx])
        for quantity, got, col, symbol in (("added_mass", mu, 1, "mu"), ("damping", lam, 2, "lambda")):
            want = table[:, col]
            ok = np.isfinite(want) & (np.abs(want) > 0.02)
            if not ok.any():
                continue
            rel = np.abs(got[ok] - want[ok]) / np.abs(want[ok])
            k = int(np.argmax(rel))
            checks.append(make_check(
                f"bem_hulme.{dof}.{quantity}",
                what=(f"hemisphere R = {radius:g} m, deep water, {dof} {quantity.replace('_', ' ')} {symbol} "
                      f"(worst of {int(ok.sum())} points, at kR = {table[ok][k, 0]:g}); {mesh}"),
                reference=f"Hulme (1982) J. Fluid Mech. 121, Table {1 if dof == 'heave' else 2}",
                value=float(got[ok][k]), expected=float(want[ok][k]), tolerance=tolerance, units="1"))
    return checks


# ============================================================================ TD vs FD
def _harmonic(t: np.ndarray, y: np.ndarray, omega: float, t_from: float) -> complex:
    """Complex amplitude of the ``omega`` harmonic of ``y`` over whole periods after ``t_from``."""
    period = 2.0 * math.pi / omega
    n = int((t[-1] - t_from) / period)
    sel = t >= t[-1] - n * period
    tt, yy = t[sel][:-1], y[sel][:-1]
    return complex(2.0 * np.mean(yy * np.exp(-1j * omega * tt)))


def check_time_vs_frequency(point, hydro, *, omega: float | None = None, amplitude: float = 0.05,
                            dt: float = 0.05, duration: float = 900.0, tolerance: float = 0.03) -> list[dict[str, Any]]:
    """The time-domain simulator against the linear frequency domain in a small regular wave.

    The device at its operating point (latching control switched off; end stops stay, a
    small wave does not reach them) is run in a regular wave of ``amplitude``; the steady heave and fairlead tension
    amplitudes (harmonic projection over whole periods of the second half) and the mean
    PTO power are compared with :func:`moorfat.sim.frequency_domain.response`.

    Parameters
    ----------
    point : moorfat.model.statics.OperatingPoint
        The device in its water.
    hydro : moorfat.hydro.radiation.HydroModel
        Its hydrodynamic model.
    omega : float, optional
        Wave frequency [rad/s]; default the undamped heave natural frequency, clipped to
        0.3-1.5 rad/s and to the BEM grid.
    amplitude : float
        Wave amplitude [m] (small: the linear limit).
    dt : float
        Time step [s].
    duration : float
        Record length [s]; the comparison uses the time after ``duration / 2``.
    tolerance : float
        Relative tolerance [-] (3 %, as the project's test).

    Returns
    -------
    list of dict
        Heave amplitude [m], tension amplitude [N], mean power [W].
    """
    from ..sim.frequency_domain import natural_frequencies, response
    from ..sim.simulation import SimulationSettings, simulate
    from ..waves.synthesis import regular_wave

    dev = point.with_device(control="none") if point.device.control != "none" else point
    if omega is None:
        omega = float(np.clip(natural_frequencies(dev, hydro)["heave"], 0.3, 1.5))
    omega = float(np.clip(omega, hydro.omega[0], hydro.omega[-1]))
    period = 2.0 * math.pi / omega
    ds = simulate(dev, hydro, regular_wave(amplitude=amplitude, period=period),
                  SimulationSettings(duration=duration, dt=dt, ramp_duration=5 * period))
    t = ds["time"].values
    t_from = 0.5 * duration
    ref = response(dev, hydro, [omega])
    heave = abs(_harmonic(t, ds["heave"].values, omega, t_from))
    tension = abs(_harmonic(t, ds["tension_fairlead"].values, omega, t_from))
    power = float(ds["pto_power"].values[t >= t_from].mean())
    cond = (f"regular wave a = {amplitude:g} m, omega = {omega:.3f} rad/s (T = {period:.2f} s), dt = {dt:g} s, "
            f"{duration:g} s record, steady state after {t_from:g} s"
            + ("; latching off" if dev is not point else ""))
    reference = "linear frequency domain (moorfat.sim.frequency_domain.response, same BEM)"
    return [
        make_check("td_vs_fd.heave", what=f"heave amplitude; {cond}", reference=reference, value=heave,
                   expected=abs(ref.heave[0]) * amplitude, tolerance=tolerance, units="m"),
        make_check("td_vs_fd.tension", what=f"dynamic fairlead tension amplitude; {cond}", reference=reference,
                   value=tension, expected=abs(ref.tension[0]) * amplitude, tolerance=tolerance, units="N"),
        make_check("td_vs_fd.power", what=f"mean absorbed PTO power; {cond}", reference=reference, value=power,
                   expected=float(ref.power[0]) * amplitude**2, tolerance=tolerance, units="W"),
    ]


# ============================================================================ step convergence
def check_step_convergence(spec, hydro=None, *, hm0: float, tp: float, duration: float = 600.0,
                           dt: float | None = None, tolerance: float = 0.05) -> list[dict[str, Any]]:
    """Rainflow damage and snatch peaks of one short record at the study's step and half of it.

    The record of ``spec`` (its device, components, seed and settings) in the sea state
    (``hm0``, ``tp``) is run for ``duration`` at ``dt`` and at ``dt / 2`` (output step
    halved too); ``value`` is the result at ``dt``, ``expected`` the one at ``dt / 2``.

    Parameters
    ----------
    spec : moorfat.sim.record.RecordSpec
        The study's base record (irregular waves, ``[fatigue]`` components).
    hydro : moorfat.hydro.radiation.HydroModel, optional
        Its hydrodynamic model (default :func:`moorfat.studies.pool.hydro_for_spec`).
    hm0, tp : float
        Significant wave height [m] and peak period [s] of the record (e.g. the study's
        governing sea state).
    duration : float
        Record length [s].
    dt : float, optional
        Coarse step [s]; default the spec's.
    tolerance : float
        Relative tolerance [-].

    Returns
    -------
    list of dict
        Damage per component [-] and the largest snatch peak [N] (the largest tension
        when the record has no stop contact or slack event).
    """
    import json

    from .pool import fatigue_columns, hydro_for_spec, run_record

    hydro = hydro if hydro is not None else hydro_for_spec(spec)
    coarse = float(spec.settings.dt if dt is None else dt)
    out_step = spec.settings.output_step
    base = spec.with_waves(hs=float(hm0), tp=float(tp))
    runs = {}
    for step in (coarse, coarse / 2.0):
        s = base.with_settings(duration=float(duration), dt=step,
                               output_step=None if out_step is None else out_step * step / coarse)
        ds = run_record(s, hydro)
        summary = json.loads(ds.attrs["summary"])
        runs[step] = (summary, fatigue_columns(ds, s) if s.fatigue else {})
    (s1, f1), (s2, f2) = runs[coarse], runs[coarse / 2.0]
    cond = (f"Hm0 = {hm0:g} m, Tp = {tp:.2f} s, seed {spec.effective_seed}, {duration:g} s record: "
            f"dt = {coarse:g} s against dt = {coarse / 2:g} s")
    reference = f"the same record at dt = {coarse / 2:g} s"
    checks = []
    for comp, _signal in spec.fatigue:
        key = f"fatigue.{comp.name}.damage_per_record"
        checks.append(make_check(f"step.damage.{comp.name}", what=f"rainflow damage of {comp.name}; {cond}",
                                 reference=reference, value=f1[key], expected=f2[key], tolerance=tolerance, units="1"))
    if s1.get("max_snatch_tension_N") is not None and s2.get("max_snatch_tension_N") is not None:
        name, label = "max_snatch_tension_N", "largest snatch peak (stop contact or re-tightening)"
    else:
        name, label = "max_tension_N", "largest fairlead tension (no snatch event in the record)"
    checks.append(make_check(f"step.{name.removesuffix('_N')}", what=f"{label}; {cond}", reference=reference,
                             value=s1[name], expected=s2[name], tolerance=tolerance, units="N"))
    return checks


# ============================================================================ MoorDyn vs spring line
def check_moordyn(spec, hydro=None, *, hm0: float, tp: float, duration: float = 600.0,
                  tolerance: float = 0.10) -> list[dict[str, Any]]:
    """The spring line against the MoorDyn lumped-mass line on one record of the base device.

    Parameters
    ----------
    spec : moorfat.sim.record.RecordSpec
        The study's base record; its device's tether must be a described line
        (``tether_material``) and have a ``translator_mass`` [kg].
    hydro : moorfat.hydro.radiation.HydroModel, optional
        Its hydrodynamic model.
    hm0, tp : float
        Sea state of the record [m], [s].
    duration : float
        Record length [s].
    tolerance : float
        Relative tolerance [-] (10 %).

    Returns
    -------
    list of dict
        ``moordyn.max_tension`` [N] and ``moordyn.damage.<component>`` [-]: ``value`` the
        MoorDyn line's, ``expected`` the spring line's; ``what`` states the line's axial
        travel time, the stop contact's and the slack snatch's rise times, and, where a
        check fails, the dynamics that make them differ. Empty (the family is skipped)
        without a described line, a translator mass or the ``moordyn`` package.
    """
    from dataclasses import replace

    from ..lines.moordyn import moordyn_available, moordyn_line
    from ..sim.line_reference import compare_with_spring_line
    from ..waves.specs import wave_components
    from .pool import hydro_for_spec

    device = spec.device
    if device.tether_line is None or device.translator_mass is None or not moordyn_available():
        return []
    hydro = hydro if hydro is not None else hydro_for_spec(spec)
    base = spec.with_waves(hs=float(hm0), tp=float(tp)).with_settings(duration=float(duration))
    point = base.operating_point
    if device.tether_model == "moordyn":
        point = replace(point, device=device.with_(tether_model="coupled"))
    settings = base.settings
    waves = wave_components(base.run_waves, duration=settings.n_steps * settings.dt, source=base.source)
    line = moordyn_line(device.tether_line, ea=device.tether_ea, n_segments=device.tether_segments)
    out = compare_with_spring_line(point, hydro, waves, line, translator_mass=float(device.translator_mass),
                                   settings=settings, components=[c for c, _ in spec.fatigue])
    t = out["times"]
    cond = (f"Hm0 = {hm0:g} m, Tp = {tp:.2f} s, seed {spec.effective_seed}, {duration:g} s record, "
            f"{line.n_segments}-segment {device.tether_material} line, translator {device.translator_mass:g} kg; "
            f"axial travel time {t['travel_time']:.3g} s against the stop-contact rise time "
            f"{t['stop_rise_time']:.3g} s and the slack snatch's {t['slack_maxwell_time']:.3g} s (PTO on the line) / "
            f"{t['slack_translator_time']:.3g} s (translator on the line)")
    reference = "MoorDyn lumped-mass line (moorfat.sim.moordyn) against moorfat's massless spring line"

    def why(value: float, expected: float) -> str:
        if expected and abs(value / expected - 1.0) <= tolerance:
            return ""
        slow = t["travel_time"] >= 0.2 * min(t["slack_maxwell_time"], t["slack_translator_time"])
        return ("; differs: " + ("the line's axial travel time is of the order of the slack snatch's rise, so the "
                                 "line's own wave dynamics and the translator's mass shape that peak" if slow else
                                 "the translator's mass, the line's weight, drag and internal damping act in the "
                                 "MoorDyn record and not in the spring line"))

    a, b = out["moordyn"], out["spring"]
    differ = why(a["max_tension_N"], b["max_tension_N"])
    checks = [make_check("moordyn.max_tension", what=f"largest fairlead tension; {cond}{differ}", reference=reference,
                         value=a["max_tension_N"], expected=b["max_tension_N"], tolerance=tolerance, units="N")]
    for comp, signal in spec.fatigue:
        da, db = a["damage"][comp.name][signal], b["damage"][comp.name]["tension_fairlead"]
        checks.append(make_check(f"moordyn.damage.{comp.name}", what=f"rainflow damage of {comp.name} ({signal}); "
                                 f"{cond}{why(da, db)}", reference=reference, value=da, expected=db,
                                 tolerance=tolerance, units="1"))
    return checks


# ============================================================================ spectral vs rainflow
def check_spectral_vs_rainflow(annual, *, configuration: Any = None, tolerance: float = 0.10) -> list[dict[str, Any]]:
    """Dirlik (linear frequency domain) against rainflow (time domain) annual damage.

    Reads the columns ``damage_per_year_dirlik`` and ``damage_per_year`` of a study's
    ``annual.csv`` table; both are the study's numbers, nothing is recomputed.

    Parameters
    ----------
    annual : pandas.DataFrame
        The ``annual.csv`` table (columns ``configuration``, ``component``,
        ``damage_per_year``, ``damage_per_year_dirlik``) or, for one configuration, a
        table indexed by component.
    configuration : optional
        Which configuration's rows (default the first).
    tolerance : float
        Relative tolerance [-]; the linear estimate matches rainflow within a few percent
        for a linear response only (no stop contact, no slack).

    Returns
    -------
    list of dict
        One per component with a finite Dirlik estimate, units ``"1/year"``.
    """
    import pandas as pd

    frame = pd.DataFrame(annual)
    if "component" not in frame.columns:
        frame = frame.reset_index().rename(columns={"index": "component"})
    if "damage_per_year_dirlik" not in frame:
        return []
    if "configuration" in frame:
        configs = frame["configuration"].astype(str)
        wanted = configs.iloc[0] if configuration is None else str(configuration)
        frame = frame[configs == wanted]
        where = f"configuration {wanted}: "
    else:
        where = ""
    checks = []
    for _, row in frame.iterrows():
        dk, rf = _num(row["damage_per_year_dirlik"]), _num(row["damage_per_year"])
        if dk is None or rf is None:
            continue
        checks.append(make_check(
            f"spectral.dirlik.{row['component']}",
            what=(f"{where}annual damage of {row['component']}, Dirlik from the linear tension spectra against "
                  "rainflow of the simulated records (agree for a linear response only)"),
            reference="rainflow count of the time-domain records (annual.csv damage_per_year)",
            value=dk, expected=rf, tolerance=tolerance, units="1/year"))
    return checks


# ============================================================================ all of it
def verify(spec, *, annual=None, sea_state: tuple[float, float] | None = None, hydro=None,
           configuration: Any = None, record_duration: float = 600.0,
           tolerances: Mapping[str, float] | None = None, cache_dir: str | None = None,
           skip: Sequence[str] = ()) -> dict[str, Any]:
    """Every verification check of a study's base device: the ``verification.json`` content.

    Parameters
    ----------
    spec : moorfat.sim.record.RecordSpec
        The study's base record (device at the mean level, BEM settings, simulation
        settings, fatigue components, irregular waves).
    annual : pandas.DataFrame, optional
        The study's ``annual.csv`` table, for the spectral-vs-rainflow checks.
    sea_state : (float, float), optional
        ``(hm0 [m], tp [s])`` of the step-convergence record, e.g. the governing sea
        state; default the spec's own ``[waves]`` (``hs`` and ``tp``).
    hydro : moorfat.hydro.radiation.HydroModel, optional
        The base device's model (default :func:`moorfat.studies.pool.hydro_for_spec`).
    configuration : optional
        Configuration of ``annual`` to compare (default the first).
    record_duration : float
        Length of the step-convergence record [s].
    tolerances : mapping, optional
        Override the relative tolerances by family: ``"bem"``, ``"td_vs_fd"``,
        ``"step"``, ``"spectral"``, ``"moordyn"`` [-].
    cache_dir : str, optional
        BEM cache directory for the Hulme check (default the spec's, else the default).
    skip : sequence of str
        Families not to run (same names as ``tolerances``).

    Returns
    -------
    dict
        ``{"checks": [...], "skipped": [{"name", "reason"}], "wall_seconds": float}``.
    """
    from .pool import hydro_for_spec

    t0 = time.perf_counter()
    tol = {"bem": 0.05, "td_vs_fd": 0.03, "step": 0.05, "spectral": 0.10, "moordyn": 0.10, **(tolerances or {})}
    checks: list[dict] = []
    skipped: list[dict] = []
    bem = spec.hydro_section
    cache = cache_dir if cache_dir is not None else bem.get("cache_dir")

    def run(name: str, fn) -> None:
        if name in skip:
            skipped.append({"name": name, "reason": "not asked for"})
            return
        t = time.perf_counter()
        try:
            found = fn()
        except Exception as exc:  # noqa: BLE001 - a check that cannot run is reported, not raised
            logger.warning("verification %s failed to run: %s", name, exc)
            skipped.append({"name": name, "reason": f"{type(exc).__name__}: {exc}"})
            return
        if not found:
            skipped.append({"name": name, "reason": "nothing to compare"})
        checks.extend(found)
        logger.info("verification %s: %d checks in %.2f s", name, len(found), time.perf_counter() - t)

    if "file" in bem:  # the Hulme check verifies moorfat's own BEM, which a file-based model does not use
        skipped.append({"name": "bem", "reason": f"coefficients read from {Path(str(bem['file'])).name}, "
                                                 "not solved by moorfat's BEM"})
    else:
        run("bem", lambda: check_bem_hulme(radius=float(spec.device.floater.max_radius), panel_size=bem.get("panel_size"),
                                           omega_max=float(bem["omega_max"]), rho=spec.environment.rho, g=spec.environment.g,
                                           cache_dir=cache, tolerance=tol["bem"]))
    model = None

    def hydro_model():
        nonlocal model
        if model is None:
            model = hydro if hydro is not None else hydro_for_spec(spec)
        return model

    run("td_vs_fd", lambda: check_time_vs_frequency(spec.operating_point, hydro_model(), dt=float(spec.settings.dt),
                                                    tolerance=tol["td_vs_fd"]))
    if sea_state is None:
        waves = spec.waves_section
        if "hs" in waves and "tp" in waves:
            sea_state = (float(waves["hs"]), float(waves["tp"]))
    if sea_state is None:
        skipped.append({"name": "step", "reason": "no sea state given and the spec's waves have no hs and tp"})
    else:
        run("step", lambda: check_step_convergence(spec, hydro_model(), hm0=sea_state[0], tp=sea_state[1],
                                                   duration=record_duration, tolerance=tol["step"]))
        if spec.device.tether_line is None:
            skipped.append({"name": "moordyn", "reason": "the tether is not a described line (device.tether_material)"})
        elif not _moordyn_available():
            skipped.append({"name": "moordyn", "reason": "the optional MoorDyn package is not installed "
                                                         "(pip install \"moorfat[moordyn]\")"})
        elif spec.device.translator_mass is None:
            skipped.append({"name": "moordyn", "reason": "no device.translator_mass for the MoorDyn line's translator"})
        else:
            # at most 300 s: the MoorDyn record runs at about 15 x real time (moorfat bench)
            run("moordyn", lambda: check_moordyn(spec, hydro_model(), hm0=sea_state[0], tp=sea_state[1],
                                                 duration=min(record_duration, MOORDYN_RECORD_SECONDS),
                                                 tolerance=tol["moordyn"]))
    if annual is None:
        skipped.append({"name": "spectral", "reason": "no annual damage table given"})
    else:
        run("spectral", lambda: check_spectral_vs_rainflow(annual, configuration=configuration,
                                                           tolerance=tol["spectral"]))
    return {"checks": checks, "skipped": skipped, "wall_seconds": time.perf_counter() - t0}
