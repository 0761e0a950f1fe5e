"""The tether as a described line, the progressive (built) end stop, and what bounds a snatch peak (issue 22).

* the line description (``device.tether_material``, ``tether_diameter``, ``tether_grade``)
  gives the simulation's EA and the fatigue component from one source;
* a rigid line with stop or slack contacts carries the contact-model warning;
* calm-water release: the floater pushed down and released meets the upper stop at the
  static position with speed ``v``; the first peak is ``T_before + v sqrt(k_s m_eff)``
  (``k_s`` the series stiffness of stop and line, ``m_eff = m + A33(inf)``) within 10 %,
  and within 4 % of the same with the buoyancy stiffness acting beside the contact;
* the peaks converge with the step for each stop law on a compliant line.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from moorfat.errors import InputError
from moorfat.lines.end_stops import load_stop_table
from moorfat.lines.materials import line_type
from moorfat.sim.record_warnings import RIGID_CONTACT_WARNING
from moorfat.sim.simulation import SimulationSettings, simulate, summarize
from moorfat.waves import irregular_wave
from moorfat.waves.spectra import spectral_density

CHAIN = dict(tether_material="studless-chain", tether_diameter=0.076, tether_grade="R4")


def _sea(hs=4.25, te=12.0, duration=600.0, seed=2):
    return irregular_wave(lambda w: spectral_density(w, kind="torsethaugen", hm0=hs, te=te), duration=duration,
                          seed=seed)


def test_described_chain_gives_the_simulated_ea_and_the_fatigue_component(tmp_path):
    from moorfat.inputs.config import load
    from moorfat.datafiles import examples_folder

    overrides = ['device.tether_material="studless-chain"', "device.tether_diameter=0.076",
                 'device.tether_grade="R4"']
    cfg = load(examples_folder() / "cylinder-endstops.toml", overrides)
    line = line_type("studless-chain", 0.076, "R4")
    device = cfg.spec.device
    assert device.tether_ea == pytest.approx(line.ea)
    # DNV-OS-E301's R4 studless modulus on the two-leg area: (5.45 - 0.0025 d) 1e10 N/m^2, d in mm
    assert line.ea == pytest.approx((5.45 - 0.0025 * 76) * 1e10 * 2 * math.pi * 0.076 ** 2 / 4, rel=1e-9)
    # the same line, now the fatigue component
    data = cfg.data
    data["fatigue"] = {"components": [{"name": "tether", "line": "tether"}]}
    from moorfat.inputs.config import validate

    spec = validate(data, source="t.toml").spec
    comp, signal = spec.assessment.fatigue[0]
    assert comp.diameter == 0.076 and comp.grade == "R4" and comp.mbs == pytest.approx(line.mbs)
    assert comp.curve.name == "dnv-studless-chain" and signal == "tension_fairlead"
    # a user EA overrides the data; a rope needs no grade; a rigid line stays the default
    assert device.with_(tether_stiffness=3e8).tether_ea == 3e8
    assert device.with_(tether_material=None, tether_diameter=None, tether_grade=None).tether_ea is None


def test_line_description_errors_name_the_key():
    from moorfat.datafiles import examples_folder
    from moorfat.inputs.config import load

    path = examples_folder() / "cylinder-endstops.toml"
    with pytest.raises(InputError) as exc:
        load(path, ['device.tether_material="studless-chain"', 'device.tether_grade="R4"'])
    assert exc.value.key == "device.tether_diameter"
    with pytest.raises(InputError) as exc:
        load(path, ["device.tether_diameter=0.076"])
    assert exc.value.key == "device.tether_material"
    with pytest.raises(InputError) as exc:
        load(path, ['device.end_stop_law="progressive"'])
    assert exc.value.key == "device.end_stop_table"
    with pytest.raises(InputError) as exc:
        load(path, ['device.end_stop_law="progressive"', 'device.end_stop_table="no-such-stop"'])
    assert exc.value.key == "device.end_stop_table" and "uu-wec-moody" in str(exc.value)


def test_uppsala_stop_table_is_the_published_law():
    t = load_stop_table("uu-wec-moody")
    # 776 kN/m over 0.6 m, 7.76 MN/m fully compressed (UUwecMoody.m), continuous
    assert t.force_at(0.3) == pytest.approx(776e3 * 0.3)
    assert t.force_at(0.6) == pytest.approx(776e3 * 0.6)
    assert t.force_at(1.0) == pytest.approx(776e3 * 0.6 + 776e4 * 0.4)
    assert t.force_at(2.0) == pytest.approx(776e3 * 0.6 + 776e4 * 1.4)  # beyond the table: the last slope
    assert t.force_at(-0.1) == 0.0 and t.final_stiffness == pytest.approx(776e4) and t.damping == 0.0


def test_rigid_line_contacts_carry_the_contact_model_warning(cylinder_point, cylinder_hydro):
    stops = dict(end_stop_law="spring_damper", stroke_total=2.5, end_stop_height=0.15)
    st = SimulationSettings(duration=300.0, dt=0.1)
    waves = _sea(duration=300.0)
    rigid = summarize(simulate(cylinder_point.with_device(**stops), cylinder_hydro, waves, st))
    assert rigid["end_stop_hits_upper"] > 0
    assert len(rigid["warnings"]) == 1 and "contact model alone" in rigid["warnings"][0]
    assert rigid["warnings"][0].startswith(RIGID_CONTACT_WARNING.split("{")[0])
    line = summarize(simulate(cylinder_point.with_device(**stops, **CHAIN), cylinder_hydro, waves, st))
    assert line["end_stop_hits_upper"] > 0 and line["warnings"] == []


def _release(point, hydro, device_changes, z0, dt=0.025):
    """First upper-stop peak of a calm-water release and the free (stop-less) twin's speed and tension at contact."""
    base = dict(stroke_up=0.02, stroke_down=3.0, pto_damping=2.0e4)
    free = point.with_device(**base, **{k: v for k, v in device_changes.items() if k.startswith("tether")})
    fine = simulate(free, hydro, None, SimulationSettings(duration=6.0, dt=0.0025, initial_heave=z0))
    ds = simulate(point.with_device(**base, **device_changes), hydro, None,
                  SimulationSettings(duration=6.0, dt=dt, initial_heave=z0))
    assert str(ds["event_kind"].values[0]) == "upper_stop"
    t_c = float(ds["event_start"].values[0])
    t = fine["time"].values
    v = float(np.interp(t_c, t, np.gradient(fine["stroke"].values, t)))
    t_before = float(np.interp(t_c, t, fine["tension_fairlead"].values))
    return float(ds["event_peak_tension"].values[0]), t_before, v


