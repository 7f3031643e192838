import pytest

from cranedyn.runner import run_scenario
from cranedyn.scenario import builtin_scenario, load_scenario, scenario_to_toml

from .._shared import shared_folder

T_STOP = 3.0  # s: a short run, 61 outputs; the trolley starts at 1 s


def _run_flex(out):
    outcome = run_scenario(builtin_scenario("paper-straight"), out, t_stop=T_STOP)
    assert outcome.status == "completed"


def _run_rigid(out):
    text = scenario_to_toml(builtin_scenario("paper-straight"), inline_tables=True)
    assert 'model = "T8063"' in text
    path = out.parent / f"{out.name}-rigid.toml"
    path.write_text(text.replace('model = "T8063"', 'model = "rigid"', 1))
    outcome = run_scenario(load_scenario(path), out, t_stop=T_STOP)
    assert outcome.status == "completed"


@pytest.fixture(scope="session")
def flex_dir(tmp_path_factory):
    """A short paper-straight run (flexible T8063 structure) in a tmp folder: run once
    per test run (tests/_shared.py), each process gets its own copy to write into."""
    return shared_folder("viz-flex-dir", _run_flex, tmp_path_factory.mktemp("flex") / "run")


@pytest.fixture(scope="session")
def rigid_dir(tmp_path_factory):
    """The same case on the rigid track (no structure)."""
    return shared_folder("viz-rigid-dir", _run_rigid, tmp_path_factory.mktemp("rigid") / "run")
