"""The Dask worker plugin of a campaign: its set-up once per worker process.

A module of its own because it imports ``distributed`` (only a Dask run needs it), and
a plugin must be importable by name on every worker.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from distributed import WorkerPlugin

from .case import worker_setup

__all__ = ["CampaignPlugin"]


class CampaignPlugin(WorkerPlugin):
    """Runs :func:`.case.worker_setup` (structure memo on, kernels loaded by one short
    stretch of each kind of case) once on every worker, including those joining later."""

    name = "cranedyn-campaign"

    def __init__(self, warm: Sequence[Mapping[str, Any]] = ()):
        self.warm = [dict(w) for w in warm]

    def setup(self, worker: Any) -> None:
        worker_setup(self.warm)
