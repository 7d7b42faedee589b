"""`activegear size`: a passive oleo gear sized on the simulated drop tests holds its design load, its
reserve-energy drop and its target efficiency, and the design passes every landing case; its gas spring
follows the pressure ratios' closed form and its metering pin narrows along the stroke."""

import json
import math
from dataclasses import replace

import numpy as np
import pytest
from rich.cells import cell_len

from activegear.certify.droptest import drop_test, drop_weight
from activegear.certify.design_sizing import size_oleo_design
from activegear.certify.run import certify
from activegear.certify.sizing import (PIN_SMALLEST, GearSizingTargets, closure_history, gas_spring,
                                      gear_design_load, ideal_drop, metering_pin)
from activegear.cli.app import main
from activegear.config import load_aircraft, load_design
from activegear.constants import ATMOSPHERIC_PRESSURE, GRAVITY
from activegear.model.laws import gas_force, orifice_coefficient, stroke_at_gas_force

#: static stroke against the isothermal closed form (issue 22)
STATIC_TOL = 5e-3


#: the tests that use the session's oleo_design_sizing run on one worker, so that it is sized once
OLEO_SIZING = pytest.mark.xdist_group("oleo-design-sizing")


@pytest.fixture(scope="module")
def a320_oleo():
    return load_aircraft("a320-oleo")


@pytest.fixture(scope="module")
def main_gear(oleo_design_sizing):
    return oleo_design_sizing.gears["main"]


@OLEO_SIZING
def test_the_static_stroke_is_the_isothermal_closed_form(main_gear):
    z, o = main_gear, main_gear.strut.oleo
    # p0·V0 = p·(V0 − Aa·s) at the static load: s = V0/Aa·(1 − p0/p_s), p_s = F/Aa + p_atm
    closed = o.gas_volume / o.piston_area * (1.0 - o.gas_pressure / (z.strut_static_load / o.piston_area
                                                                     + ATMOSPHERIC_PRESSURE))
    assert z.static_stroke == pytest.approx(closed, rel=STATIC_TOL)
    law = stroke_at_gas_force(z.strut_static_load, o.piston_area, o.gas_pressure, o.gas_volume, 1.0,
                              ATMOSPHERIC_PRESSURE)
    assert z.static_stroke == pytest.approx(law, rel=STATIC_TOL)
    # and not the polytropic one the impact uses, which is shorter by more than the tolerance
    impact = stroke_at_gas_force(z.strut_static_load, o.piston_area, o.gas_pressure, o.gas_volume, 1.1,
                                 ATMOSPHERIC_PRESSURE)
    assert abs(impact - z.static_stroke) > 2 * STATIC_TOL * z.static_stroke


def test_the_gas_spring_keeps_the_pressure_ratios():
    T = GearSizingTargets()
    gas = gas_spring(300e3, 0.4, T)
    p_static = 300e3 / gas["piston_area"] + ATMOSPHERIC_PRESSURE
    assert p_static == pytest.approx(T.static_pressure, rel=1e-12)
    assert gas["gas_pressure"] * T.static_ratio == pytest.approx(T.static_pressure, rel=1e-12)
    full = gas_force(0.4, gas["piston_area"], gas["gas_pressure"], gas["gas_volume"], 1.0, 0.0) / gas["piston_area"]
    assert full == pytest.approx(T.compressed_ratio * gas["gas_pressure"], rel=1e-12)


@OLEO_SIZING
def test_the_sized_main_gear_holds_its_design_load_efficiency_and_reserve(a320_oleo, main_gear):
    z = main_gear
    assert z.holds, z.checks
    limits = a320_oleo.limits
    # the drop's design load, lowered where the landing cases need it
    assert gear_design_load(a320_oleo, "main") == min(limits.limit_load.left,
                                                      (limits.limit_load_factor - 1.0) * z.drop_weight)
    assert z.design_load <= gear_design_load(a320_oleo, "main")
    limit, reserve = z.drops["10 ft/s"], z.drops["12 ft/s"]
    assert limit.load_factor <= limits.limit_load_factor and limit.passed and reserve.passed
    assert limit.efficiency >= 0.85
    assert max(limit.strut_force_peak, limit.reaction_peak) <= z.design_load
    assert not reserve.bottomed and reserve.stroke_max < z.strut.stroke
    # the drops are the drop test's own, at the former §25.725(b) drop weight
    assert limit.static_load == pytest.approx(drop_weight(a320_oleo, "main"), rel=1e-12)


