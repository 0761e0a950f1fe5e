"""Survival mode (issue 22 item 5): above the user's operating limit the PTO goes to its survival setting.

Checks: the option's validation (the limit is the user's, and the error says so); a sea
above the limit runs the survival device (control off, the survival damping, the stops as
built) and counts no energy, a sea below it runs the device as built; the contour's design
storms run in survival mode; a device without the option keeps its record key; the demo's
recommended design meets its 50-year contour storms in survival mode with a lower tension.
"""

from __future__ import annotations

import pytest

from moorfat.datafiles import examples_folder
from moorfat.errors import InputError
from moorfat.sim.record import RecordSpec, record_key

SURVIVAL = {"survival_hm0": 1.5, "survival_setting": "damping", "survival_damping": 9.0e5}


def _spec(**device):
    spec = RecordSpec.from_file(examples_folder() / "sphere-irregular.toml", ["device.control=\"latching\""])
    return spec.with_device(**device) if device else spec


def test_the_operating_limit_is_the_users_and_checked():
    with pytest.raises(InputError, match="no public standard sets one") as err:
        _spec(survival_damping=1e6)
    assert err.value.key == "device.survival_hm0"
    with pytest.raises(InputError, match="allowed: damping, locked"):
        _spec(survival_hm0=3.0, survival_setting="brake")
    with pytest.raises(InputError, match="survival PTO damping"):
        _spec(survival_hm0=3.0)
    with pytest.raises(InputError, match="operating limit Hm0 > 0"):
        _spec(survival_hm0=-1.0, survival_damping=1e6)
    from moorfat.inputs import config

    with pytest.raises(InputError) as err:  # the file's key, through the one schema
        config.load(examples_folder() / "sphere-irregular.toml", ["device.survival_setting=\"off\""])
    assert "survival_setting" in str(err.value)


def test_a_sea_above_the_limit_runs_the_survival_setting_and_one_below_as_built():
    above, below = _spec(**SURVIVAL).with_waves(hs=2.0), _spec(**SURVIVAL).with_waves(hs=1.0)
    assert above.in_survival and not below.in_survival
    d = above.operating_point.device
    assert (d.control, d.pto_damping, d.pto_exponent) == ("none", 9.0e5, 1.0)
    assert d.stroke_limits == above.device.stroke_limits  # the stops as built
    assert below.operating_point.device == below.device and below.device.control == "latching"
    locked = _spec(survival_hm0=1.5, survival_setting="locked").with_waves(hs=2.0)
    assert locked.operating_point.device.pto_damping == locked.device.lock_damping
    # the survival device is what the key holds; a device without the option keeps its key
    assert record_key(above) != record_key(above.with_device(survival_damping=8.0e5))
    assert record_key(above) != record_key(above.with_device(survival_hm0=1.6))
    assert record_key(above) != record_key(above.with_device(survival_setting="locked"))
    assert record_key(_spec()) == record_key(_spec().with_device(survival_hm0=None))
    assert "survival_hm0" not in _spec().to_dict()["device"]


def test_no_energy_is_counted_above_the_limit():
    """Two 120 s records of the sphere: above the limit the row's power is zero and the
    survival damper's dissipation is reported beside it; below, the record's own power."""
    from moorfat.hydro.library import hydro_model
    from moorfat.sim.reducers import evaluate_record

    base = _spec(**SURVIVAL).with_settings(duration=120.0)
    rows = {}
    for name, hs in (("above", 2.0), ("below", 1.0)):
        spec = base.with_waves(hs=hs)
        rows[name] = evaluate_record(spec, hydro_model(spec.operating_point, spec.bem))[0].to_row()
    a, b = rows["above"], rows["below"]
    assert a["survival"] is True and a["mean_power_W"] == 0.0 and a["mean_effective_power_W"] == 0.0
    assert a["survival_dissipated_power_W"] > 0.0
    assert b["survival"] is False and b["mean_power_W"] > 0.0 and "survival_dissipated_power_W" not in b
    plain = evaluate_record(_spec().with_settings(duration=120.0).with_waves(hs=1.0),
                            hydro_model(base.operating_point, base.bem))[0].to_row()
    assert "survival" not in plain