@pytest.mark.parametrize("law", ["spring_damper", "progressive"])
@pytest.mark.parametrize("z0", [-1.5, -2.5])
def test_calm_water_release_peak_is_the_series_spring_impact(cylinder_point, cylinder_hydro, law, z0, tmp_path):
    """First peak = T_before + v sqrt(k_s (m + A33(inf))) within 10 %.

    The contact meets the floater at its static position, so the net force on it is the
    contact alone but for the buoyancy stiffness ``k_hs = rho g S`` (1.78e6 N/m) that acts
    beside it while the stop is compressed: the peak is then ``v sqrt(m_eff) k_s /
    sqrt(k_s + k_hs)``, 3 % below the bare formula for this line (EA 2e9 N); it is checked
    within 4 %. The progressive stop here has a small soft stage (0.5 MN over 5 cm, then
    80 MN/m), so its fully compressed slope is the contact's stiffness.
    """
    ea = 2.0e9
    if law == "spring_damper":
        changes, k_stop = dict(end_stop_law=law, contact_stiffness=1.0e8, contact_damping_ratio=0.0), 1.0e8
    else:
        table = tmp_path / "stops.toml"
        table.write_text('[stops.stiff]\nsource = "test law"\ncompression = [0.0, 0.05, 0.3]\n'
                         'force = [0.0, 5.0e5, 2.05e7]\n')
        changes, k_stop = dict(end_stop_law=law, end_stop_table=f"{table}#stiff"), 8.0e7
    peak, t_before, v = _release(cylinder_point, cylinder_hydro, {**changes, "tether_stiffness": ea}, z0)
    m_eff = cylinder_point.mass + cylinder_hydro.added_mass_inf[1]
    k_s = 1.0 / (1.0 / k_stop + cylinder_point.tether_length / ea)
    assert v > 1.5
    assert peak == pytest.approx(t_before + v * math.sqrt(k_s * m_eff), rel=0.10)
    k_hs = cylinder_point.hydrostatic_stiffness
    assert peak == pytest.approx(t_before + v * math.sqrt(m_eff) * k_s / math.sqrt(k_s + k_hs), rel=0.04)


