"""Campaign files: refused before anything runs, the field named; the design's samples
and seeds (a Latin hypercube is stratified, seeds do not depend on the case order,
a paired design shares samples and noise)."""

import math

import numpy as np
import pytest

from cranedyn.campaign import Campaign, CampaignError
from cranedyn.campaign.design import apply_key, derive_seed
from cranedyn.cli import main

from ._files import QUICK

# each: (a change to the QUICK file, text the error must contain: the field and what
# is allowed)
BAD = [
    (("[design]\n", "[design]\nsize = 3\n"), ["design.size", "unknown key", "samples"]),
    (('type = "lhs"', 'type = "sobol"'), ["design.type", "'grid'"]),
    (("samples = 2", "samples = 0"), ["design.samples", "1 .."]),
    (("samples = 2", 'samples = "2"'), ["design.samples"]),
    (("samples = 2\n", ""), ["design.samples", "missing"]),
    (("range = [0.0, 4000.0]", "range = [4000.0, 0.0]"), ["hook.payload_mass", "low < high"]),
    (
        ('key = "hook.payload_mass"', 'key = "hook.payload_mas"'),
        ["factors[0]", "hook.payload_mas", "unknown key"],
    ),
    (
        ("range = [0.0, 4000.0]", "range = [-10.0, 4000.0]"),
        ["factors[0]", "hook.payload_mass", "-10"],
    ),
    (("range = [0.0, 4000.0]", "range = [0.0, 90000.0]"), ["factors[0]", "load chart"]),
    (
        ('key = "sensors.sway_angle.noise"', 'key = "sensors.sway.noise"'),
        ["factors[1]", "sway_angle"],
    ),
    (("range = [0.0, 0.002]", "range = [-1.0, 0.002]"), ["factors[1]", ">= 0"]),
    (
        ('"open-loop", {', '"open-loop", "h-inf", {'),
        ["run.controllers", "unknown controller", "lqr"],
    ),
    (("zeta = 0.3", "zeta_ = 0.3"), []),  # checked at plan time: the parameter is named
    (("plants = [", 'plants = ["stiff", '), ["run.plants", "'flexible'"]),
    (("t_end = 3.0", "t_end = -1.0"), ["run.t_end", "0 < t_end"]),
    (("[sensors]\n", "[sensors]\nstrain = {}\n"), ["sensors", "strain", "tip_deflection"]),
    (
        ('set = { "structure.model" = "rigid"', 'set = { "structure.modell" = "rigid"'),
        ["base.set", "structure.modell"],
    ),
    (
        ('scenario = "paper-straight"', 'scenario = "paper-straigth"'),
        ["base.scenario", "not a built-in"],
    ),
    (("seed = 5", "seed = -5"), ["campaign.seed", "0 .."]),
]


@pytest.mark.parametrize(("change", "needles"), BAD, ids=[b[0][1][:30] for b in BAD])
def test_bad_campaign_files_are_refused_naming_the_field(change, needles, tmp_path):
    old, new = change
    assert old in QUICK
    text = QUICK.replace(old, new, 1)
    with pytest.raises(CampaignError) as err:
        Campaign.from_text(text)
    msg = str(err.value)
    if not needles:  # the controller parameter case
        needles = ["zeta_", "allowed", "zeta"]
    for n in needles:
        assert n in msg, (n, msg)
    # the command line: exit status 2, the field named, nothing written
    f = tmp_path / "c.toml"
    f.write_text(text)
    out = tmp_path / "out"
    assert main(["campaign", str(f), "--out", str(out), "--serial", "--quiet"]) == 2
    assert not out.exists()


def test_a_controller_parameter_factor_is_checked_against_the_constructor():
    text = QUICK + '\n[[factors]]\nkey = "controller.pd-soft.gain"\nrange = [0.1, 0.9]\n'
    with pytest.raises(CampaignError, match=r"factors\[2\].*no parameter 'gain'.*zeta"):
        Campaign.from_text(text)
    ok = QUICK + '\n[[factors]]\nkey = "controller.pd-soft.zeta"\nrange = [0.1, 0.9]\n'
    c = Campaign.from_text(ok)
    pd_cases = [k for k in c.cases if k.controller == "pd-soft"]
    assert all(
        k.controller_params["zeta"] == k.factors["controller.pd-soft.zeta"] for k in pd_cases
    )


