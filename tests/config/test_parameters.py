"""The parameter table: each declared parameter is checked by the schema, packed for the kernel, listed by
``config paths`` and documented in docs/configuration.md, all from its one declaration."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from activegear.config import load_aircraft, load_design, load_scenario
from activegear.config.parameters import GEAR, kernel_columns, parameter, parameters
from activegear.config.paths import Configuration, get_value, numeric_fields, with_value
from activegear.errors import ConfigError
from activegear.model import TouchdownModel
from activegear.sim import _columns as col
from activegear.sim._pack import pack

DOC = Path(__file__).resolve().parents[2] / "docs" / "configuration.md"
PARAMETERS = parameters()
IDS = [p.path for p in PARAMETERS]


@pytest.fixture(scope="module")
def config():
    # every table given: an oleo-pneumatic active design, an aircraft with limits, the physical model at a forward
    # speed (its wheels roll); the nose
    # (each parameter's first path) without its metering pin, which replaces orifice_area in compression
    scenario = dataclasses.replace(load_scenario("three-point"), model="physical", duration=1.0, forward_speed=60.0)
    design = load_design("oleo-ba2")
    design = dataclasses.replace(design, nose=dataclasses.replace(
        design.nose, oleo=dataclasses.replace(design.nose.oleo, metering_pin=None)))
    return Configuration(load_aircraft("a320-oleo"), (design,), (scenario,))


def _one_path(p) -> str:
    """A concrete path of ``p``: its nose gear's where it has one."""
    return p.paths()[0]


def _packed(config):
    model = TouchdownModel.build(config.aircraft, config.scenarios[0], config.designs[0])
    params, y0, _, _ = pack(model, sample_dt=1e-3, max_substeps=64)
    return params[0], y0[0]


def _changed(config, p):
    """``config`` with ``p`` (at its first path) set to another accepted value, and that value."""
    path = _one_path(p)
    if p.keys[0] in config.aircraft.derived:  # given by its tyres table: change it on an aircraft without one
        config = dataclasses.replace(config, aircraft=dataclasses.replace(config.aircraft, tyres=None))
    old = get_value(config, path)
    candidates = [old * 1.01, old * 0.99] if math.isfinite(old) and old != 0 else []
    candidates += [0.1, 0.5, 0.9, 1.0, 2.0, 3.0, 1e3, 1e5]  # whole numbers too (a tyre count)
    for value in candidates:
        if not p.accepted.contains(value):
            continue
        try:
            return with_value(config, path, value), value
        except ConfigError:
            continue
    raise AssertionError(f"{path}: no other accepted value found")


def test_every_parameter_says_where_it_goes():
    for p in PARAMETERS:
        assert (p.column is not None) + bool(p.feeds) + (p.use is not None) == 1, p.path
        assert p.use in (None, "certify", "grid", "response"), p.path


def test_the_kernel_columns_are_the_tables():
    names = [p.column for p in kernel_columns()]
    assert list(col.PARAMETER_COLUMNS) == names and len(set(names)) == len(names)
    # the blocks are apart and inside the row
    spans = sorted((col.kernel_column(p.column), p.width) for p in kernel_columns())
    assert all(a + w <= b for (a, w), (b, _) in zip(spans, spans[1:]))
    assert spans[-1][0] + spans[-1][1] <= col.N_PARAM


@pytest.mark.parametrize("p", PARAMETERS, ids=IDS)
def test_each_parameter_is_checked_by_the_schema(config, p):
    r = p.accepted
    bad = r.low - 1.0 - abs(r.low) if math.isfinite(r.low) else math.nan
    path = _one_path(p)
    with pytest.raises(ConfigError) as exc:
        with_value(config, path, bad)
    label = path.replace("design.", f"design[{config.designs[0].name}].").replace(
        "scenario.", f"scenario[{config.scenarios[0].name}].")
    if p.per_gear and p.keys[0] != GEAR:
        label = label.rsplit(".", 1)[0] + ".nose"
    assert label in str(exc.value)


@pytest.mark.parametrize("p", [p for p in PARAMETERS if p.use is None], ids=[p.path for p in PARAMETERS
                                                                               if p.use is None])
def test_each_parameter_is_packed(config, p):
    before, y_before = _packed(config)
    changed, value = _changed(config, p)
    after, y_after = _packed(changed)
    if p.column is not None:  # copied as it is: the value is in its column (the nose gear's)
        assert after[col.kernel_column(p.column)] == value
        assert before[col.kernel_column(p.column)] != value
    else:  # a quantity the model derives from it changes
        assert not (np.array_equal(before, after) and np.array_equal(y_before, y_after)), p.path


def test_each_parameter_is_listed_by_config_paths(config):
    listed = {f.path: f for f in numeric_fields(config)}
    for p in PARAMETERS:
        for path in p.paths():
            assert path in listed, path
            assert (listed[path].unit, listed[path].rule, listed[path].doc) == (p.unit, p.rule, p.doc)


def test_each_parameter_is_in_docs_configuration_md():
    text = DOC.read_text(encoding="utf-8")
    for p in PARAMETERS:
        if p.per_gear and p.keys[0] != GEAR:  # a per-gear table: its own section, one row per gear
            assert f"`[{'.'.join(p.keys)}]`" in text, p.path
        else:
            assert f"| `{p.name}` | {p.unit} |" in text, p.path


def test_a_path_finds_its_parameter():
    assert parameter("design.main.oleo.orifice_area").path == "design.<gear>.oleo.orifice_area"
    assert parameter("aircraft.tyre_stiffness.main").column == "tyre_stiffness"
    assert parameter("scenario.lift_end").accepted.interval == "[0, 1]"
    with pytest.raises(KeyError):
        parameter("design.nose.oleo.no_such_field")
