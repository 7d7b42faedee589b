"""An oleo strut's top-out stop carries its preload, its bottom stop is metal to metal (SPEC §7, issue 22)."""

import dataclasses

import numpy as np
import pytest

from activegear.config import load_aircraft, load_design, load_scenario
from activegear.config.schema import TyreDamping
from activegear.constants import ATMOSPHERIC_PRESSURE, GRAVITY
from activegear.model import TouchdownModel
from activegear.model.laws import gas_stiffness
from activegear.signals import layout
from activegear.sim import simulate
from activegear.sim.reference import reference_results

GEARS = ("nose", "left", "right")


def physical(name="three-point", **changes):
    return dataclasses.replace(load_scenario(name), model="physical", **changes)


def preload(oleo):
    """The gas preload at full extension, ``Aa·(p0 − p_atm)`` [N]."""
    return oleo.piston_area * (oleo.gas_pressure - ATMOSPHERIC_PRESSURE)


@pytest.fixture(scope="module")
def oleo_aircraft():
    return load_aircraft("a320-oleo")


@pytest.mark.parametrize("design", ["oleo", "oleo-ba2"])
@pytest.mark.parametrize("scenario", ["three-point", "two-point", "one-point"])
def test_the_first_sample_s_load_factor_is_one_and_the_gear_hangs_on_its_stop(oleo_aircraft, design, scenario):
    ac = oleo_aircraft
    if design == "oleo-ba2":  # a tyre's damper pushes at once, and the actuators' derivative term answers it
        ac = dataclasses.replace(ac, tyre_damping=TyreDamping())
    resp = simulate(ac, physical(scenario, duration=0.1), load_design(design), output_rate=1000.0)
    assert resp.channel("load_factor")[0, 0] == pytest.approx(1.0, abs=5e-3)
    # the gears' weights pitch the airframe a little (lift acts at the centre of gravity): an actuator answers that
    tol = 1e-9 if design == "oleo" else 1e-2
    for gear, m in zip(GEARS, ac.unsprung_mass.as_tuple()):
        # at t = 0: no travel, and the strut carries its gear's weight (tension), not the gas preload
        assert abs(resp.channel(f"suspension_travel_{gear}")[0, 0]) < 1e-12
        assert resp.channel(f"suspension_force_{gear}")[0, 0] == pytest.approx(-m * GRAVITY, rel=tol)


def test_a_tail_down_landing_s_nose_strut_carries_only_its_gear_until_its_tyre_touches(oleo_aircraft):
    design = load_design("oleo")
    resp = simulate(oleo_aircraft, physical("two-point", duration=2.0), design, output_rate=1000.0)
    touchdown = resp.events[0, layout.X_TOUCHDOWN]
    before = resp.t < touchdown - 0.002
    assert before.sum() > 1000  # the mains carry the aircraft alone for over a second
    m = oleo_aircraft.unsprung_mass.nose
    fs = resp.channel("suspension_force_nose")[0, before]
    # the hanging gear's own Newton law: the strut holds it and accelerates it with the airframe
    np.testing.assert_allclose(fs, -m * (GRAVITY - resp.channel("gear_acceleration_nose")[0, before]),
                               atol=1e-6 * m * GRAVITY)
    assert np.abs(fs).max() < 0.3 * preload(design.nose.oleo)  # far below the 21.4 kN preload
    model = TouchdownModel.build(oleo_aircraft, physical("two-point"), design)
    contact = model.top_out_preload[0, 0] / model.top_out_stiffness[0, 0]
    travel = resp.channel("suspension_travel_nose")[0, before]
    # it stays put: it moves by the stop's deflection under the gear's inertia only, and the stop never lets go
    assert np.abs(travel).max() < 2 * m * GRAVITY / model.top_out_stiffness[0, 0]
    assert travel.max() < 0.5 * contact


