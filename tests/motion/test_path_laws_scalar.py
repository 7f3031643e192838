"""The built-in path scenarios' drive laws at one time (``law(t)``: the path's ``at``, the
track height's one-point form, the memos by t and by x) return exactly the numbers of the
array form written out from the path's ``sample`` and the structure's track Jacobian and
tangent (the form before the scalar path), on many times: before, during and after the
move, and at every breakpoint of the profile (where the phase changes)."""

import numpy as np
import pytest

from cranedyn.scenario import builtin_scenario
from cranedyn.scenario.build import build, self_weight_track
from cranedyn.system.track import RigidTrack


def _z_track_arrays(structure, x):
    """The self-weight track height at each x as it was formed before: track_jacobian and
    track_tangent, each with its own look-up."""
    eta_g = np.asarray(structure.eta_gravity, float)
    out = np.empty((len(x), 3))
    for i, xv in enumerate(x):
        X, J, dJ = structure.track_jacobian(float(xv))
        dX = structure.track_tangent(float(xv))
        out[i] = (float(X[2] + J[2] @ eta_g), float(dX[2] + dJ[2] @ eta_g), 0.0)
    return out


def _times(law):
    bp = np.asarray(law.breakpoints, float)
    ts = np.concatenate(
        [
            np.linspace(law.t_start - 3.0, law.t_end + 3.0, 401),
            bp,
            np.nextafter(bp, -np.inf),
            np.nextafter(bp, np.inf),
            bp,  # again, after other times: the memos give the same numbers
        ]
    )
    return ts


@pytest.fixture(scope="module", params=["paper-straight", "paper-curve"])
def setup(request):
    return build(builtin_scenario(request.param))


def test_path_laws_at_one_time_equal_the_array_form(setup):
    trolley, rope = setup.parts.trolley_law, setup.parts.rope_length
    ts = _times(rope)
    assert len(rope.breakpoints) > 2  # the profile's phase boundaries are among the times
    p, pd, pdd = setup.path.sample(ts)
    x, xd, xdd = p[:, 0], pd[:, 0], pdd[:, 0]
    z = _z_track_arrays(setup.parts.structure, x)
    ref_rope = (
        z[:, 0] - p[:, 1],
        z[:, 1] * xd - pd[:, 1],
        z[:, 2] * xd**2 + z[:, 1] * xdd - pdd[:, 1],
    )
    for law, ref in ((trolley, (x, xd, xdd)), (rope, ref_rope)):
        # alternate the two laws at each time, as the step operator asks
        one = np.array([law(float(t)) for t in ts])
        assert all(type(v) is float for v in law(float(ts[7])))
        for k in range(3):
            assert np.array_equal(one[:, k], ref[k])
        arr = law.sample(ts)
        for k in range(3):
            assert np.array_equal(arr[k], ref[k])


def test_self_weight_track_equals_the_two_lookups(setup):
    structure = setup.parts.structure
    zt = self_weight_track(structure)
    xs = np.linspace(structure.model.track.x[0], structure.model.track.x[-1], 257)
    xs = np.concatenate([xs, xs[::-1], np.asarray(structure.model.track.x, float)])
    got = np.array([zt(float(v)) for v in xs])
    assert np.array_equal(got, _z_track_arrays(structure, xs))


def test_self_weight_track_rigid():
    rigid = RigidTrack(61.25)
    zt = self_weight_track(rigid)
    xs = np.linspace(rigid.x_min, rigid.x_max, 33)
    assert np.array_equal(np.array([zt(float(v)) for v in xs]), _z_track_arrays(rigid, xs))


@pytest.mark.parametrize(
    "points",
    [
        [(14.0, 10.0), (25.0, 30.0), (36.0, 5.0), (45.0, 20.0)],  # cubic: u**3 by np.power
        [(45.0, 20.0), (40.0, 2.0), (30.0, 33.0), (20.0, 8.0), (14.0, 10.0)],  # quartic, x falls
    ],
)
def test_curve_path_at_equals_sample(points):
    from cranedyn.motion.paths import CurvePath

    path = CurvePath(points, v_max=1.0, a_max=0.5, j_max=0.7)
    bp = np.asarray(path.breakpoints, float)
    ts = np.concatenate(
        [
            np.linspace(path.t_start - 2.0, path.t_end + 2.0, 503),
            bp,
            np.nextafter(bp, -np.inf),
            np.nextafter(bp, np.inf),
        ]
    )
    # against ``sample`` at each time alone (what ``Path.at`` evaluated before): on many
    # times at once the inversion iterates until every time has converged, so a time may
    # take an extra Newton update there
    for t in ts:
        p, pd, pdd = (a[0] for a in path.sample(np.array([t])))
        (x, z), (xd, zd), (xdd, zdd) = path.at(float(t))
        assert (x, z, xd, zd, xdd, zdd) == (p[0], p[1], pd[0], pd[1], pdd[0], pdd[1])
