"""Animation of the crane and rope in the x-z plane: a GIF (matplotlib PillowWriter),
or, without pillow, a numbered PNG frame sequence. A [payload] run's hook block and
payload are drawn as the x-z projection of their boxes' twelve edges, with the slings
(the bodies of the ParaView export, ``io.payload_vtk.BodyFrames``)."""

from __future__ import annotations

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.colors import Normalize

from ..io.payload_vtk import BodyFrames, body_frames
from ..io.results import Results
from .snapshots import _segments, auto_scale, draw_crane, draw_rope, set_rope


def have_pillow() -> bool:
    try:
        import PIL  # noqa: F401
    except ImportError:
        return False
    return True


# the twelve edges of a VTK hexahedron (0-1-2-3 one face, 4-5-6-7 the opposite one)
_HEX_EDGES = np.array(
    [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4], [0, 4], [1, 5], [2, 6], [3, 7]]
)


def body_segments(frames: BodyFrames, i: int) -> np.ndarray:
    """The bodies of output i as x-z segments (n, 2, 2) [m]: the twelve edges of each
    body's box (hook block first, then the payload), then each sling."""
    pts, cells, _ = frames.mesh(i)
    xz = pts[:, [0, 2]]
    hexes = dict(cells)["hexahedron"]
    lines = dict(cells).get("line", np.zeros((0, 2), int))  # none once every sling broke
    edges = [h[_HEX_EDGES] for h in hexes] + [lines]
    return xz[np.concatenate(edges)]


def frame_indices(r: Results, max_frames: int) -> list[int]:
    nt = len(r.time)
    stride = max(1, int(np.ceil(nt / max(1, max_frames))))
    idx = list(range(0, nt, stride))
    if idx[-1] != nt - 1:
        idx.append(nt - 1)
    return idx


def animate(
    r: Results, out: pathlib.Path, max_frames: int = 120, scale: float | None = None, dpi: int = 80
) -> list[pathlib.Path]:
    """Write out/animation.gif (or out/frames/frame_NNNN.png without pillow); returns the paths."""
    idx = frame_indices(r, max_frames)
    if r.structure is not None and scale is None:
        scale = auto_scale(r, idx[:: max(1, len(idx) // 10)])
    scale = 1.0 if scale is None else scale
    norm = None
    if r.structure is not None:
        umax = max(float(np.linalg.norm(r.node_displacements(i), axis=1).max()) for i in idx)
        norm = Normalize(0.0, umax if umax > 0 else 1.0)
    fig, ax = plt.subplots(figsize=(8.0, 6.0), constrained_layout=True)
    lc = draw_crane(ax, r, idx[0], scale, norm, trace=False, rope=False)
    ax.plot(r.series("ideal_x"), r.series("ideal_z"), color="0.5", ls="--", lw=0.8)
    (trace,) = ax.plot([], [], color="C3", lw=0.8)
    # hold the rope's own artists (not a slice of ax.lines, whose order depends on what
    # was drawn before) so that each frame moves the rope, the hook and the trolley
    rope_artists = draw_rope(ax, r.rope(idx[0]))
    bodies = body_frames(r)
    body_lines = None
    if bodies is not None:
        body_lines = LineCollection(list(body_segments(bodies, idx[0])), colors="C1", lw=1.0)
        ax.add_collection(body_lines)
    if lc is not None:
        fig.colorbar(lc, ax=ax, shrink=0.8).set_label(
            f"structure displacement |u| [m]\nfrom {r.reference_state}"
        )
        what = f"structure displacements x {scale:g}, rope true scale"
    else:
        what = "rigid track, rope true scale"
    title = ax.set_title("")
    t = r.time
    px, pz = r.series("payload_x"), r.series("payload_z")

    def update(i):
        if lc is not None:
            un = np.linalg.norm(r.node_displacements(i), axis=1)
            e = r.flexible.model.elements
            v = 0.5 * (un[e[:, 0]] + un[e[:, 1]])
            order = np.argsort(v)
            lc.set_segments(list(_segments(r, i, scale)[order]))
            lc.set_array(v[order])
        set_rope(rope_artists, r.rope(i))
        if body_lines is not None:
            assert bodies is not None
            body_lines.set_segments(list(body_segments(bodies, i)))
        trace.set_data(px[: i + 1], pz[: i + 1])
        title.set_text(f"{r.name}: t = {t[i]:.2f} s ({what})")

    dt = (t[idx[1]] - t[idx[0]]) if len(idx) > 1 else 0.1
    fps = float(min(20.0, max(1.0, 1.0 / dt)))
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    if have_pillow():
        from matplotlib.animation import PillowWriter

        gif = out / "animation.gif"
        writer = PillowWriter(fps=round(fps))
        with writer.saving(fig, str(gif), dpi):
            for i in idx:
                update(i)
                writer.grab_frame()
        paths.append(gif)
    else:
        frames = out / "frames"
        frames.mkdir(exist_ok=True)
        for k, i in enumerate(idx):
            update(i)
            p = frames / f"frame_{k:04d}.png"
            fig.savefig(p, dpi=dpi)
            paths.append(p)
    plt.close(fig)
    return paths