def test_under_a_load_below_its_preload_the_strut_rests_on_its_stop_as_the_closed_form_says(oleo_aircraft):
    # lift falls to 97 % of the weight only: each strut carries less than its preload and stays on its stop;
    # strong tyre damping brings the aircraft to rest within the run
    ac = dataclasses.replace(oleo_aircraft, tyre_damping=TyreDamping(nose=3e5, left=6e5, right=6e5))
    lift_end = 0.97
    sc = physical(sink_speed=0.05, lift_end=lift_end, duration=6.0)
    design = load_design("oleo")
    resp = simulate(ac, sc, design)
    assert resp.success[0]
    model = TouchdownModel.build(ac, sc, design)
    M, masses = ac.sprung_mass, np.array(ac.unsprung_mass.as_tuple())
    a, b = ac.nose_gear_arm, ac.main_gear_arm
    body = M * GRAVITY - lift_end * (M + masses.sum()) * GRAVITY  # what the struts carry of the airframe
    load = body * np.array([b / (a + b), a / (2 * (a + b)), a / (2 * (a + b))])
    # the stop lets go of (preload − load) from its deflection at rd = 0, where it carries preload + m·g;
    # the gas stiffens by its slope at full extension meanwhile
    oleo = (design.nose.oleo, design.main.oleo, design.main.oleo)
    k_gas = np.array([gas_stiffness(0.0, o.piston_area, o.gas_pressure, o.gas_volume, o.polytropic_index)
                      for o in oleo])
    expected = (load + masses * GRAVITY) / (model.top_out_stiffness[0] + k_gas)
    for i, gear in enumerate(GEARS):
        assert load[i] < preload(oleo[i])
        assert resp.channel(f"suspension_force_{gear}")[0, -1] == pytest.approx(load[i], rel=2e-3)
        assert resp.channel(f"suspension_travel_{gear}")[0, -1] == pytest.approx(expected[i], rel=5e-3)


def test_the_oleo_bottom_stop_is_ten_times_the_gas_spring_at_full_stroke(oleo_aircraft):
    design = load_design("oleo")
    model = TouchdownModel.build(oleo_aircraft, physical(), design)
    for i, gear in enumerate((design.nose, design.main, design.main)):
        o = gear.oleo
        full = gas_stiffness(gear.stroke, o.piston_area, o.gas_pressure, o.gas_volume, o.polytropic_index)
        assert model.stop_stiffness[0, i] == pytest.approx(10.0 * full, rel=1e-12)
    # given explicitly, it is taken as it is
    stiff = dataclasses.replace(design, main=dataclasses.replace(design.main, stop_stiffness=2e9))
    assert (TouchdownModel.build(oleo_aircraft, physical(), stiff).stop_stiffness[0, 1:] == 2e9).all()


def test_a_hard_landing_bottoms_on_the_metal_stop_and_reports_it_as_the_reference_does(oleo_aircraft):
    design = load_design("oleo")
    sc = physical(sink_speed=7.0, duration=0.6)  # over twice the limit sink speed: the sized struts run out of stroke
    resp = simulate(oleo_aircraft, sc, design, record=False)
    e = resp.engineering()
    strokes = np.array([design.nose.stroke, design.main.stroke, design.main.stroke])
    bottomed = e["bottomed"][0]
    assert bottomed.any()
    # the event is the stroke passing its limit, and the first gear to bottom sets its time
    np.testing.assert_array_equal(bottomed, e["stroke_max"][0] > strokes)
    assert np.isfinite(resp.events[0, layout.X_BOTTOM:layout.X_BOTTOM + 3][bottomed]).all()
    assert (resp.events[0, layout.X_BOTTOM:layout.X_BOTTOM + 3][~bottomed] == np.inf).all()
    # metal to metal: the stroke passes its limit by a few millimetres at most
    assert (e["stroke_max"][0][bottomed] < strokes[bottomed] + 3e-3).all()
    _, ref = reference_results(oleo_aircraft, sc, design, method="LSODA")
    np.testing.assert_array_equal(e["bottomed"][0], ref["bottomed"])
    for key in ("strut_force_peak", "stroke_max", "load_factor_peak"):
        np.testing.assert_allclose(e[key][0], ref[key], rtol=5e-3, err_msg=key)
