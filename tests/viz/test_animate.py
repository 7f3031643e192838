"""The animation draws, in every frame, that frame's rope, trolley marker and hook.

Regression (issue 11): ``animate`` used to pick its artists with ``ax.lines[-3:]``
after the ideal path and the trace had been added, so the t = 0 rope stayed frozen and
the moving rope was drawn with the trolley's triangle markers. The check inspects the
Line2D data of each frame (what the writer grabs), not pixels.
"""

import matplotlib.figure
import numpy as np
import pytest

from cranedyn.viz import animate as A
from cranedyn.viz import load_results


def _frames(monkeypatch, folder, tmp_path, max_frames=4):
    """Run animate() with the PNG-frame path and record every line of the axes at each
    saved frame: (x, y, marker, linestyle) per line."""
    seen = []

    def record(fig, fname, **kw):  # stands in for savefig: capture, draw nothing
        seen.append(
            [
                (
                    np.asarray(ln.get_xdata(), float),
                    np.asarray(ln.get_ydata(), float),
                    ln.get_marker(),
                    ln.get_linestyle(),
                )
                for ln in fig.axes[0].lines
            ]
        )

    monkeypatch.setattr(A, "have_pillow", lambda: False)
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", record)
    r = load_results(folder)
    A.animate(r, tmp_path, max_frames=max_frames)
    return r, A.frame_indices(r, max_frames), seen


def _has(lines, x, y, marker, solid):
    for lx, ly, m, ls in lines:
        if (
            lx.shape == np.shape(x)
            and np.array_equal(lx, x)
            and np.array_equal(ly, y)
            and m == marker
            and ((ls == "-") if solid else (ls in ("None", "", " ", "none")))
        ):
            return True
    return False


@pytest.mark.parametrize("which", ["flex_dir", "rigid_dir"])
def test_each_frame_draws_its_rope_trolley_and_hook(which, request, monkeypatch, tmp_path):
    r, idx, seen = _frames(monkeypatch, request.getfixturevalue(which), tmp_path)
    assert len(seen) == len(idx) >= 2
    first, last = idx[0], idx[-1]
    # the rope must have moved between the first and the last frame, or the check is empty
    assert not np.allclose(r.rope(first), r.rope(last))
    for k in (0, len(idx) - 1):
        i, lines = idx[k], seen[k]
        rope = r.rope(i)
        assert _has(lines, rope[:, 0], rope[:, 2], "None", solid=True), (
            f"frame {k}: rope of t = {r.time[i]}"
        )
        assert _has(lines, rope[[0], 0], rope[[0], 2], "v", solid=False), (
            f"frame {k}: trolley marker"
        )
        assert _has(lines, rope[[-1], 0], rope[[-1], 2], "s", solid=False), (
            f"frame {k}: hook marker"
        )
        # no triangle marker drawn on the rope's interior nodes
        assert all(len(lx) <= 1 for lx, _, m, _ in lines if m == "v")
    # and the first frame's rope is no longer on the axes in the last frame
    r0 = r.rope(first)
    assert not _has(seen[-1], r0[:, 0], r0[:, 2], "None", solid=True)
