"""Floater geometry and device statics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from moorfat.errors import InputError
from moorfat.model.devices import Device
from moorfat.model.environment import Environment
from moorfat.model.geometry import Floater
from moorfat.model.statics import equilibrium


def test_sphere_cap_volume_matches_polyline_profile():
    """Exact cap formula (model.md 1) vs frusta of a fine polyline sphere (1e-4)."""
    r = 7.5
    sphere = Floater("sphere", r)
    theta = np.linspace(0, math.pi, 2001)
    poly = Floater("profile", profile=tuple(zip(r * np.sin(theta), -r * np.cos(theta))))
    for h in (-7.0, -3.0, 0.0, 2.5, 7.4):
        assert poly.submerged_volume(h) == pytest.approx(sphere.submerged_volume(h), rel=1e-4)
    assert sphere.submerged_volume(0.0) == pytest.approx(2 / 3 * math.pi * r**3, rel=1e-12)


def test_chamfered_cylinder_volume_is_969_percent_of_sphere():
    """reference_devices.toml: 12.812 m with 3.75 m chamfers gives 96.9 % of the sphere."""
    cyl = Floater("chamfered_cylinder", 7.5, height=12.812, chamfer_length=3.75)
    sph = Floater("sphere", 7.5)
    assert cyl.volume / sph.volume == pytest.approx(0.9687, abs=5e-4)


def test_mass_from_pretension_and_equilibrium_from_mass():
    sphere = Floater("sphere", 7.5)
    dev = Device(sphere, 0.0, 60.0, 1.0e6, 1.5e5, 2.5e5)
    water = Environment(water_depth=60.0)
    op = equilibrium(dev, water)
    assert op.mass == pytest.approx(1025 * 2 / 3 * math.pi * 7.5**3 - 1.0e6 / 9.81, rel=1e-12)
    assert op.at_design_point and op.immersion == 0.0 and op.pretension == 1.0e6
    # the study's printed mass 8.0362e5 kg: equilibrium within a millimetre of half immersion
    op2 = equilibrium(dev.with_(mass=8.0362e5), water)
    assert abs(op2.immersion) < 1e-3
    # force balance at the solved equilibrium
    v = sphere.submerged_volume(op2.immersion)
    assert 1025 * 9.81 * v == pytest.approx(8.0362e5 * 9.81 + 1.0e6, rel=1e-9)
    # the same hardware in denser water floats higher, with its given mass
    op3 = equilibrium(dev.with_(mass=8.0362e5), Environment(water_depth=60.0, rho=1030.0))
    assert op3.immersion < op2.immersion
    assert 1030 * 9.81 * sphere.submerged_volume(op3.immersion) == pytest.approx(8.0362e5 * 9.81 + 1.0e6, rel=1e-9)


def test_device_is_hardware_only():
    """No water in the device: depth, density and gravity are the environment's."""
    from dataclasses import fields

    names = {f.name for f in fields(Device)}
    assert not names & {"water_depth", "rho", "g"}
    for attr in ("equilibrium_immersion", "rigid_mass", "hydrostatic_stiffness"):
        assert not hasattr(Device, attr)


@pytest.mark.parametrize("kwargs, key", [
    (dict(tether_model="loose"), "device.tether_model"),
    (dict(end_stop_law="spring_damper"), "device.end_stop_law"),  # stops without a travel
    (dict(end_stop_law="damper", stroke_up=1.0), "device.stroke_down"),
])
def test_device_refuses_an_incomplete_description(kwargs, key):
    base = dict(floater=Floater("sphere", 7.5), immersion=0.0, tether_length=60.0, pretension=1e6,
                spring_stiffness=1.5e5, pto_damping=2.5e5)
    with pytest.raises(InputError) as info:
        Device(**{**base, **kwargs})
    assert info.value.key == key


@pytest.mark.parametrize("kwargs, key", [
    (dict(mass=5e6), "device.mass"),            # heavier than the hull can float
    (dict(pretension=1e7), "device.pretension"),  # more than the buoyancy: no positive mass
])
def test_no_design_point_is_an_input_error_naming_the_key(kwargs, key):
    base = dict(floater=Floater("sphere", 7.5), immersion=0.0, tether_length=60.0, pretension=1e6,
                spring_stiffness=1.5e5, pto_damping=2.5e5)
    with pytest.raises(InputError) as info:
        equilibrium(Device(**{**base, **kwargs}), Environment(water_depth=60.0))
    assert info.value.key == key and info.value.rule == "statics"
