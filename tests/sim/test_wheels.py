"""Spin-up and spring-back (SPEC §8): forward speed, wheels, tyre friction and the gears' fore-aft bending."""

import dataclasses
import math
from importlib import resources

import numpy as np
import pytest

from activegear.cli.app import main
from activegear.config import load_aircraft, load_design, load_scenario
from activegear.errors import ConfigError
from activegear.model.laws import BRAKE_SPEED, FRICTION_CAP, tyre_drag
from activegear.sim import simulate
from activegear.sim.reference import reference_solution
from tests.helpers import GEARS, gear_channels

#: the kernel against the reference on every new peak (issue 23: 0.5 %)
PEAK_TOL = 5e-3


def rolling(forward_speed=70.0, duration=0.6, **changes):
    return dataclasses.replace(load_scenario("three-point"), model="physical", duration=duration,
                               forward_speed=forward_speed, **changes)




@pytest.fixture(scope="module")
def landing(a320):
    """The physical A320 with its linear struts at 70 m/s, recorded at 10 kHz."""
    return simulate(a320, rolling(), load_design("passive"), sample_rate=10000.0, output_rate=10000.0)


def test_without_friction_the_vertical_loads_are_those_of_the_landing_without_forward_speed(a320):
    design = load_design("passive")
    still = simulate(a320, rolling(0.0), design)
    rolling_free = simulate(a320, rolling(tyre_friction=0.0), design)
    for name in ("vertical_force", "suspension_force", "gear_displacement"):
        a, b = gear_channels(still, name), gear_channels(rolling_free, name)
        assert np.abs(a - b).max() <= 1e-9 * np.abs(a).max()
    a, b = still.channel("pitch_displacement")[0], rolling_free.channel("pitch_displacement")[0]
    assert np.abs(a - b).max() <= 1e-9 * np.abs(a).max()
    assert np.abs(gear_channels(rolling_free, "drag_force")).max() == 0.0
    assert np.abs(gear_channels(rolling_free, "wheel_speed")).max() == 0.0


def test_the_wheels_angular_momentum_is_the_drag_impulse(a320, landing):
    """``∫ D·r dt = wheels·I·ω`` at every sample (within 0.1 % of the wheels' final momentum)."""
    t = landing.t
    for i, g in enumerate(GEARS):
        drag, omega = landing.channel(f"drag_force_{g}")[0], landing.channel(f"wheel_speed_{g}")[0]
        r = a320.rolling_radius.as_tuple()[i]
        rotary = a320.wheels.as_tuple()[i] * a320.wheel_inertia.as_tuple()[i]
        impulse = np.concatenate([[0.0], np.cumsum(0.5 * (drag[1:] + drag[:-1]) * np.diff(t))]) * r
        momentum = rotary * omega
        assert momentum.max() > 100.0  # the wheels spun up
        assert np.abs(impulse - momentum).max() <= 1e-3 * np.abs(momentum).max()


def test_the_wheels_spin_up_to_the_rolling_speed_and_the_gears_spring_back(a320, landing):
    for i, g in enumerate(GEARS):
        drag, omega = landing.channel(f"drag_force_{g}")[0], landing.channel(f"wheel_speed_{g}")[0]
        vertical = landing.channel(f"vertical_force_{g}")[0]
        rolling_speed = 70.0 / a320.rolling_radius.as_tuple()[i]
        late = landing.t > 0.4
        if (vertical[late] > 0.0).all():  # on the runway (a wheel in the air turns on as it left it)
            assert abs(omega[late].mean() / rolling_speed - 1.0) < 1e-2  # the spring-back rings about it
        assert drag.max() > 0.3 * vertical.max()  # spin-up: aft
        assert drag.min() < -0.1 * drag.max()     # spring-back: forward
        assert (np.abs(drag) <= 0.8 * vertical + 1e-6).all()  # §25.473(e): μ at most 0.8


