"""The gears' lateral bending (SPEC §8): each axle moves sideways against the gear's bending stiffness and damping."""

import dataclasses
import math

import numpy as np
import pytest

from activegear.config import load_aircraft, load_design, load_scenario
from activegear.sim import simulate
from tests.helpers import GEARS, gear_channels



def landing(crab_angle=0.0, duration=0.3, **changes):
    return dataclasses.replace(load_scenario("three-point"), model="physical", duration=duration, forward_speed=70.0,
                               crab_angle=crab_angle, **changes)




def test_a_level_landing_does_not_bend_the_gears_sideways_and_their_lateral_fields_change_nothing(a320):
    """No drift, no crab: no side force, so the lateral deflections stay 0, and another lateral stiffness, damping
    and mass leave every other channel as it was (within 1e-9)."""
    design = load_design("passive")
    resp = simulate(a320, landing(), design)
    assert np.abs(gear_channels(resp, "lateral_deflection")).max() == 0.0
    assert np.abs(gear_channels(resp, "side_force")).max() == 0.0
    other = dataclasses.replace(a320, lateral_mass=type(a320.lateral_mass)(nose=900.0, left=900.0, right=900.0),
                                lateral_stiffness=type(a320.lateral_stiffness)(nose=1e6, left=2e6, right=2e6),
                                lateral_damping=type(a320.lateral_damping)(nose=1e3, left=0.0, right=5e3))
    changed = simulate(other, landing(), design)
    for name in ("vertical_force", "drag_force", "wheel_speed", "fore_aft_deflection", "suspension_force",
                 "gear_displacement"):
        a, b = gear_channels(resp, name), gear_channels(changed, name)
        assert np.abs(a - b).max() <= 1e-9 * np.abs(a).max(), name
    for name in ("bounce_displacement", "pitch_displacement", "kinetic_energy"):
        a, b = resp.channel(name)[0], changed.channel(name)[0]
        assert np.abs(a - b).max() <= 1e-9 * np.abs(a).max(), name


def test_the_lateral_mode_rings_at_its_closed_form_frequency(a320):
    """A slightly crabbed landing on a slippery runway: the side force is the saturated ``μ·V``, which hardly
    depends on the axle's sideways rate, so the axle rings about its quasi-static deflection ``F/k_y`` at the
    two-mass mode of the gear on the body, ``sqrt(k_y·(1/m_y + 1/M))·sqrt(1 − ζ²)`` (within 2 %)."""
    resp = simulate(a320, landing(crab_angle=1.0, tyre_friction=0.02), load_design("passive"), sample_rate=10000.0,
                    output_rate=10000.0)
    t = resp.t
    body = a320.sprung_mass
    for i, g in enumerate(GEARS):
        k, c, m = (getattr(a320, f).as_tuple()[i] for f in ("lateral_stiffness", "lateral_damping", "lateral_mass"))
        reduced = m * body / (m + body)
        zeta = c / (2.0 * math.sqrt(k * reduced))
        expected = math.sqrt(k / reduced) * math.sqrt(1.0 - zeta ** 2) / (2.0 * math.pi)
        w = resp.channel(f"lateral_deflection_{g}")[0]
        dynamic = w - resp.channel(f"side_force_{g}")[0] / k  # about the quasi-static deflection
        on = resp.channel(f"vertical_force_{g}")[0] > 0.0
        up = np.flatnonzero((dynamic[:-1] < 0.0) & (dynamic[1:] >= 0.0) & on[:-1] & on[1:])
        crossings = t[up] - dynamic[up] * (t[up + 1] - t[up]) / (dynamic[up + 1] - dynamic[up])
        assert crossings.size >= 3, g
        measured = (crossings.size - 1) / (crossings[-1] - crossings[0])
        assert measured == pytest.approx(expected, rel=2e-2), g
    assert np.abs(gear_channels(resp, "lateral_deflection")).max() > 1e-4  # the gears did bend


def test_a_crab_bends_the_gears_with_the_side_load_and_the_energy_balance_closes(a320):
    resp = simulate(a320, landing(crab_angle=5.0), load_design("passive"), output_rate=1000.0)
    side, w = gear_channels(resp, "side_force"), gear_channels(resp, "lateral_deflection")
    k = np.array(a320.lateral_stiffness.as_tuple())[:, None]
    # the axle follows the side load: the same sign, near its quasi-static deflection once the load is built up
    loaded = np.abs(side) > 0.5 * np.abs(side).max(axis=1, keepdims=True)
    assert (np.sign(w[loaded]) == np.sign(side[loaded])).all()
    assert np.abs(w).max(axis=1) == pytest.approx(np.abs(side / k).max(axis=1), rel=0.5)
    assert resp.engineering()["energy_balance_error"][0] < 1e-5
    assert np.abs(resp.channel("energy_residual")[0]).max() < 1e-6 * resp.channel("ground_work")[0, -1]
