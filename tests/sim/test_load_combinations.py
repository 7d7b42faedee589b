"""Load combinations of a rolling landing: each gear's (vertical, drag, side) at its three extremes (issue 23, 4)."""

import dataclasses
import json

import numpy as np
import pytest

from activegear.cli.app import main
from activegear.config import load_aircraft, load_design, load_scenario
from activegear.signals import load_combinations, load_combinations_to_dict
from activegear.sim import simulate

GEARS = ("nose", "left", "right")
CONDITIONS = ("max vertical", "spin-up", "spring-back")


def rolling(forward_speed=70.0, duration=0.3, **changes):
    return dataclasses.replace(load_scenario("three-point"), model="physical", duration=duration,
                               forward_speed=forward_speed, **changes)


@pytest.fixture(scope="module")
def landing():
    """A crabbed A320 landing at 70 m/s (side loads too), recorded on the measure grid."""
    return simulate(load_aircraft("a320"), rolling(crab_angle=3.0), load_design("passive"), output_rate=1000.0)


@pytest.fixture(scope="module")
def table(landing):
    return load_combinations(landing)


def _row(table, gear, condition):
    rows = table[(table["gear"] == gear) & (table["condition"] == condition)]
    assert len(rows) == 1
    return rows.iloc[0]


def test_one_row_per_gear_and_condition(table):
    assert list(table.columns) == ["gear", "condition", "time [s]", "vertical [N]", "drag [N]", "side [N]"]
    assert list(zip(table["gear"], table["condition"])) == [(g, c) for g in GEARS for c in CONDITIONS]


def test_the_triple_at_max_vertical_is_the_channels_at_its_sample(landing, table):
    for g in GEARS:
        vertical = landing.channel(f"vertical_force_{g}")[0]
        k = int(np.argmax(vertical))
        row = _row(table, g, "max vertical")
        assert row["time [s]"] == landing.t[k]
        assert row["vertical [N]"] == vertical.max()
        assert row["drag [N]"] == landing.channel(f"drag_force_{g}")[0][k]
        assert row["side [N]"] == landing.channel(f"side_force_{g}")[0][k]
    assert np.abs(table["side [N]"]).max() > 1e3  # the crab loads the tyres sideways


def test_spin_up_is_the_drag_peak_and_spring_back_the_drag_minimum(landing, table):
    peak = landing.engineering("drag_force_peak")[0]
    spring_back = landing.engineering("spring_back_peak")[0]
    for i, g in enumerate(GEARS):
        drag = landing.channel(f"drag_force_{g}")[0]
        spin_up, back = _row(table, g, "spin-up"), _row(table, g, "spring-back")
        assert spin_up["drag [N]"] == peak[i]
        assert back["drag [N]"] == drag.min() == -spring_back[i]
        assert back["drag [N]"] < 0.0 < spin_up["drag [N]"]
        assert spin_up["time [s]"] < back["time [s]"]  # the gear springs forward after it spun up
        k = int(np.argmax(drag))
        assert spin_up["vertical [N]"] == landing.channel(f"vertical_force_{g}")[0][k]


def test_a_landing_without_forward_speed_has_no_combinations():
    resp = simulate(load_aircraft("a320"), rolling(0.0, duration=0.2), load_design("passive"), output_rate=1000.0)
    table = load_combinations(resp)
    assert table.empty and list(table.columns)[:2] == ["gear", "condition"]
    assert load_combinations_to_dict(table) == {}


def test_the_json_form_keeps_every_value(table):
    doc = load_combinations_to_dict(table)
    assert set(doc) == set(GEARS) and all(set(doc[g]) == set(CONDITIONS) for g in GEARS)
    assert doc["left"]["spin-up"]["drag_N"] == _row(table, "left", "spin-up")["drag [N]"]


def test_simulate_prints_the_load_combinations_within_80_columns(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "80")
    code = main(["simulate", "--model", "physical", "--forward-speed", "70", "--duration", "0.3"])
    out = capsys.readouterr().out
    assert code == 0
    assert "Load combinations, passive" in out
    lines = out[out.index("Load combinations"):].splitlines()
    assert max(len(line) for line in lines) <= 80
    for g in GEARS:
        for c in CONDITIONS:
            assert any([cell.strip() for cell in line.split("│")[1:3]] == [g, c] for line in lines)


def test_simulate_json_has_the_load_combinations_on_the_measure_grid(capsys):
    code = main(["simulate", "--model", "physical", "--forward-speed", "70", "--duration", "0.3", "--json"])
    doc = json.loads(capsys.readouterr().out)
    assert code == 0
    peak = doc["engineering"]["drag_force_peak"]
    for g in GEARS:
        assert doc["load_combinations"][g]["spin-up"]["drag_N"] == peak[g]
        assert doc["load_combinations"][g]["spring-back"]["drag_N"] == -doc["engineering"]["spring_back_peak"][g]


def test_simulate_json_without_forward_speed_has_no_load_combinations(capsys):
    code = main(["simulate", "--model", "physical", "--duration", "0.2", "--json"])
    assert code == 0
    assert "load_combinations" not in json.loads(capsys.readouterr().out)


def test_simulate_out_flies_the_combinations_on_the_measure_grid(tmp_path):
    """``--out`` records at 100 Hz: its metrics.json's combinations still hold the engineering measures' extremes."""
    out = tmp_path / "run"
    code = main(["simulate", "--model", "physical", "--forward-speed", "70", "--duration", "0.3", "--out", str(out)])
    assert code == 0
    doc = json.loads((out / "metrics.json").read_text())
    for g in GEARS:
        assert doc["load_combinations"][g]["spin-up"]["drag_N"] == doc["engineering"]["drag_force_peak"][g]