@pytest.mark.parametrize("law", ["spring_damper", "damper", "progressive"])
def test_peaks_converge_with_the_step_for_each_stop_law_on_a_chain(cylinder_point, cylinder_hydro, law):
    """Hm0 4.25 m on the realistic device with a 76 mm R4 chain: dt 0.1 vs 0.025 s, the
    largest tension and the largest snatch peak within 2 %."""
    extra = {"end_stop_table": "uu-wec-moody"} if law == "progressive" else {}
    point = cylinder_point.with_device(end_stop_law=law, stroke_total=2.5, end_stop_height=0.15, **CHAIN, **extra)
    waves = _sea()
    s = [summarize(simulate(point, cylinder_hydro, waves, SimulationSettings(duration=600.0, dt=dt, output_step=0.1)))
         for dt in (0.1, 0.025)]
    assert s[0]["end_stop_hits_upper"] + s[0]["end_stop_hits_lower"] > 5
    assert s[0]["max_tension_N"] < 2.0e7  # a line's peak, not a rigid contact's
    assert abs(s[0]["max_tension_N"] / s[1]["max_tension_N"] - 1) < 0.02
    assert abs(s[0]["max_snatch_tension_N"] / s[1]["max_snatch_tension_N"] - 1) < 0.02


def _chain_spec(*overrides):
    from moorfat.datafiles import examples_folder
    from moorfat.inputs.config import load

    return load(examples_folder() / "cylinder-endstops.toml",
                ['device.tether_material="studless-chain"', "device.tether_diameter=0.076", 'device.tether_grade="R4"',
                 "device.translator_mass=1.0e4", *overrides]).spec


def test_moordyn_tether_model_dispatches_to_the_coupled_line(cylinder_hydro, monkeypatch):
    pytest.importorskip("moordyn")
    import json

    spec = _chain_spec('device.tether_model="moordyn"', "simulation.duration=120.0")
    from moorfat.sim.reducers import run_record

    ds = run_record(spec, cylinder_hydro)
    info = json.loads(ds.attrs["moordyn"])
    assert info["translator_mass_kg"] == 1.0e4 and info["line"]["ea"] == pytest.approx(spec.device.tether_ea)
    assert info["line"]["mass_per_length"] == pytest.approx(spec.device.tether_line.mass)
    with pytest.raises(InputError) as exc:
        _chain_spec('device.tether_model="moordyn"', "device.translator_mass=0.0")
    assert exc.value.key == "device.translator_mass"
    import moorfat.lines.moordyn as lm

    monkeypatch.setattr(lm, "moordyn_available", lambda: False)
    with pytest.raises(InputError) as exc:
        run_record(spec, cylinder_hydro)
    assert exc.value.rule == "optional-dependency" and "moorfat[moordyn]" in str(exc.value)


def test_moordyn_verification_check_on_the_realistic_device(cylinder_hydro):
    """Hm0 4.25 m, the realistic device on a 76 mm chain: MoorDyn and the spring line agree on the
    largest tension and the damage within 10 % (the chain's travel time, 0.03 s, is far below the
    stop contact's rise, 0.6 s)."""
    pytest.importorskip("moordyn")
    from moorfat.studies.verification import check_moordyn

    checks = check_moordyn(_chain_spec(), cylinder_hydro, hm0=4.25, tp=13.3, duration=120.0)
    assert [c["name"] for c in checks] == ["moordyn.max_tension", "moordyn.damage.tether"]
    assert all(c["pass"] for c in checks), checks
    assert "axial travel time" in checks[0]["what"] and "rise time" in checks[0]["what"]


def test_rope_uses_its_dynamic_ea_at_the_pretension_and_missing_values_name_the_key(cylinder_point):
    device = cylinder_point.device
    rope = device.with_(tether_material="polyester", tether_diameter=0.15)
    line = rope.tether_line
    # synthetic rope: EA_d = alpha MBS + beta T_mean at the design pretension (not the static EA)
    expected = line.dynamic_stiffness_ratio * line.mbs + line.dynamic_stiffness_slope * device.pretension
    assert rope.tether_ea == pytest.approx(expected) and rope.tether_ea != pytest.approx(line.ea)
    with pytest.raises(InputError) as exc:  # no cited EA for studless R4S: the user's EA is asked for
        device.with_(tether_material="studless-chain", tether_diameter=0.1, tether_grade="R4S")
    assert exc.value.key == "device.tether_stiffness"
    r4s = device.with_(tether_material="studless-chain", tether_diameter=0.1, tether_grade="R4S",
                       tether_stiffness=8.0e8)
    assert r4s.tether_ea == 8.0e8 and r4s.tether_line.mbs > line_type("studless-chain", 0.1, "R4").mbs
    with pytest.raises(InputError) as exc:
        device.with_(tether_model="moordyn", tether_material="studless-chain", tether_diameter=0.1,
                     tether_grade="R4")
    assert exc.value.key == "device.translator_mass"
