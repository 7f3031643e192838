"""Campaign errors: one :class:`CampaignError` listing every problem, each naming its key."""

from __future__ import annotations

from ..scenario.errors import ScenarioError

__all__ = ["CampaignError"]

_MAX_SHOWN = 40


class CampaignError(ScenarioError):
    """An invalid campaign file; ``errors`` is the list of messages (one per problem),
    each naming the key (``design.samples``, ``factors[2].range``), the value found
    and what is allowed."""

    def __init__(self, errors: list[str] | str, source: str | None = None):
        super().__init__(errors, source)
        shown = self.errors[:_MAX_SHOWN]
        if len(self.errors) > len(shown):
            shown = shown + [f"... and {len(self.errors) - len(shown)} more problems"]
        head = f"invalid campaign{f' {source}' if source else ''}"
        self.args = (head + ":\n  - " + "\n  - ".join(shown),)
