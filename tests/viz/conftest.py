import pytest

from cranedyn.runner import run_scenario
from cranedyn.scenario import builtin_scenario, load_scenario, scenario_to_toml

T_STOP = 3.0  # s: a short run, 61 outputs; the trolley starts at 1 s


@pytest.fixture(scope="session")
def flex_dir(tmp_path_factory):
    """A short paper-straight run (flexible T8063 structure) in a tmp folder."""
    out = tmp_path_factory.mktemp("flex")
    outcome = run_scenario(builtin_scenario("paper-straight"), out, t_stop=T_STOP)
    assert outcome.status == "completed"
    return out


@pytest.fixture(scope="session")
def rigid_dir(tmp_path_factory):
    """The same case on the rigid track (no structure)."""
    base = tmp_path_factory.mktemp("rigid_src")
    text = scenario_to_toml(builtin_scenario("paper-straight"), inline_tables=True)
    assert 'model = "T8063"' in text
    path = base / "rigid.toml"
    path.write_text(text.replace('model = "T8063"', 'model = "rigid"', 1))
    out = tmp_path_factory.mktemp("rigid")
    outcome = run_scenario(load_scenario(path), out, t_stop=T_STOP)
    assert outcome.status == "completed"
    return out
