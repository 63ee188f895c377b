"""The verdict of a feasibility decision."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Feasibility", "STATUSES"]

#: The verdicts, in the order the checks run.
STATUSES: tuple[str, ...] = ("ok", "workspace", "serial", "joint_range", "singular")


@dataclass(frozen=True)
class Feasibility:
    """The exact verdict on a path.

    Attributes
    ----------
    status : str
        One of :data:`STATUSES`: ``ok``, ``workspace`` (leaves the workspace), ``serial``
        (det(B) = 0 somewhere: touches the workspace boundary), ``joint_range`` or
        ``singular`` (det(A) = 0 somewhere in this working mode).
    method : str
        ``certified`` (ball arithmetic on boxes that hold the whole path proved it regular)
        or ``exact`` (root counting on the path's rational parametrisation).
    detail : str
        One sentence saying what was found.
    t : float or None
        A time (s) near the first problem found, for messages; None when ``ok``.
    """

    status: str
    method: str
    detail: str
    t: float | None = None

    @property
    def ok(self) -> bool:
        """True when the path is proved regular and inside the workspace (and joint range)."""
        return self.status == "ok"
