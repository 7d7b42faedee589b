"""The certification landing cases: they run on every kind of design, their numbers are those of the
physical model's simulate, the pass/fail rules and exit codes, the presets' limits follow their rule,
the stroke sizing's bisection is tight and its textbook estimate is the oleo sizing's."""

import dataclasses
import json
import math

import numpy as np
import pandas as pd
import pytest

from activegear.certify.cases import CASE_NAMES, CASES, CertifySettings, case_scenario, nose_clear_pitch
from activegear.certify.limits import effective_masses, estimate_limits, static_loads
from activegear.certify.run import certify, with_end_stops
from activegear.certify.sizing import size_strokes, textbook_stroke
from activegear.cli.app import main
from activegear.config import dumps, load_aircraft, load_design
from activegear.errors import ConfigError
from activegear.model.oleo import SizingAssumptions, size_strut, static_strut_loads
from activegear.sim import simulate

SHORT = CertifySettings(duration=1.0)  # the impacts are over by 0.8 s
CASE_KEYS = {"name", "regulation", "sink_speed", "mass", "pitch_deg", "roll_deg", "load_factor_peak",
             "strut_force_peak", "tyre_force_peak", "stroke_max", "efficiency", "bottomed", "pass", "failures"}
#: a soft linear strut that meets every limit of the a320 preset given enough stroke
SOFT = {"name": "soft", "nose": {"ks": 3.0e5, "cs": 7.0e4}, "main": {"ks": 1.0e6, "cs": 1.0e5}}


def run(capsys, *args):
    code = main(list(args))
    cap = capsys.readouterr()
    return code, cap.out, cap.err


def _toml(tmp_path, name, **objects):
    path = tmp_path / f"{name}.toml"
    path.write_text(dumps(**objects))
    return str(path)


def test_every_case_runs_on_passive_active_and_oleo_designs():
    ac = load_aircraft("a320-oleo")
    result = certify(ac, [load_design(n) for n in ("passive", "ba2", "oleo")], SHORT)
    assert [d.design.name for d in result.designs] == ["passive", "ba2", "oleo"]
    for d in result.designs:
        assert [c.case.name for c in d.cases] == list(CASE_NAMES)
        for c in d.cases:
            assert c.load_factor_peak > 1.0 and c.tyre_force_peak[1:].min() > 0.0, (d.design.name, c.case.name)
            np.testing.assert_allclose(c.stroke_fraction, c.stroke_max / np.array(ac.limits.stroke.as_tuple()))
            assert c.passed == (not c.failures)
    # every strut has an end stop: the available stroke where the design gives none
    assert result.designs[0].design.main.stroke == ac.limits.stroke.left
    assert result.designs[2].design.main.stroke == load_design("oleo").main.stroke
    doc = result.to_dict()
    assert set(doc["designs"][0]["cases"][0]) >= CASE_KEYS
    assert doc["pass"] is False  # the paper's and the textbook's designs exceed the estimated limits


def test_the_numbers_of_a_case_are_those_of_simulate_on_the_physical_model(capsys, tmp_path):
    ac = load_aircraft("a320")
    code, out, _ = run(capsys, "certify", "--design", "ba2", "--duration", "1", "--json")
    assert code == 4
    doc = json.loads(out)
    flown = _toml(tmp_path, "ba2", design=with_end_stops(load_design("ba2"), ac.limits))
    for case in doc["cases"]:
        mass_factor = case["mass"] / ac.sprung_mass
        code, out, _ = run(capsys, "simulate", "--model", "physical", "--lift-decay-time", "inf", "--design", flown,
                           "--duration", "1", "--sink-speed", repr(case["sink_speed"]),
                           "--mass-factor", repr(mass_factor), "--pitch-deg", repr(case["pitch_deg"]),
                           "--roll-deg", repr(case["roll_deg"]), "--json")
        assert code == 0
        e = json.loads(out)["engineering"]
        for key in ("load_factor_peak", "strut_force_peak", "tyre_force_peak", "stroke_max", "efficiency",
                    "bottomed"):
            assert case[key] == e[key], (case["name"], key)