def test_the_spring_back_frequency_is_that_of_the_gear_on_its_rolling_wheels(a320):
    """Once the tyre grips, the axle's effective mass carries the wheels' rotary inertia ``wheels·I/r²`` too:
    the spring-back rings at ``sqrt(k_x/(m_x + wheels·I/r²))``, damped by ``c_x`` (within 2 %)."""
    resp = simulate(a320, rolling(duration=0.4), load_design("passive"), sample_rate=10000.0, output_rate=10000.0)
    t = resp.t
    for i, g in enumerate(GEARS):
        k, c, m = (getattr(a320, f).as_tuple()[i] for f in ("fore_aft_stiffness", "fore_aft_damping", "fore_aft_mass"))
        r, n, inertia = a320.rolling_radius.as_tuple()[i], a320.wheels.as_tuple()[i], a320.wheel_inertia.as_tuple()[i]
        mass = m + n * inertia / r ** 2
        zeta = c / (2.0 * math.sqrt(k * mass))
        expected = math.sqrt(k / mass) * math.sqrt(1.0 - zeta ** 2) / (2.0 * math.pi)
        x = resp.channel(f"fore_aft_deflection_{g}")[0]
        drag = resp.channel(f"drag_force_{g}")[0]
        vertical = resp.channel(f"vertical_force_{g}")[0]
        after = t > t[np.flatnonzero((drag[1:] <= 0.0) & (drag[:-1] > 0.0))[0]]  # from the end of the spin-up
        # while the tyre is on the runway (in the air the wheel lets go and the gear rings at sqrt(k_x/m_x))
        grip = after & (np.cumsum((vertical <= 0.0) & after) == 0)
        up = np.flatnonzero((x[:-1] < 0.0) & (x[1:] >= 0.0) & grip[:-1] & grip[1:])
        crossings = t[up] - x[up] * (t[up + 1] - t[up]) / (x[up + 1] - x[up])
        assert crossings.size >= 3
        measured = (crossings.size - 1) / (crossings[-1] - crossings[0])
        assert measured == pytest.approx(expected, rel=2e-2)


def test_the_energy_balance_closes_with_the_skid_and_the_runways_work(landing):
    e = landing.engineering()
    assert e["energy_balance_error"][0] < 1e-6
    assert landing.channel("ground_work")[0, -1] > 0.0
    assert np.abs(landing.channel("energy_residual")[0]).max() < 1e-6 * landing.channel("ground_work")[0, -1]


@pytest.mark.parametrize("aircraft, design, changes", [
    ("a320", "passive", {}), ("a320-oleo", "oleo", {}),
    ("a320", "passive", dict(rolling_resistance=0.02, brake_torque=2e4)),
    ("a320-oleo", "oleo-ba2", {}),  # the drag's pitch acceleration in the active struts' derivative term
])
def test_kernel_matches_the_reference_on_every_new_peak(aircraft, design, changes):
    ac, d = load_aircraft(aircraft), load_design(design)
    sc = rolling(duration=0.25, **changes)  # the spin-up and the first spring-back
    resp = simulate(ac, sc, d, output_rate=1000.0)  # every sample of the reference's grid
    _, ref = reference_solution(ac, sc, d)
    for name, key in (("drag_force", "drag"), ("wheel_speed", "wheel"), ("fore_aft_deflection", "aft"),
                      ("vertical_force", "ft"), ("active_force", "f")):  # the drag's moment moves these
        k = gear_channels(resp, name)
        scale = np.abs(ref[key]).max(axis=0)
        assert np.abs(k.max(axis=1) - ref[key].max(axis=0)).max() <= PEAK_TOL * scale.max(), name
        assert np.abs(k.min(axis=1) - ref[key].min(axis=0)).max() <= PEAK_TOL * scale.max(), name
    pitch, ref_pitch = resp.channel("pitch_displacement")[0], ref["q"][:, 1]
    scale = np.abs(ref_pitch).max()
    assert abs(pitch.max() - ref_pitch.max()) <= PEAK_TOL * scale
    assert abs(pitch.min() - ref_pitch.min()) <= PEAK_TOL * scale
    assert np.abs(ref["residual"]).max() < 1e-6 * ref["ground_work"][-1]


@pytest.mark.parametrize("mu_max", [0.3, 0.8, 1.0])
@pytest.mark.parametrize("skid", [-4.0, 0.5, 3.0, 40.0])
def test_the_tyre_drag_is_its_closed_form_held_to_the_cap(mu_max, skid):
    drag, power = tyre_drag.py_func(mu_max, 3.0, 2e5, skid)
    mu = min(mu_max, 0.8) * math.tanh(skid / 3.0)
    assert drag == pytest.approx(mu * 2e5, rel=1e-12)
    assert power == pytest.approx(mu * 2e5 * skid, rel=1e-12)
    assert abs(drag) <= FRICTION_CAP * 2e5


def test_a_friction_above_the_cap_drags_as_the_cap_in_the_kernel_and_the_reference(a320):
    """§25.473(e): a full-skid coefficient of 1 gives the drag of 0.8, in both solvers."""
    d = load_design("passive")
    capped, above = rolling(duration=0.1, tyre_friction=0.8), rolling(duration=0.1, tyre_friction=1.0)
    k_capped = gear_channels(simulate(a320, capped, d, output_rate=1000.0), "drag_force")
    k_above = gear_channels(simulate(a320, above, d, output_rate=1000.0), "drag_force")
    assert np.abs(k_capped).max() > 0.5 * FRICTION_CAP * a320.sprung_mass * 9.81 / 3  # the tyres skid
    np.testing.assert_array_equal(k_above, k_capped)
    r_capped, r_above = reference_solution(a320, capped, d)[1]["drag"], reference_solution(a320, above, d)[1]["drag"]
    np.testing.assert_allclose(r_above, r_capped, rtol=0, atol=1e-9 * np.abs(r_capped).max())


