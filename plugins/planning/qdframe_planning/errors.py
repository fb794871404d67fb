"""The planning plugin's error: a plan that cannot run."""

from qdframe.errors import UserError


class PlanError(UserError):
    """A plan recipe that cannot run; the message names the file and key."""
