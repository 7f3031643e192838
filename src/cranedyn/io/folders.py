"""Output folders: made (or found) and checked before any work starts, so no run is lost
for want of one, and cleared of an earlier run's outputs so a folder never mixes two runs."""

from __future__ import annotations

import contextlib
import os
import pathlib
import shutil

# the files a run writes (``io.results.write_results``) and the partial file of a
# run in progress; figures/ and paraview/ hold the plots and the ParaView series
RUN_FILES = (
    "results.nc",
    "results.nc.part",
    "timeseries.csv",
    "summary.json",
    "scenario.toml",
    ".cranedyn-reserve",
)
FIGURE_SUFFIXES = (".png", ".pdf", ".svg", ".gif", ".jpg")


def make_output_folder(path: str | os.PathLike[str], option: str = "--out") -> pathlib.Path:
    """Create ``path`` (and its parents) if needed; ValueError naming ``option`` if it cannot be."""
    out = pathlib.Path(path)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise ValueError(
            f"{option} = {str(path)!r}: cannot make the output folder ({err.strerror}); "
            f"allowed: a folder that is or can be created"
        ) from None
    return out


def check_writable(path: str | os.PathLike[str], option: str = "--out") -> None:
    """ValueError naming ``option`` unless a file can be created, written and removed in
    ``path`` (tried, not inferred from permission bits: root ignores those, read-only
    mounts and full quotas do not)."""
    probe = pathlib.Path(path) / f".cranedyn-write-test-{os.getpid()}"
    try:
        fd = os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        try:
            os.write(fd, b"cranedyn\n")
        finally:
            os.close(fd)
        probe.unlink()
    except OSError as err:
        with contextlib.suppress(OSError):
            probe.unlink()
        raise ValueError(
            f"{option} = {str(path)!r}: cannot write into the output folder "
            f"({err.strerror or err}); allowed: a writable folder"
        ) from None


def check_free_space(
    path: str | os.PathLike[str], need_bytes: float, option: str = "--out"
) -> None:
    """ValueError naming ``option`` if the file system of ``path`` has less than
    ``need_bytes`` [B] free (the caller's estimate of what the run will write)."""
    try:
        free = shutil.disk_usage(path).free
    except OSError:
        return  # no figure to check against: the writes will tell
    if free < need_bytes:
        raise ValueError(
            f"{option} = {str(path)!r}: not enough free space: {free / 2**20:.1f} MiB free, "
            f"the run needs about {need_bytes / 2**20:.1f} MiB; allowed: a folder on a "
            f"file system with room (or a shorter run / larger output.every)"
        )


def clear_run_outputs(path: str | os.PathLike[str]) -> list:
    """Remove an earlier run's outputs from ``path`` (only the files cranedyn writes:
    RUN_FILES, figures/*.png|pdf|svg|gif|jpg and figures/frames/, paraview/*.pvd|vtu);
    returns the paths removed. Other files are left alone."""
    out = pathlib.Path(path)
    removed = []

    def rm(p: pathlib.Path):
        try:
            p.unlink()
            removed.append(p)
        except FileNotFoundError:
            pass

    for name in RUN_FILES:
        rm(out / name)
    figs = out / "figures"
    for sub in (figs / "frames", figs):
        if sub.is_dir():
            for p in sub.iterdir():
                if p.is_file() and p.suffix.lower() in FIGURE_SUFFIXES:
                    rm(p)
    pv = out / "paraview"
    if pv.is_dir():
        for p in pv.iterdir():
            if p.is_file() and p.suffix.lower() in (".pvd", ".vtu"):
                rm(p)
    for d in (figs / "frames", figs, pv):
        with contextlib.suppress(OSError):
            d.rmdir()  # only if now empty
    return removed