def test_latin_hypercube_is_stratified_and_seeded():
    n = 16
    text = QUICK.replace("samples = 2", f"samples = {n}")
    c1, c2 = Campaign.from_text(text), Campaign.from_text(text)
    first = [k for k in c1.cases if k.controller == "open-loop" and k.plant == "rigid"]
    x = np.array([k.factors["hook.payload_mass"] for k in first]) / 4000.0
    # one sample in each of the n strata [i/n, (i+1)/n): the defining property of LHS
    assert sorted(np.floor(x * n).astype(int)) == list(range(n))
    assert [k.key for k in c1.cases] == [k.key for k in c2.cases]  # same seed, same cases
    c3 = Campaign.from_text(text.replace("seed = 5", "seed = 6"))
    assert [k.factors for k in c3.cases] != [k.factors for k in c1.cases]


def test_paired_design_shares_samples_and_noise_unpaired_does_not():
    c = Campaign.from_text(QUICK)
    by_sample = {}
    for k in c.cases:
        by_sample.setdefault(k.sample, []).append(k)
    for ks in by_sample.values():
        assert len(ks) == 4  # 2 controllers x 2 plants
        assert all(k.factors == ks[0].factors and k.seeds == ks[0].seeds for k in ks)
    u = Campaign.from_text(QUICK.replace("samples = 2", "samples = 2\npaired = false"))
    s0 = [k for k in u.cases if k.sample == 0]
    ol = next(k for k in s0 if k.controller == "open-loop")
    pd_ = next(k for k in s0 if k.controller == "pd-soft")
    assert ol.factors != pd_.factors and ol.seeds != pd_.seeds


def test_seeds_depend_only_on_the_place_in_the_design():
    a = derive_seed(5, 1, 0, 3, 0)
    assert a == derive_seed(5, 1, 0, 3, 0)  # a pure function
    assert len({derive_seed(5, 1, 0, i, 0) for i in range(1000)}) == 1000
    assert 0 <= a < 2**63


def test_a_wind_seed_slots_into_a_scenario_key():
    # [seeds] wind names the scenario key that receives each case's wind seed (stream 2):
    # every case's scenario carries its own seed, paired cases (same sample, other
    # controller or plant) the same one, and a key the scenario schema refuses is named
    text = QUICK + '\n[seeds]\nwind = "wind.seed"\n'
    cases = Campaign.from_text(text).cases
    assert cases and all(c.scenario is not None for c in cases)
    by_sample: dict = {}
    for c in cases:
        assert c.scenario["wind"]["seed"] == c.seeds["wind"]
        by_sample.setdefault(tuple(sorted(c.factors.items())), set()).add(c.seeds["wind"])
    assert all(len(v) == 1 for v in by_sample.values())  # paired: one seed per sample
    assert len({next(iter(v)) for v in by_sample.values()}) == len(by_sample)
    bad = QUICK + '\n[seeds]\nwind = "wind.no_such_key"\n'
    with pytest.raises(CampaignError, match=r"seeds.wind \(wind.no_such_key\)"):
        Campaign.from_text(bad)


def test_apply_key_sets_list_elements_and_names_a_missing_one():
    d = {"motion": {"path": {"start": [14.0, -60.0]}}}
    apply_key(d, "motion.path.start[1]", -50.0)
    assert d["motion"]["path"]["start"] == [14.0, -50.0]
    with pytest.raises(ValueError, match=r"motion.path.start\[5\]"):
        apply_key(d, "motion.path.start[5]", 1.0)
    with pytest.raises(ValueError, match="not a dotted key"):
        apply_key(d, "motion..x", 1.0)


def test_grid_size_and_levels():
    text = (
        QUICK.replace('type = "lhs"\nsamples = 2', 'type = "grid"')
        .replace("range = [0.0, 4000.0]", "range = [0.0, 4000.0]\nlevels = 3")
        .replace("range = [0.0, 0.002]", "values = [0.0, 0.001]")
    )
    c = Campaign.from_text(text)
    assert c.spec.n_samples == 6 and len(c.cases) == 24
    masses = sorted({k.factors["hook.payload_mass"] for k in c.cases})
    assert masses == [0.0, 2000.0, 4000.0]
    assert math.isclose(c.cases[-1].factors["sway_noise"], 0.001)


def test_cli_show_and_check(tmp_path, capsys):
    assert main(["campaign", "show", "baselines"]) == 0
    text = capsys.readouterr().out
    assert 'name = "baselines"' in text
    f = tmp_path / "b.toml"
    f.write_text(text)
    assert main(["campaign", "check", str(f)]) == 0
    out = capsys.readouterr().out
    # the example: 4 controllers x 25 paired samples x rigid and flexible
    assert "200 cases (25 samples x 1 replicates x 8 controller/plant arms, lhs)" in out
    assert main(["campaign", "show", "nope"]) == 2
    assert main(["campaign", "baselines-quick"]) == 2  # --out missing
    assert "--out DIR: missing" in capsys.readouterr().err