@pytest.fixture
def sized_by_cli(monkeypatch, tmp_path, oleo_design_sizing, capsys):
    """``activegear size`` at COLUMNS=80 with the session's sizing in place of its own run: (exit code, stdout)."""
    from activegear.certify import design_sizing
    from activegear.cli import _console

    monkeypatch.setattr(design_sizing, "size_oleo_design", lambda *args, **kwargs: oleo_design_sizing)
    monkeypatch.setenv("COLUMNS", "80")
    for console in (_console.out, _console.err):
        monkeypatch.setattr(console, "_width", None)
    code = main(["size", "--aircraft", "a320-oleo", "--out", str(tmp_path)])
    cap = capsys.readouterr()
    return code, cap.out, cap.err


@OLEO_SIZING
def test_the_sized_design_file_drops_as_the_sizing_said(tmp_path, a320_oleo, main_gear, sized_by_cli):
    assert sized_by_cli[0] == 0
    for name in ("design.toml", "sizing.md", "sizing.json", "pin.csv", "load_stroke.png", "pressures_pin.png"):
        assert (tmp_path / name).stat().st_size > 0
    design = load_design(tmp_path / "design.toml")
    assert design.main == main_gear.strut
    r = drop_test(a320_oleo, design, "main")
    assert r.efficiency == pytest.approx(main_gear.drops["10 ft/s"].efficiency, rel=1e-9)
    report = (tmp_path / "sizing.md").read_text()
    assert "Metering pin" in report and "## Landing cases" in report
    assert json.loads((tmp_path / "sizing.json").read_text())["landing_cases"]["pass"] is True


@OLEO_SIZING
def test_the_size_summary_fits_80_columns(sized_by_cli):
    code, out, err = sized_by_cli
    assert code == 0 and "landing cases: 6 of 6 pass" in out
    for line in (out + err).splitlines():
        assert cell_len(line) <= 80, line


def test_the_metering_pin_holds_the_ideal_drop_at_its_load():
    # at each station inside the stroke, gas + friction + the orifice of the pin's area at the ideal drop's
    # closure rate = the load (a well-damped tyre: the wheel does not ring, the history is smooth)
    T = GearSizingTargets()
    weight, load = 300e3, 450e3
    ideal = ideal_drop(weight / GRAVITY, 300.0, 3e6, 3e4, load, 3.05)
    gas = {**gas_spring(weight - 300.0 * GRAVITY, 0.4, T), "stroke": 0.4}
    stations, area = metering_pin(ideal["stroke"], ideal["rate"], load, gas, T)
    assert stations[0] == 0.0 and stations[-1] == 0.4 and np.all(area > 0)
    # the energy the ideal strut absorbs at its flat load is what the tyre leaves of the drop's
    energy = 0.5 * weight / GRAVITY * 3.05 ** 2
    assert 0.5 * energy < load * ideal["stroke_used"] < energy
    s, v = ideal["stroke"], ideal["rate"]
    inside = (stations > s[2]) & (stations < s[-3])
    rate = np.interp(stations[inside], s, v)
    f_gas = gas_force(stations[inside], gas["piston_area"], gas["gas_pressure"], gas["gas_volume"],
                      T.impact_index, ATMOSPHERIC_PRESSURE)
    total = f_gas * (1 + T.friction) + orifice_coefficient(T.oil_density, gas["piston_area"],
                                                            T.discharge_coefficient, area[inside]) * rate ** 2
    assert inside.sum() >= 5
    np.testing.assert_allclose(total, load, rtol=0.03)


def test_a_bad_efficiency_target_is_one_error_and_exit_2(tmp_path, capsys):
    assert main(["size", "--efficiency", "1.5", "--out", str(tmp_path / "x")]) == 2
    assert "efficiency" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


@OLEO_SIZING
@OLEO_SIZING
def test_the_oleo_presets_are_the_sized_struts(a320_oleo, oleo_design_sizing):
    nose = oleo_design_sizing.gears["nose"]
    assert nose.holds, nose.checks
    assert nose.pin_used and nose.drops["10 ft/s"].efficiency > nose.constant_orifice.efficiency
    for name in ("oleo", "oleo-ba2"):
        design = load_design(name)
        for strut, sized in ((design.main, oleo_design_sizing.design.main), (design.nose, nose.strut)):
            assert (strut.stroke, strut.oleo) == (sized.stroke, sized.oleo), name
    # the aircraft's available strokes follow the sized gear
    assert a320_oleo.limits.stroke.as_tuple() == (nose.strut.stroke, *(2 * (oleo_design_sizing.design.main.stroke,)))


def test_the_oleo_preset_passes_every_landing_case(a320_oleo):
    result = certify(a320_oleo, load_design("oleo"))
    assert result.passed, [f.text for c in result.designs[0].cases for f in c.failures]
    level = result.designs[0].case("landing-weight-10fps")
    assert 2.3 < level.load_factor_peak <= a320_oleo.limits.limit_load_factor