@pytest.mark.parametrize("aircraft, design", [("a320", "passive"), ("a320-oleo", "oleo")])
def test_the_spin_up_drag_pitches_the_nose_down_and_loads_the_nose_gear(aircraft, design):
    """The drag acts aft at the runway, ``cg_height`` below the centre of gravity: ``I_θ·θ̈ = … − h·Σ D``."""
    ac, d = load_aircraft(aircraft), load_design(design)
    grip, free = (simulate(ac, rolling(duration=0.3, **c), d) for c in ({}, dict(tyre_friction=0.0)))
    down = grip.channel("pitch_displacement")[0] - free.channel("pitch_displacement")[0]
    assert (down <= 1e-12).all() and down.min() < -1e-3  # nose down, by more than a milliradian
    nose, nose_free = grip.channel("vertical_force_nose")[0], free.channel("vertical_force_nose")[0]
    assert nose.max() > 1.02 * nose_free.max()
    for g in GEARS[1:]:  # the mains give up some of it
        assert grip.channel(f"vertical_force_{g}")[0].max() < free.channel(f"vertical_force_{g}")[0].max()


def test_the_bodys_surge_carries_the_drag_impulse(a320, landing):
    """Linear momentum: ``M·Δu + Σ m_x·(Δu − ẋ) = −∫ Σ D dt``, and the kinetic energy holds the surge's
    ``½·M·Δu² + Σ ½·m_x·(Δu − ẋ)²`` beside the vertical motions and the wheels' spin (within 0.1 %)."""
    t, sc = landing.t, rolling()
    mass = a320.sprung_mass * sc.mass_factor
    m_x = np.array(a320.fore_aft_mass.as_tuple())
    drag = gear_channels(landing, "drag_force").sum(axis=0)
    impulse = np.concatenate([[0.0], np.cumsum(0.5 * (drag[1:] + drag[:-1]) * np.diff(t))])
    xd = np.gradient(gear_channels(landing, "fore_aft_deflection"), t, axis=1)
    du = (m_x @ xd - impulse) / (mass + m_x.sum())
    surge = 0.5 * mass * du ** 2 + 0.5 * (m_x[:, None] * (du - xd) ** 2).sum(axis=0)
    body = (mass * landing.channel("bounce_velocity")[0] ** 2
            + a320.pitch_inertia * landing.channel("pitch_velocity")[0] ** 2
            + a320.roll_inertia * landing.channel("roll_velocity")[0] ** 2
            + np.array(a320.unsprung_mass.as_tuple()) @ gear_channels(landing, "gear_velocity") ** 2)
    rotary = np.array(a320.wheels.as_tuple()) * np.array(a320.wheel_inertia.as_tuple())
    spin = rotary @ gear_channels(landing, "wheel_speed") ** 2
    rest = landing.channel("kinetic_energy")[0] - 0.5 * (body + spin)
    assert du[-1] < -0.1  # the drag has slowed the aircraft
    assert np.abs(rest - surge).max() <= 1e-3 * surge.max()


def test_a_forward_speed_needs_the_physical_model_and_every_wheel_parameter(a320):
    with pytest.raises(ConfigError, match="forward speed needs the physical model"):
        simulate(a320, dataclasses.replace(rolling(), model="paper"), load_design("passive"))
    bare = dataclasses.replace(a320, wheel_inertia=type(a320.wheel_inertia)())
    with pytest.raises(ConfigError, match=r"aircraft\.wheel_inertia\.nose: missing"):
        simulate(bare, rolling(), load_design("passive"))
    with pytest.raises(ConfigError, match=r"aircraft\.cg_height: missing"):  # the drag's arm
        simulate(dataclasses.replace(a320, cg_height=math.nan), rolling(), load_design("passive"))


@pytest.mark.parametrize("args, message", [
    (("--forward-speed", "-1"), "--forward-speed = -1 m/s: must be >= 0"),
    (("--model", "paper", "--forward-speed", "60"), "a forward speed needs the physical model"),
])
def test_bad_forward_speed_is_one_error_line(capsys, args, message):
    code = main(["simulate", "--model", "physical", "--duration", "0.2", *args])
    cap = capsys.readouterr()
    assert code == 2 and cap.out == ""
    assert cap.err.count("\n") == 1 and cap.err.startswith("error:") and message in cap.err


