"""Output folders: made (or found) before any work starts, so no run is lost for want of one."""

from __future__ import annotations

import pathlib


def make_output_folder(path, option: str = "--out") -> pathlib.Path:
    """Create ``path`` (and its parents) if needed; ValueError naming ``option`` if it cannot be."""
    out = pathlib.Path(path)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise ValueError(f"{option} = {str(path)!r}: cannot make the output folder ({err.strerror}); "
                         f"allowed: a folder that is or can be created") from None
    return out
