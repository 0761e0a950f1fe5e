"""Golden tables: the reduced bundled studies give, bit for bit, the tables checked in.

The renovation of issue 21 moves code, not numbers: the reduced bundled studies'
``cases.csv`` and ``configurations.csv``, and every other table they write, must stay
byte-identical to the fixtures in ``tests/data/golden/``, and the record keys of the
bundled example configurations must stay what they were (a stored result store is reused,
never recomputed nor mixed). The fixtures were written once, from the code before the
renovation, with ``MOORFAT_WRITE_GOLDEN=1 pytest tests/test_golden.py``; a change that
means to move a number writes them again in its own commit and says why.

The reductions keep every code path of the full studies (control steps 0-2 of the
damping sweep, tides with the mean-level reference, extremes with the IFORM contour, the
ULS check) at a size the suite can run (about 300 records of 5-10 minutes).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from moorfat.datafiles import examples_folder

GOLDEN = Path(__file__).parent / "data" / "golden"
WRITE = os.environ.get("MOORFAT_WRITE_GOLDEN", "") not in ("", "0")

#: study -> ``--set`` overrides of the reduced run
REDUCED = {
    "demo": ["simulation.duration=300"],
    "case-study-1": ["study.min_probability=2.5", "simulation.duration=300", "sweep.device.immersion=[0.0, 3.75]",
                     "sweep.device.pto_damping=[1.25e5, 3.75e5]"],
    "case-study-2": ["study.min_probability=2.5", "sweep.device.pto_damping=[4e5, 1.8e6, 3e6]"],
    # the study's own set-up (damper stops on a rigid line): the tables case-study-2 had before issue 22
    "case-study-2-study": ["study.min_probability=2.5", "sweep.device.pto_damping=[4e5, 1.8e6, 3e6]"],
}
#: the tables compared: every table a study writes (``scatter.csv`` is the site's file, copied)
TABLES = ("cases.csv", "configurations.csv", "steps.csv", "tides.csv", "annual.csv", "damage_by_sea_state.csv",
          "optimal_damping.csv", "extremes.csv", "return_tension.csv", "uls.csv")
#: the bundled run configurations whose record keys are held
EXAMPLES = ("sphere-regular.toml", "sphere-irregular.toml", "cylinder-irregular.toml", "cylinder-endstops.toml",
            "box-barge.toml")


@pytest.mark.slow
@pytest.mark.parametrize("study", sorted(REDUCED))
def test_reduced_bundled_study_tables_are_the_golden_ones(study, tmp_path):
    from moorfat.studies import Study

    out = tmp_path / study
    Study.from_toml(examples_folder() / f"{study}.toml", REDUCED[study]).run(out=out, n_workers=2)
    folder = GOLDEN / study
    if WRITE:
        folder.mkdir(parents=True, exist_ok=True)
        for name in TABLES:
            if (out / name).is_file():
                (folder / name).write_bytes((out / name).read_bytes())
    written = sorted(name for name in TABLES if (out / name).is_file())
    assert written == sorted(p.name for p in folder.glob("*.csv")), "the study writes other tables than the golden ones"
    for name in written:
        assert (out / name).read_bytes() == (folder / name).read_bytes(), f"{study}/{name} differs from the golden table"


def test_record_keys_of_the_bundled_examples_are_the_golden_ones():
    from moorfat.sim.record import RecordSpec, record_key

    keys = {name: record_key(RecordSpec.from_file(examples_folder() / name)) for name in EXAMPLES}
    path = GOLDEN / "record_keys.json"
    if WRITE:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(keys, indent=1, sort_keys=True) + "\n")
    assert keys == json.loads(path.read_text())