def test_a_design_with_too_little_stroke_fails_the_reserve_energy_case_by_bottoming(capsys, tmp_path):
    # the passive mains use 0.26 m at 10 ft/s and 0.31 m at 12 ft/s: a 0.28 m strut bottoms only in the latter
    passive = load_design("passive")
    short = _toml(tmp_path, "short", design=dataclasses.replace(passive, name="short",
                                                                 main=dataclasses.replace(passive.main, stroke=0.28)))
    code, out, err = run(capsys, "certify", "--design", short, "--duration", "1", "--json")
    assert code == 4, err
    cases = {c["name"]: c for c in json.loads(out)["cases"]}
    reserve = cases["reserve-energy-12fps"]
    assert not reserve["pass"] and reserve["bottomed"] == {"nose": False, "left": True, "right": True}
    assert any("left main bottomed" in f for f in reserve["failures"])
    assert not cases["landing-weight-10fps"]["bottomed"]["left"]


def test_a_design_within_every_limit_passes_and_exits_0(capsys, tmp_path):
    ac = load_aircraft("a320")
    longer = dataclasses.replace(ac.limits, stroke=dataclasses.replace(ac.limits.stroke, nose=0.45, left=0.45,
                                                                       right=0.45))
    aircraft = _toml(tmp_path, "ac", aircraft=dataclasses.replace(ac, limits=longer))
    design = _toml(tmp_path, "soft", design=load_design(SOFT))
    code, out, err = run(capsys, "certify", "--aircraft", aircraft, "--design", design, "--duration", "1", "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert doc["pass"] is True and all(c["pass"] and c["failures"] == [] for c in doc["cases"])
    code, out, _ = run(capsys, "certify", "--aircraft", aircraft, "--design", design, "--design", "passive",
                       "--duration", "1", "--json")
    doc = json.loads(out)
    assert code == 4 and doc["pass"] is False
    assert [d["pass"] for d in doc["designs"]] == [True, False]  # side by side


def test_the_level_nose_clear_attitude_is_the_smallest_that_keeps_the_nose_clear():
    ac, d = load_aircraft("a320"), with_end_stops(load_design("passive"), load_aircraft("a320").limits)
    pitch = nose_clear_pitch(ac, d, SHORT, tolerance=0.01)
    case = next(c for c in CASES if c.name == "level-nose-clear")

    def nose_touch_and_mains_peak(p):
        resp = simulate(ac, case_scenario(ac, case, SHORT, p), d, output_rate=1000.0)
        mains = resp.t[np.argmax(resp.channel("suspension_travel_left")[0])]
        return resp.events[0, 2], mains

    touch, peak = nose_touch_and_mains_peak(pitch)
    assert touch > peak
    touch, peak = nose_touch_and_mains_peak(pitch - 0.02)
    assert touch < peak  # a hair less and the nose shares the mains' impact
    assert 1.0 < pitch < 12.0


def test_the_presets_limits_follow_their_rule():
    for name in ("a320", "a320-oleo"):
        ac = load_aircraft(name)
        assert dataclasses.replace(ac.limits, stroke=estimate_limits(ac).stroke) == estimate_limits(ac)
        assert (ac.landing_mass, ac.takeoff_mass) == (64500.0, 73500.0)
    # a320's available strokes are the textbook's; a320-oleo's follow its sized gear (the oleo preset's struts)
    assert load_aircraft("a320").limits == estimate_limits(load_aircraft("a320"))
    oleo = load_design("oleo")
    assert load_aircraft("a320-oleo").limits.stroke.as_tuple() == (oleo.nose.stroke, oleo.main.stroke, oleo.main.stroke)
    ac = load_aircraft("a320")
    # a gear that meets the runway alone arrests 1/(1/M + x²/I_pitch + y²/I_roll) of the airframe, plus its wheel
    M, Ip, Ir = ac.sprung_mass, ac.pitch_inertia, ac.roll_inertia
    nose = 1 / (1 / M + ac.nose_gear_arm ** 2 / Ip) + ac.unsprung_mass.nose
    main = 1 / (1 / M + ac.main_gear_arm ** 2 / Ip + ac.left_gear_arm ** 2 / Ir) + ac.unsprung_mass.left
    np.testing.assert_allclose(effective_masses(ac), [nose, main, main], rtol=1e-12)
    assert ac.limits.limit_load.nose == pytest.approx(1.5 * 9.80665 * nose, rel=1e-3)
    assert nose > 2 * static_loads(ac)[0] / 9.80665  # the nose gear's dynamic load: several times its static one
    sizing = [size_strut(w, 3.0e6).stroke for w in static_strut_loads(ac)]
    assert ac.limits.stroke.as_tuple() == tuple(sizing)
    assert ac.limits.limit_load_factor == 2.5


def test_the_textbook_estimate_is_the_oleo_sizing_without_its_margin():
    ac = load_aircraft("a320")
    assume = SizingAssumptions()
    for gear in (0, 1):
        stroke, case = textbook_stroke(ac, gear)
        # Raymer's S = V²/(2gηN) − (η_t/η)·N·W/k_t, with W the tyre's static load (its strut's and its wheel's)
        sized = size_strut(static_loads(ac)[gear], 3.0e6, assume).stroke - assume.margin
        assert stroke == pytest.approx(sized, abs=1e-4) and case == "landing-weight-10fps"


def test_the_sized_strokes_pass_every_case_and_half_a_percent_less_does_not():
    ac, soft = load_aircraft("a320"), load_design(SOFT)
    sized = {s.gear: s for s in size_strokes(ac, soft, SHORT)}
    assert sized["nose"].passes and sized["main"].passes and not sized["main"].remaining
    pitch = nose_clear_pitch(ac, with_end_stops(soft, ac.limits), SHORT)

    def passes(nose, main):
        strokes = dataclasses.replace(ac.limits.stroke, nose=nose, left=main, right=main)
        aircraft = dataclasses.replace(ac, limits=dataclasses.replace(ac.limits, stroke=strokes))
        design = dataclasses.replace(soft, nose=dataclasses.replace(soft.nose, stroke=nose),
                                     main=dataclasses.replace(soft.main, stroke=main))
        return certify(aircraft, design, SHORT, nose_clear=[pitch]).passed

    nose, main = sized["nose"].stroke, sized["main"].stroke
    assert passes(nose, main)
    assert not passes(0.995 * nose, main)
    assert not passes(nose, 0.995 * main)
    # more than the textbook's ideal oleo (efficiency 0.8) needs, and more than the a320's available main stroke
    assert nose > sized["nose"].textbook and main > sized["main"].textbook > 0.0
    assert main > ac.limits.stroke.left


def test_out_writes_a_self_contained_report(capsys, tmp_path):
    out_dir = tmp_path / "cert"
    code, _, err = run(capsys, "certify", "--design", "passive", "--design", "ba2", "--duration", "1",
                       "--out", str(out_dir))
    assert code == 4
    html = (out_dir / "certify.html").read_text()
    assert html.startswith("<!DOCTYPE html>") and "<script" not in html and "http" not in html
    assert html.count('src="data:image/png;base64,') == len(CASES)
    md = (out_dir / "certify.md").read_text()
    assert "## Results" in md and "landing-weight-10fps" in md and "figures/one-gear.png" in md
    frame = pd.read_csv(out_dir / "certify.csv")
    assert len(frame) == 2 * len(CASES) and set(frame["case"]) == set(CASE_NAMES)
    assert frame["pass"].dtype == bool and "stroke_max_left" in frame.columns
    doc = json.loads((out_dir / "certify.json").read_text())
    assert [d["design"] for d in doc["designs"]] == ["passive", "ba2"]
    for case in CASE_NAMES:
        assert (out_dir / "figures" / f"{case}.png").read_bytes()[:4] == b"\x89PNG"


def test_an_aircraft_without_limits_is_one_error_line(capsys, tmp_path):
    ac = load_aircraft("a320")
    bare = _toml(tmp_path, "bare", aircraft=dataclasses.replace(ac, limits=None))
    code, out, err = run(capsys, "certify", "--aircraft", bare, "--out", str(tmp_path / "never"))
    assert code == 2 and out == "" and err.count("\n") == 1 and "aircraft.limits: missing table" in err
    assert not (tmp_path / "never").exists()  # nothing written before the check
    no_mass = _toml(tmp_path, "no_mass", aircraft=dataclasses.replace(ac, takeoff_mass=math.nan))
    code, _, err = run(capsys, "certify", "--aircraft", no_mass)
    assert code == 2 and "aircraft.takeoff_mass: missing" in err


@pytest.mark.parametrize("args, message", [
    (("--duration", "0"), "--duration = 0 s: must be in (0, 600]"),
    (("--tail-down-deg", "95"), "--tail-down-deg = 95 deg: must be in (0, 90)"),
    (("--nose-clear-deg", "-1"), "--nose-clear-deg = -1 deg"),
])
def test_bad_case_flags_are_one_error_line(capsys, args, message):
    code, out, err = run(capsys, "certify", *args)
    assert code == 2 and out == "" and err.count("\n") == 1 and message in err


@pytest.mark.parametrize("change, message", [
    ({"landing_mass": -1.0}, "aircraft.landing_mass = -1 kg: must be > 0"),
    ({"takeoff_mass": 60000.0}, "aircraft.takeoff_mass = 60000 kg: must be >= landing_mass = 64500 kg"),
    ({"limits": {"stroke": {"nose": 0.3, "left": 0.3, "right": 0.3}, "limit_load_factor": 1.0,
                 "limit_load": {"nose": 1e5, "left": 1e5, "right": 1e5}}},
     "aircraft.limits.limit_load_factor = 1 1: must be > 1"),
    ({"limits": {"stroke": {"nose": 0.3, "left": -0.3, "right": 0.3}, "limit_load_factor": 2.0,
                 "limit_load": {"nose": 1e5, "left": 1e5, "right": 1e5}}},
     "aircraft.limits.stroke.left = -0.3 m: must be > 0"),
    ({"limits": {"stroke": {"nose": 0.3, "left": 0.3, "right": 0.3}, "limit_load_factor": 2.0}},
     "aircraft.limits.limit_load: missing key"),
])
def test_each_rule_of_the_weights_and_limits_names_its_field(change, message):
    data = json.loads(json.dumps({k: v for k, v in dataclasses.asdict(load_aircraft("a320")).items()}))
    data.update(change)
    with pytest.raises(ConfigError) as info:
        load_aircraft(data)
    assert message in str(info.value)


def test_the_help_documents_every_exit_code(capsys):
    code, out, _ = run(capsys, "certify", "--help")
    text = " ".join(out.split())
    assert code == 0
    for meaning in ("0 every case passes", "4 a case fails", "2 bad usage", "3 internal error", "130 interrupted"):
        assert meaning in text


def test_an_oleo_design_s_least_strokes_are_found_within_its_gas_column():
    """An oleo strut's bisection starts where its gas alone carries 3x the limit load, and keeps the bottom stop
    of the strut as designed (a stop derived at each trial stroke would be unboundedly stiff near the column's end)."""
    ac, oleo = load_aircraft("a320-oleo"), load_design("oleo")
    sized = {s.gear: s for s in size_strokes(ac, oleo, SHORT, rtol=1e-2)}
    for gear, strut in (("nose", oleo.nose), ("main", oleo.main)):
        s = sized[gear]
        assert s.stroke is not None and 0.5 * strut.stroke < s.stroke < strut.oleo.gas_length, (gear, s)
        # what it leaves failing at the longest stroke is no bottoming (the landing's load factor, if anything)
        assert not any("bottom" in text for text in s.remaining), s.remaining
