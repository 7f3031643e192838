"""The payload's lowest point against the ground (issue 14): at validation the planned
payload (rope end - rigging drop - the body below its centre, ``check_payload_ground``)
and the site's obstacles with the lowered payload point; at run time the bodies' lowest
box corners against ``ground_z`` (``PayloadLimitChecker``, status ``payload-on-ground``)."""

import numpy as np
import pytest

from cranedyn.scenario.builtin import builtin_toml
from cranedyn.scenario.errors import ScenarioError
from cranedyn.scenario.payload import payload_spec
from cranedyn.scenario.toml_io import load_scenario_text
from cranedyn.system.limits import PlausibilityLimits
from cranedyn.system.payload import PayloadSpec, RigidBody, Sling, lowest_depth, rigging_drop

from . import rig

# pick-and-place's 3 t load as a 2 m x 1 m x 1 m box on two slings over 0.5 m: 3 m
# vertical, so the rigging drops the centre 3.5 m below the rope's end (0.5 m + 3 m) and
# the box reaches 0.5 m lower
PAYLOAD = """
[payload]
mass = 3000.0
box = [2.0, 1.0, 1.0]
[[payload.slings]]
attach = [-0.5, 0.0, 0.5]
length = {L}
[[payload.slings]]
attach = [0.5, 0.0, 0.5]
length = {L}
"""


def pick_and_place(sling_length: float, site: bool = True) -> str:
    t = builtin_toml("pick-and-place").replace("payload_mass = 3000.0 ", "payload_mass = 0.0 ", 1)
    assert "payload_mass = 0.0 " in t and "\n[site]" in t
    head, tail = t.split("\n[site]", 1)
    return head + PAYLOAD.format(L=sling_length) + ("\n[site]" + tail if site else "")


def test_lowest_depth_is_the_rigging_drop_plus_the_half_box_height():
    spec3 = payload_spec(load_scenario_text(pick_and_place(np.hypot(0.5, 0.3), site=False)))
    assert spec3 is not None
    assert rigging_drop(spec3) == pytest.approx(0.3 + 0.5, abs=1e-12)
    assert lowest_depth(spec3) == pytest.approx(0.3 + 0.5 + 0.5, abs=1e-12)
    # a body given by its inertia: the equimomental box of the same inertia is the box
    box = RigidBody.box(3000.0, (2.0, 1.0, 1.0))
    np.testing.assert_allclose(np.sort(np.abs(box.corners), axis=0)[0], [1.0, 0.5, 0.5])


def test_pick_and_place_with_long_rigging_is_refused_naming_the_path():
    # picked 2 m above the ground with 3.5 m of rigging and a 1 m high box: the centre
    # at -1.5 m, the box's bottom at -2 m. Before issue 14's fix this was accepted (the
    # check saw the rope's end only, at 2 m); now refused, naming the key and the range
    L = float(np.hypot(0.5, 3.0))
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(pick_and_place(L, site=False))
    msg = str(err.value)
    assert "motion.path3d: the payload goes below the ground: its lowest point z = -2 m" in msg
    assert "rigging drop 3.5 m" in msg and "allowed: rope length <= track height - 4 m" in msg


def test_site_obstacles_see_the_lowered_payload_point():
    # slings of 0.5 m drop + 0.3 m: the ground is clear (lowest point 2 - 1.3 = 0.7 m),
    # but pick-and-place's path clears its 20 m building by 2 m at 22 m: the payload's
    # centre 0.8 m lower (21.2 m) comes within 1.2 m < payload_radius + clearance = 1.5 m
    load_scenario_text(pick_and_place(np.hypot(0.5, 0.3), site=False))  # accepted
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(pick_and_place(np.hypot(0.5, 0.3)))
    msg = str(err.value)
    assert "site.obstacles[0] ('building'): the planned payload comes within" in msg
    assert "payload_radius 0.5 m + site.clearance 1 m" in msg
    assert "below the ground" not in msg


BODY = RigidBody.box(2000.0, (2.0, 0.6, 0.6))
SLINGS = (Sling((-0.9, 0.0, 0.3), 2.0, 5e7), Sling((0.9, 0.0, 0.3), 2.0, 5e7))


def test_a_run_whose_payload_touches_the_ground_stops_with_the_limits_message():
    # the rig's rope end hangs 5 m below the 30 m track (z = 25 m); the payload pitches
    # (0.3 rad/s about its long axis' normal), so a box corner dips below its rest
    # height. The ground is put 2 mm below the rest lowest point: the rope's end stays
    # ~ 3 m above it, so only the bodies' check can stop the run, at t > 0
    spec = PayloadSpec(BODY, SLINGS)
    sys_ = rig.system(5.0, 1000.0, spec)
    st = sys_.static_start()
    z_rest = float(sys_.lowest_heights(st.q)[0])
    # the lowest corner at rest: centre - 0.3 m (upright box), to the rigidity bars'
    # static give under the slings (the penalty's scale g / (2 pi f_r)^2 = 2.5e-5 m at
    # f_r = 100 Hz; measured 4e-5 m), so 1e-4 m
    centre_z = float(sys_.points(st.q, 0)[:, 2].mean())
    assert z_rest == pytest.approx(centre_z - 0.3, abs=1e-4)
    s0 = rig.swing_state(sys_, st, np.zeros(3), [np.array([0.0, 0.3, 0.0])])
    ground = z_rest - 2e-3
    e = rig.run_to_limit(sys_, s0, 3.0, 0.02, PlausibilityLimits(ground_z=ground))
    assert e.status == "payload-on-ground" and 0.0 < e.t < 3.0
    assert e.value < ground and e.limit == ground
    assert e.message.startswith("the payload is on the ground: its lowest point z = ")
    assert [r.status for r in e.reached] == ["payload-on-ground"]  # not the rope's end


def test_a_hook_block_below_the_ground_is_hook_on_ground_listed_first():
    # the ground put 5 cm above the hook block's lowest corner at rest: both bodies are
    # below it (the payload hangs lower still), so the static start's check lists both,
    # the block's as "hook-on-ground" (which precedes payload-on-ground in STATUSES)
    from cranedyn.system.payload import HookBlock

    hook = HookBlock(RigidBody.box(800.0, (1.0, 0.8, 0.6)))
    spec = PayloadSpec(BODY, SLINGS, hook)
    sys_ = rig.system(5.0, 0.0, spec)  # the block carries its own mass
    st = sys_.static_start()
    z_block, z_payload = (float(z) for z in sys_.lowest_heights(st.q))
    assert z_payload < z_block  # the payload hangs below the block
    ground = z_block + 0.05
    e = rig.run_to_limit(sys_, st, 0.1, 0.02, PlausibilityLimits(ground_z=ground))
    assert [r.status for r in e.reached] == ["hook-on-ground", "payload-on-ground"]
    assert e.status == "hook-on-ground" and e.t == 0.0
    assert e.value == pytest.approx(z_block, abs=1e-9)
    assert e.message.startswith("the hook block is on the ground: its lowest point z = ")
