"""The working mode a path's errors are computed in, as a sign string.

An error model is evaluated on one IKP branch of a robot: the Orthoglide's working mode
(default ``+++``) or a mechanism's IKP label (one sign per joint, default its home's).
:func:`mode_label` turns what a caller passes (``None``, a sign string, ±1 integers) into that
label, checked; measurements, accuracy maps and placements record it.
"""

from __future__ import annotations

from orthoglide_cas.errors._routes import ops

__all__ = ["mode_label"]


def mode_label(mode, robot) -> str:
    """The working mode as a sign string: the Orthoglide's (default ``+++``) or a
    mechanism's IKP label (one sign per joint; default the home's).

    Parameters
    ----------
    mode : None, str or sequence of int
        ``None`` (the default mode), a sign string such as ``"+-+"``, or one sign per joint
        as ±1 integers.
    robot : Orthoglide or Mechanism or str
        The robot (anything :func:`orthoglide_cas.mechanisms.orthoglide.resolve` accepts).

    Returns
    -------
    str
        One ``+`` or ``-`` per joint.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import LINEAR_DELTA
    >>> from orthoglide_cas.mechanisms.orthoglide import PROTOTYPE
    >>> mode_label(None, PROTOTYPE), mode_label((1, -1, 1), LINEAR_DELTA)
    ('+++', '+-+')
    >>> mode_label("++", LINEAR_DELTA)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: mode for linear_delta needs 3 signs (+ or -), got
    '++'
    """
    o, og, mech = ops(robot)
    return o.mode_label(og or mech, mode)
