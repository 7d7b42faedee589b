"""Side loads (SPEC §8): drift, crab, the tyres' cornering force and the body's sway and yaw."""

import dataclasses
import math

import numpy as np
import pytest

from activegear.config import load_aircraft, load_design, load_scenario
from activegear.errors import ConfigError
from activegear.sim import simulate
from activegear.sim.reference import reference_solution
from tests.helpers import OUTBOARD, gear_channels

#: the kernel against the reference on every new peak (issue 23: 0.5 %)
PEAK_TOL = 5e-3


def crabbed(crab_angle=5.0, drift_speed=0.0, duration=0.25, **changes):
    return dataclasses.replace(load_scenario("three-point"), model="physical", duration=duration, forward_speed=70.0,
                               crab_angle=crab_angle, drift_speed=drift_speed, **changes)




@pytest.mark.parametrize("aircraft, design, crab, drift", [
    ("a320", "passive", 5.0, 0.0), ("a320-oleo", "oleo", 0.0, 2.0), ("a320-oleo", "oleo-ba2", -3.0, 1.0),
])
def test_kernel_matches_the_reference_on_the_side_loads(aircraft, design, crab, drift):
    ac, d = load_aircraft(aircraft), load_design(design)
    sc = crabbed(crab, drift)
    resp = simulate(ac, sc, d, output_rate=1000.0)  # every sample of the reference's grid
    _, ref = reference_solution(ac, sc, d)
    for name, key in (("side_force", "side"), ("drag_force", "drag"), ("vertical_force", "ft"),
                      ("wheel_speed", "wheel"), ("active_force", "f"), ("lateral_deflection", "lateral")):
        k = gear_channels(resp, name)
        scale = np.abs(ref[key]).max()
        assert np.abs(k.max(axis=1) - ref[key].max(axis=0)).max() <= PEAK_TOL * scale, name
        assert np.abs(k.min(axis=1) - ref[key].min(axis=0)).max() <= PEAK_TOL * scale, name
    for name, column in (("pitch_displacement", 1), ("roll_displacement", 2)):
        k, r = resp.channel(name)[0], ref["q"][:, column]
        assert abs(k.max() - r.max()) <= PEAK_TOL * np.abs(r).max() and abs(k.min() - r.min()) <= PEAK_TOL * np.abs(r).max()
    assert np.abs(gear_channels(resp, "side_force")).max() > 1e4  # the tyres took side loads
    assert np.abs(ref["residual"]).max() < 1e-6 * ref["ground_work"][-1]
    assert resp.engineering()["energy_balance_error"][0] < 1e-5  # RK4 at the 1 kHz samples


def test_a_crabbed_landing_loads_every_gear_against_the_slip_and_rolls_the_aircraft_away(a320):
    """Heading right of the runway, the tyres slip to the left across their wheels: the side loads push the
    aircraft to the right (outboard on the nose and right gears, inboard on the left), at the runway, below the
    centre of gravity, so that it rolls left wing down."""
    resp = simulate(a320, crabbed(5.0), load_design("passive"))
    push = gear_channels(resp, "side_force") * OUTBOARD[:, None]  # to the right
    assert (push >= 0.0).all() and (push.max(axis=1) > 5e4).all()
    assert resp.channel("roll_displacement")[0].min() < -1e-3
    assert resp.channel("roll_displacement")[0].max() <= 0.0


def test_the_side_force_is_the_cornering_law_at_the_crab_angle(a320):
    """Early in a crabbed landing the slip angle is the crab angle less the bending axle's sideways rate over the
    forward speed, so the force across each wheel is ``μ·V·tanh(C·(ψ − ẏ/u)/μ)`` (within 1 % over the first 15 ms,
    while the roll and yaw rates are still small): the runway axes' side load ``F − ψ·D`` plus ``ψ·D``."""
    psi = math.radians(0.5)
    resp = simulate(a320, crabbed(0.5, duration=0.05), load_design("passive"), sample_rate=10000.0,
                    output_rate=10000.0)
    early = resp.t <= 0.015
    vertical = gear_channels(resp, "vertical_force")[:, early]
    across = (gear_channels(resp, "side_force") * OUTBOARD[:, None] + psi * gear_channels(resp, "drag_force"))[:, early]
    stiffness = np.array(a320.cornering_stiffness.as_tuple())[:, None]
    rate = np.gradient(gear_channels(resp, "lateral_deflection") * OUTBOARD[:, None], resp.t, axis=1)[:, early]
    expected = 0.8 * vertical * np.tanh(stiffness * (psi - rate / 70.0) / 0.8)
    loaded = vertical > 0.1 * vertical.max()
    assert loaded.sum() > 300  # samples, over the three gears
    assert np.abs(across - expected)[loaded].max() <= 1e-2 * np.abs(expected).max()


def test_without_friction_a_drifting_crabbed_landing_has_the_vertical_loads_of_one_without_forward_speed(a320):
    design = load_design("passive")
    still = simulate(a320, dataclasses.replace(crabbed(0.0), forward_speed=0.0), design)
    free = simulate(a320, crabbed(4.0, 1.5, tyre_friction=0.0), design)
    a, b = gear_channels(still, "vertical_force"), gear_channels(free, "vertical_force")
    assert np.abs(a - b).max() <= 1e-9 * np.abs(a).max()
    assert np.abs(gear_channels(free, "side_force")).max() == 0.0


def test_the_side_force_peak_is_that_of_the_history(a320):
    resp = simulate(a320, crabbed(-3.0, 1.0), load_design("passive"), output_rate=1000.0)  # every sample
    side = gear_channels(resp, "side_force")
    assert np.array_equal(resp.engineering()["side_force_peak"][0], np.abs(side).max(axis=1))


def test_a_drift_or_crab_needs_a_forward_speed_and_the_physical_model(a320):
    with pytest.raises(ConfigError, match="a drift or a crab angle needs a forward speed"):
        simulate(a320, dataclasses.replace(crabbed(2.0), forward_speed=0.0), load_design("passive"))
    with pytest.raises(ConfigError, match="needs the physical model"):
        simulate(a320, dataclasses.replace(crabbed(2.0), forward_speed=0.0, model="paper"), load_design("passive"))
    with pytest.raises(ConfigError, match=r"aircraft\.yaw_inertia: missing"):
        simulate(dataclasses.replace(a320, yaw_inertia=math.nan), crabbed(2.0), load_design("passive"))
