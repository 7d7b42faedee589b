import time

import numpy as np
import pytest

from activegear.config import load_aircraft, load_design, load_scenario
from tests.helpers import SMOKE_STUDY


def pytest_collection_modifyitems(config, items):
    """The long tests first, so that no worker starts one at the end: the smoke study's group, then those
    marked slow. Whole files move, each long test first in its file, so that module fixtures are made once."""
    def rank(item):
        if any(m.args == (SMOKE_STUDY,) for m in item.iter_markers("xdist_group")):
            return 0
        return 1 if item.get_closest_marker("slow") else 2

    files, start = {}, {}
    for i, item in enumerate(items):
        files[item.path] = min(files.get(item.path, 2), rank(item))
        start.setdefault(item.path, i)
    items.sort(key=lambda item: (files[item.path], start[item.path], rank(item)))  # stable: else collection order


@pytest.fixture(scope="session")
def a320():
    return load_aircraft("a320")


@pytest.fixture(scope="session")
def three_point():
    return load_scenario("three-point")


@pytest.fixture(scope="session")
def presets_designs():
    return [load_design(n) for n in ("passive", "zn", "ba1", "ba2")]


@pytest.fixture(scope="session")
def oleo_design_sizing():
    """``size_oleo_design`` of both gears of the a320-oleo aircraft from the oleo preset (about a minute), once per
    session (its tests carry ``pytest.mark.xdist_group(OLEO_SIZING)``)."""
    from activegear.certify.design_sizing import size_oleo_design

    return size_oleo_design(load_aircraft("a320-oleo"), load_design("oleo"))


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


@pytest.fixture(scope="session")
def smoke_study_run(tmp_path_factory):
    """``(result, seconds)``: ``activegear reproduce`` at :meth:`StudySettings.smoke` with seed 0, its report
    written, run once per session (its tests carry ``pytest.mark.xdist_group(SMOKE_STUDY)``), and how long it
    took with the kernel compiled.

    Read-only: a test that writes into the study copies ``result.out_dir`` to its ``tmp_path`` first.
    """
    from activegear.pipeline.reproduction import StudySettings
    from activegear.pipeline.run import run_reproduction
    from activegear.report.reproduce import write_reproduction
    from activegear.sim import simulate

    out = tmp_path_factory.mktemp("report")
    # the kernel compiled (or loaded) first: the time is the study's, as a run with a warm cache takes
    simulate(load_aircraft("a320"), load_scenario("three-point"), [load_design("passive"), load_design("ba2")],
             record=False)
    t0 = time.perf_counter()
    result = run_reproduction(out, settings=StudySettings.smoke(), seed=0)
    assert [p.name for p in out.iterdir()] == [".state"]  # the study writes its checkpoints, the report the rest
    result = write_reproduction(result)
    return result, time.perf_counter() - t0


@pytest.fixture(scope="session")
def smoke_study(smoke_study_run):
    """The written smoke study of :func:`smoke_study_run` (a ``ReproductionResult``)."""
    return smoke_study_run[0]
