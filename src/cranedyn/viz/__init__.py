"""Figures and animations of crane results (``cranedyn plot``), Agg backend.

``plot_results(folder)`` reads a ``cranedyn run`` output folder and writes PNG figures
into ``folder/figures``; see docs/outputs.md for the list.
"""

from __future__ import annotations

import os
import pathlib

from ..io.results import Results, ResultsError, load_results

__all__ = [
    "FIGURES",
    "PAYLOAD_FIGURE_STEMS",
    "SLEW_FIGURE_STEMS",
    "TROLLEY_FIGURE_STEMS",
    "WINCH_FIGURE_STEMS",
    "Results",
    "ResultsError",
    "load_results",
    "plot_results",
]

# file stems of the figures, in the order written (structure ones skipped for a rigid track)
FIGURES = [
    "payload_path_xz",
    "payload_xz_time",
    "payload_height",
    "rope_length_elements",
    "rope_tension",
    "cab_dx",
    "jib_tip_dz",
    "von_mises_history",
    "energies",
    "snapshots",
    "von_mises_field",
]
STRUCTURE_FIGURES = {"cab_dx", "jib_tip_dz", "von_mises_history", "von_mises_field"}
# written as well for a winch-driven run (results with winch_drum_speed; viz/winch.py)
WINCH_FIGURE_STEMS = ["winch_drive"]
# written as well for a driven-trolley run (results with trolley_drive_speed; viz/trolley.py)
TROLLEY_FIGURE_STEMS = ["trolley_drive", "trolley_rope"]  # trolley_rope: transmission "rope"
# written as well for a slewing run (results with slew_angle; viz/slewing.py)
SLEW_FIGURE_STEMS = ["plan_view", "sway_components", "snapshots_3d"]
# written as well for a reeved run (results with fall_tension_1; viz/hoisting.py)
HOIST_FIGURE_STEMS = ["fall_tensions"]
# written as well for a [payload] run (results with sling tensions; viz/payload.py)
PAYLOAD_FIGURE_STEMS = ["payload_bodies"]


def plot_results(
    folder: str | os.PathLike[str],
    animate: bool = False,
    fmt: str = "png",
    dpi: int = 120,
    scale: float | None = None,
    snapshots: int = 6,
    max_frames: int = 120,
    notes: list | None = None,
) -> list[pathlib.Path]:
    """Write the figures of a results folder into folder/figures; returns the paths written.

    animate: also an animation (figures/animation.gif; PNG frames without pillow).
    scale: structure displacement scale of the crane pictures (default: automatic).
    notes: a list to which messages about skipped figures are appended.
    ResultsError if the folder is missing or unreadable, or a figure cannot be written."""
    # matplotlib (heavy, ~0.5 s) only when figures are drawn; the Agg backend is chosen
    # before pyplot is imported, here and by the figure modules, which import pyplot
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from . import figures as F
    from . import hoisting as H
    from . import payload as PL
    from . import slewing as SL
    from . import snapshots as S

    r = load_results(folder)
    notes = r.notes if notes is None else notes
    out = r.folder / "figures"
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:  # e.g. a file named "figures": say so, before any work
        raise ResultsError(
            f"cannot make the figures folder {str(out)!r} ({err.strerror or err}); "
            f"move what is there out of the way"
        ) from None
    if r.has_structure:
        r.structure  # noqa: B018 - rebuild now so that a bad scenario.toml fails early and clearly
    else:
        notes.append(
            "rigid-track run: no structure, so cab_dx, jib_tip_dz, von_mises_history "
            "and von_mises_field are skipped (snapshots show the track line)"
        )
    written = []

    def save(stem, fig):
        if fig is None:
            return
        p = out / f"{stem}.{fmt}"
        try:
            fig.savefig(p, dpi=dpi)
        except OSError as err:
            raise ResultsError(f"cannot write {str(p)!r} ({err.strerror or err})") from None
        finally:
            plt.close(fig)
        written.append(p)

    for stem, fn in F.SERIES_FIGURES.items():
        save(stem, fn(r))
    fig, used = S.snapshot_sheet(r, snapshots, scale)
    save("snapshots", fig)
    field_fig, _ = S.von_mises_field(
        r, scale if scale is not None else used if r.has_structure else None
    )
    save("von_mises_field", field_fig)
    from . import winch as W

    for stem, fn in W.WINCH_FIGURES.items():  # each None without a [winch] table
        save(stem, fn(r))
    from . import trolley as TD

    for stem, fn in TD.TROLLEY_FIGURES.items():  # each None without a [trolley_drive] table
        save(stem, fn(r))
    for stem, fn in SL.SLEW_FIGURES.items():  # each None for a planar run
        save(stem, fn(r))
    for stem, fn in H.HOIST_FIGURES.items():  # each None for a single-fall run
        save(stem, fn(r))
    for stem, fn in PL.PAYLOAD_FIGURES.items():  # each None without [payload]
        save(stem, fn(r))
    if animate:
        from .animate import animate as _animate
        from .animate import have_pillow

        if not have_pillow():
            notes.append(
                "pillow is not installed: the animation is written as PNG frames "
                "in figures/frames/ instead of a GIF"
            )
        try:
            written += _animate(r, out, max_frames=max_frames, scale=scale)
        except OSError as err:
            raise ResultsError(
                f"cannot write the animation in {str(out)!r} ({err.strerror or err})"
            ) from None
    return written