@OLEO_SIZING
def test_the_sizing_lowers_the_design_loads_until_the_landing_cases_pass(a320_oleo, oleo_design_sizing):
    z, T = oleo_design_sizing, GearSizingTargets()
    assert z.passed and z.holds and not z.failures
    assert z.message == f"every landing case passes after {len(z.rounds)} rounds"
    first, second = z.rounds[0], z.rounds[1]
    # the drop sizing alone gives a three-point landing above the limit load factor
    assert first["design_load"] == {g: gear_design_load(a320_oleo, g) for g in ("main", "nose")}
    assert any("landing-weight-10fps: load factor" in f for f in first["failures"])
    n, limit = first["load_factor_peak"], a320_oleo.limits.limit_load_factor
    assert n > limit
    # then both design loads fall by what brings the load factor (1 + reactions/W) under its limit, with the margin
    for g in ("main", "nose"):
        assert second["design_load"][g] == pytest.approx(
            first["design_load"][g] * (1 - T.load_margin) * (limit - 1) / (n - 1), rel=1e-12)
    assert z.rounds[-1]["load_factor_peak"] <= limit
    assert z.design.main == z.gears["main"].strut and z.design.nose == z.gears["nose"].strut


def test_a_landing_case_no_adjustment_reaches_is_reported_not_retried(a320_oleo, monkeypatch, tmp_path, capsys):
    # a gear kept from the base design that fails cannot be resized: one round, and its failure said
    base = load_design("oleo")
    short = replace(base, main=replace(base.main, stroke=0.25))
    result = size_oleo_design(a320_oleo, short, ("nose",), rounds=3)
    assert len(result.rounds) == 1 and not result.passed and list(result.gears) == ["nose"]
    assert any(": left main bottomed" in f for f in result.failures), result.failures
    assert result.message.startswith("the landing cases fail in a way resizing the nose gear cannot reach: ")
    # size says so, case by case, and exits 1 (the files written)
    from activegear.certify import design_sizing

    monkeypatch.setattr(design_sizing, "size_oleo_design", lambda *args, **kwargs: result)
    assert main(["size", "--aircraft", "a320-oleo", "--gear", "nose", "--out", str(tmp_path)]) == 1
    out = capsys.readouterr().out
    assert "fails: landing-weight-10fps: left main bottomed" in out and "cannot reach" in out
    assert (tmp_path / "design.toml").exists()


@OLEO_SIZING
def test_the_sized_main_gear_uses_its_metering_pin_within_its_design_load(main_gear):
    # the point of a pin: a flatter load-stroke curve than the constant orifice's, at 0.85-0.9, within the load
    z = main_gear
    assert z.pin_used and z.strut.oleo.metering_pin is not None
    np.testing.assert_allclose(z.strut.oleo.metering_pin.area, z.pin_area, rtol=0)
    limit, constant = z.drops["10 ft/s"], z.constant_orifice
    assert limit.efficiency >= 0.85 and limit.efficiency > constant.efficiency
    assert max(limit.strut_force_peak, limit.reaction_peak) <= z.design_load
    reserve = z.drops["12 ft/s"]
    assert not reserve.bottomed and reserve.stroke_max <= (1.0 - z.targets.stroke_margin) * z.strut.stroke
    # the pin never closes the orifice: its smallest area is the bound the fixed-step simulator runs
    area = np.asarray(z.strut.oleo.metering_pin.area)
    assert area.min() >= 0.99 * PIN_SMALLEST * area.max()
    # and, as a real pin, narrows along the stroke
    assert np.all(np.diff(area) <= 0.0) and area[0] > area[-1]
    # and the drop runs the pin: without it (the constant orifice) the same strut drops differently
    assert limit.efficiency != pytest.approx(constant.efficiency, abs=1e-3)


def test_the_closure_history_is_the_drop_s_own_stroke_against_time(a320_oleo):
    # the pin is computed from it: the time the bins' mean rates take over their strokes is the time the drop
    # takes from touchdown to its first stroke maximum, and the rate peaks near the drop's largest closure rate
    r = drop_test(a320_oleo, load_design("oleo"), "main")
    h = closure_history(r)
    t, s = r.response.t, r.response.channel("suspension_travel_nose")[0]
    k = int(np.argmax(s))
    moving = np.flatnonzero(s > 0.0)[0]
    width = h["stroke"][1] - h["stroke"][0]
    assert h["stroke_used"] == pytest.approx(s[k], rel=1e-12)
    assert np.sum(width / h["rate"]) == pytest.approx(t[k] - t[moving - 1], abs=2e-3)
    assert h["rate"].max() == pytest.approx(np.gradient(s, t)[:k].max(), rel=0.02)