def test_the_contours_design_storms_run_in_survival_mode():
    import pandas as pd

    from moorfat.studies.loads import contour_records

    points = pd.DataFrame([{"point": 0, "hs": 9.0, "period": 12.0, "tp": 12.0},
                           {"point": 1, "hs": 1.2, "period": 6.0, "tp": 6.0}])
    records, rows = contour_records([(0, _spec(**SURVIVAL))], points, [(0.0, 1.0)], [1, 2])
    assert len(records) == 4
    for r, (_, row) in zip(records, rows.iterrows()):
        assert r.in_survival == (row["hm0"] > 1.5)
        assert r.operating_point.device.control == ("none" if row["hm0"] > 1.5 else "latching")


@pytest.mark.slow
def test_the_demos_recommended_design_meets_its_contour_storms_in_survival_mode(tmp_path):
    """demo.toml's latching design (immersion 0, 3.75e5 N s/m), 300 s records: the largest
    tension simulated in its 9 m design storms (the contour's records, on the demo's 76 mm
    chain) falls from 21.8 MN, latching through them, to 5.3 MN with survival mode above 5 m
    (control off, the same damping), and the contour's 50-year value with it; no operating
    cell of the demo is above 5 m, so the energy is unchanged. The Weibull contour values
    themselves are not pinned: they are ill-conditioned fits of mixed wave and snatch peaks
    (the latching one moved 45.6 -> 113.7 -> 46.9 MN with records that moved by 1e-3; the
    verdict refuses both), while the simulated peaks moved by 9e-4."""
    import pandas as pd

    from moorfat.studies import Study

    base = ["sweep.device.immersion=[0.0]", "sweep.device.pto_damping=[3.75e5]", 'sweep.device.control=["latching"]',
            "simulation.duration=300"]
    surv = ["device.survival_hm0=5.0", 'device.survival_setting="damping"', "device.survival_damping=3.75e5"]
    out, storms = {}, {}
    for name, extra in (("operating", []), ("survival", surv)):
        out[name] = Study.from_toml(examples_folder() / "demo.toml", base + extra).run(
            out=tmp_path / name, n_workers=2).configurations.iloc[0]
        rows = pd.read_csv(tmp_path / name / "return_tension.csv")
        storms[name] = float(rows.loc[rows["method"] == "verdict_contour", "largest_peak_N"].iloc[0])
    op, sv = out["operating"], out["survival"]
    assert storms["operating"] == pytest.approx(2.178e7, rel=5e-3)
    assert storms["survival"] == pytest.approx(5.282e6, rel=5e-3)
    assert sv["contour_tension_50y_N"] < op["contour_tension_50y_N"]
    assert sv["aep_MWh"] == op["aep_MWh"]


def test_the_survival_peak_period_band_is_the_cited_formula():
    """The data file's coefficients are the ones its header quotes from the source, and the
    band is ``a sqrt(H / g) <= T_p <= b sqrt(H / g)``."""
    import math
    import re
    import tomllib

    from moorfat.datafiles import data_folder
    from moorfat.waves.load_cases import LOAD_CASES_FILE, survival_tp_band

    path = data_folder("sn_curves") / LOAD_CASES_FILE
    text = path.read_text()
    quoted = re.search(r"6\.2\.2\.3\): ([\d.]+) sqrt\(H_m\(n\) / g\) <= T_p <= ([\d.]+) sqrt", text.replace("\n#  ", ""))
    data = tomllib.loads(text)["survival_tp_band"]
    assert quoted and (float(quoted.group(1)), float(quoted.group(2))) == (data["low_coefficient"],
                                                                           data["high_coefficient"])
    lo, hi, source = survival_tp_band(9.0, g=9.81)
    assert lo == pytest.approx(data["low_coefficient"] * math.sqrt(9.0 / 9.81), rel=1e-12)
    assert hi == pytest.approx(data["high_coefficient"] * math.sqrt(9.0 / 9.81), rel=1e-12)
    assert "IEC TS 62600-2" in source
    with pytest.raises(InputError):
        survival_tp_band(0.0)
