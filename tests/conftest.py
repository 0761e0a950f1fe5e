"""Shared fixtures: the reference devices and their (disk-cached) hydrodynamics.

The BEM cache lives in ``$MOORFAT_CACHE_DIR`` (CI sets it) or the user cache; the grids
and meshes here are those of the bundled examples, so CLI tests reuse the same entries.
"""

from __future__ import annotations

import numpy as np
import pytest

from moorfat.inputs.config import HYDRO_DEFAULTS, build_device, build_environment, environment_table, hydro_for
from moorfat.model.statics import equilibrium

SPHERE = {
    "floater": "sphere", "radius": 7.5, "immersion": 0.0, "water_depth": 60.0, "tether_length": 60.0,
    "pretension": 1.0e6, "spring_stiffness": 1.5e5, "pto_damping": 2.5e5,
}
CYLINDER = {
    "floater": "chamfered_cylinder", "radius": 7.5, "height": 12.812, "chamfer_length": 3.75,
    "immersion": 0.0, "water_depth": 72.0, "power_unit_height": 12.0, "tether_length": 53.594,
    "fairlead_offset": 6.406, "mass": 8.0359e5, "pretension": 1.0e6, "spring_stiffness": 1.8e5,
    "pto_damping": 4.0e5,
}


def point_of(section: dict):
    """The operating point of a ``[device]`` table (its water keys, the old names, give the environment)."""
    return equilibrium(build_device(section), build_environment(environment_table({"device": section})))


@pytest.fixture(scope="session")
def sphere_device():
    return build_device(SPHERE)


@pytest.fixture(scope="session")
def sphere_point():
    return point_of(SPHERE)


@pytest.fixture(scope="session")
def sphere_hydro(sphere_point):
    return hydro_for(sphere_point, dict(HYDRO_DEFAULTS))


@pytest.fixture(scope="session")
def cylinder_device():
    return build_device(CYLINDER)


@pytest.fixture(scope="session")
def cylinder_point():
    return point_of(CYLINDER)


@pytest.fixture(scope="session")
def cylinder_hydro(cylinder_point):
    return hydro_for(cylinder_point, dict(HYDRO_DEFAULTS))


def harmonic_amplitude(t: np.ndarray, y: np.ndarray, omega: float, t_from: float) -> complex:
    """Complex amplitude of the omega-harmonic of y over whole periods after t_from."""
    period = 2 * np.pi / omega
    n = int((t[-1] - t_from) / period)
    sel = t >= t[-1] - n * period
    tt, yy = t[sel], y[sel]
    # trapezoid-free projection over an integer number of periods (uniform samples, drop last)
    tt, yy = tt[:-1], yy[:-1]
    return 2 * np.mean(yy * np.exp(-1j * omega * tt))
