"""Errors the toolkit raises for bad input; the CLI turns each into one line and exit 2."""

from __future__ import annotations

__all__ = ["OrthoglideError", "WorkspaceError", "SingularityError", "InputError"]


class OrthoglideError(ValueError):
    """Base class: a request the mathematics cannot honour, with a message saying where.

    Examples
    --------
    >>> issubclass(WorkspaceError, OrthoglideError)
    True
    """


class WorkspaceError(OrthoglideError):
    """A point (or a trajectory sample) has no real solution in the requested mode."""


class SingularityError(OrthoglideError):
    """A configuration is singular (det(A) = 0 or det(B) = 0) where a regular one is needed."""


class InputError(OrthoglideError):
    """Malformed input: a non-number, a wrong shape, a bad mode string, a negative duration."""