@pytest.mark.parametrize("table, text, message", [
    ("wheel_inertia", "left = -22.0", "aircraft.wheel_inertia.left = -22 kg·m²: must be > 0"),
    ("scenario", "tyre_friction = 1.2", "scenario.tyre_friction = 1.2: must be <= 1"),
])
def test_bad_wheel_inputs_are_one_error_line(capsys, tmp_path, table, text, message):
    path = tmp_path / "ac.toml"
    source = (resources.files("activegear") / "presets" / "aircraft" / "a320.toml").read_text()
    scenario = tmp_path / "sc.toml"
    scenario.write_text('name = "s"\nmodel = "physical"\nforward_speed = 60.0\nduration = 0.2\n'
                        + (text + "\n" if table == "scenario" else ""))
    if table != "scenario":
        source = source.replace(f"[{table}]", f"[{table}]\n{text}", 1).replace("left = 22.0\n", "", 1)
    path.write_text(source)
    code = main(["simulate", "--aircraft", str(path), "--scenario", str(scenario)])
    cap = capsys.readouterr()
    assert code == 2 and cap.out == ""
    assert cap.err.count("\n") == 1 and cap.err.startswith("error:") and message in cap.err


def test_the_rolling_measures_are_those_of_the_histories(landing):
    e = landing.engineering()
    t = landing.t
    for i, g in enumerate(GEARS):
        drag = landing.channel(f"drag_force_{g}")[0]
        assert e["drag_force_peak"][0, i] == drag.max()
        assert e["spring_back_peak"][0, i] == -drag.min()
        end = np.flatnonzero((drag[1:] <= 0.0) & (drag[:-1] > 0.0))[0]
        touchdown = t[np.flatnonzero(landing.channel(f"vertical_force_{g}")[0] > 0.0)[0]]
        assert t[end] - touchdown <= e["spin_up_time"][0, i] <= t[end + 1] - touchdown


def test_a_landing_without_forward_speed_has_no_rolling_measures(a320):
    e = simulate(a320, rolling(0.0, duration=0.2), load_design("passive")).engineering()
    assert not {"drag_force_peak", "spring_back_peak", "spin_up_time"} & set(e)


def test_simulate_shows_the_drag_peaks_and_the_spin_up_time(capsys):
    code = main(["simulate", "--model", "physical", "--forward-speed", "70", "--duration", "0.3"])
    out = capsys.readouterr().out
    assert code == 0
    for g in GEARS:
        for row in ("drag force peak", "spring back peak", "spin up time"):
            assert f"{row} {g}" in out


@pytest.mark.parametrize("changes", [dict(rolling_resistance=0.02), dict(rolling_resistance=0.02, brake_torque=2e4)])
def test_the_wheels_angular_momentum_is_the_impulse_of_drag_less_rolling_resistance_and_brakes(a320, changes):
    """``∫ (D·r − T) dt = wheels·I·ω`` with ``T = μ_r·V·r + T_b·tanh(ω/ω_b)`` (mains), within 0.1 %."""
    resp = simulate(a320, rolling(**changes), load_design("passive"), sample_rate=10000.0, output_rate=10000.0)
    t = resp.t
    for i, g in enumerate(GEARS):
        drag, omega = resp.channel(f"drag_force_{g}")[0], resp.channel(f"wheel_speed_{g}")[0]
        vertical = resp.channel(f"vertical_force_{g}")[0]
        r = a320.rolling_radius.as_tuple()[i]
        brake = changes.get("brake_torque", 0.0) if i > 0 else 0.0
        net = drag * r - changes["rolling_resistance"] * vertical * r - brake * np.tanh(omega / BRAKE_SPEED)
        impulse = np.concatenate([[0.0], np.cumsum(0.5 * (net[1:] + net[:-1]) * np.diff(t))])
        momentum = a320.wheels.as_tuple()[i] * a320.wheel_inertia.as_tuple()[i] * omega
        assert np.abs(impulse - momentum).max() <= 1e-3 * np.abs(momentum).max()
    assert resp.engineering()["energy_balance_error"][0] < 1e-6


def test_once_rolling_the_drag_is_the_rolling_resistance_and_the_brake(a320):
    resp = simulate(a320, rolling(duration=1.6, rolling_resistance=0.02, brake_torque=2e4), load_design("passive"))
    late = resp.t > 1.2  # the spring-back has rung down; the lift is gone, the aircraft rests on its gear
    for i, g in enumerate(GEARS[1:], start=1):
        drag, vertical = resp.channel(f"drag_force_{g}")[0][late], resp.channel(f"vertical_force_{g}")[0][late]
        assert (vertical > 0.0).all()
        brake = 2e4 / a320.rolling_radius.as_tuple()[i]
        assert drag.mean() == pytest.approx(0.02 * vertical.mean() + brake, rel=2e-2)
