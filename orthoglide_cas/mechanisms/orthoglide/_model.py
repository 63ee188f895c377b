"""The Orthoglide 3-axis as exact polynomials: symbols, constraints F(ρ, X), parameters.

Everything else in the package starts here.  The constraint system of the paper's Eq. 1 is

.. math::

    F_i(\\rho, X) = \\lVert X - \\rho_i e_i \\rVert^2 - l^2 = 0, \\qquad i = 1, 2, 3,

with :math:`X = (x, y, z)` the tool centre point, :math:`\\rho_i` the prismatic joint
variables along the three orthogonal axes and :math:`l` the leg length (310 mm on the
prototype).  Lengths are in mm, times in s.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from orthoglide_cas.base.checks import sequence, show
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.base.limits import MAX_LENGTH, MIN_LENGTH
from orthoglide_cas.base.numbers import exact_rational, finite_float
from orthoglide_cas.base.paper import LEG_LENGTH

__all__ = [
    "X_SYMBOLS",
    "RHO_SYMBOLS",
    "L",
    "T",
    "ActuatorLimits",
    "Orthoglide",
    "PROTOTYPE",
    "check_robot",
    "exact_length",
    "constraints",
    "flint_constraints",
]

#: Pose variables ``x, y, z`` (mm), real.
X_SYMBOLS: tuple[sp.Symbol, sp.Symbol, sp.Symbol] = sp.symbols("x y z", real=True)
#: Joint variables ``rho1, rho2, rho3`` (mm), real.
RHO_SYMBOLS: tuple[sp.Symbol, sp.Symbol, sp.Symbol] = sp.symbols("rho1 rho2 rho3", real=True)
#: Leg length ``l`` (mm), positive.
L: sp.Symbol = sp.Symbol("l", positive=True)
#: Time ``t`` (s), real.
T: sp.Symbol = sp.Symbol("t", real=True)


@dataclass(frozen=True)
class ActuatorLimits:
    """Limits of one linear actuator (Parvex NX430EAF + Kinetic TDU 200 ball screw).

    Parameters
    ----------
    max_velocity : float
        Peak joint speed in mm/s (paper: 1.2 m/s).
    max_acceleration : float
        Peak joint acceleration in mm/s² (paper: 13 m/s²).

    Examples
    --------
    >>> ActuatorLimits().max_velocity
    1200.0
    """

    max_velocity: float = 1200.0
    max_acceleration: float = 13000.0

    def __post_init__(self) -> None:
        for name in ("max_velocity", "max_acceleration"):
            object.__setattr__(self, name, finite_float(getattr(self, name), name,
                                                        positive=True))


@dataclass(frozen=True)
class Orthoglide:
    """An Orthoglide 3-axis with leg length ``l`` (mm), kept exact.

    Parameters
    ----------
    l : int, float, Fraction, sympy Rational or str
        Leg length in mm, in ``[1e-3, 1e6]``; kept as an exact rational.  Default
        :data:`orthoglide_cas.base.paper.LEG_LENGTH` (310, the IRCCyN prototype).  A float stands
        for its shortest round-trip decimal (``310.5`` is ``621/2``, ``141.4213562373095``
        stays that decimal); a string must be an integer, a decimal or ``p/q`` and is never
        evaluated (:func:`orthoglide_cas.base.numbers.exact_rational`).
    limits : ActuatorLimits
        Velocity and acceleration limits of each actuator.
    joint_range : tuple of two floats or None
        Optional joint stroke ``(rho_min, rho_max)`` in mm.  The paper gives none, so the
        default is ``None`` (no joint limits).

    Examples
    --------
    >>> robot = Orthoglide()
    >>> robot.l
    310
    >>> robot.l_float
    310.0
    >>> from fractions import Fraction
    >>> Orthoglide(l=Fraction(621, 2)).l
    621/2
    >>> Orthoglide(l=310.5).l, Orthoglide(l="1241/4").l
    (621/2, 1241/4)
    >>> Orthoglide(l="__import__('os').getpid()")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: leg length l must be an integer, a decimal or a
    fraction p/q, got "__import__('os').getpid()"
    """

    l: sp.Rational = field(default_factory=lambda: sp.Integer(LEG_LENGTH))
    limits: ActuatorLimits = field(default_factory=ActuatorLimits)
    joint_range: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "l", exact_rational(self.l, "leg length l", minimum=MIN_LENGTH,
                                                     maximum=MAX_LENGTH))
        if not isinstance(self.limits, ActuatorLimits):
            raise InputError(f"limits must be an ActuatorLimits, got {show(self.limits)}")
        if self.joint_range is not None:
            given = sequence(self.joint_range, "joint_range", "two numbers (min, max)")
            if len(given) != 2:
                raise InputError(f"joint_range must be two numbers (min, max), got "
                                 f"{show(self.joint_range)}")
            lo, hi = (finite_float(v, "joint_range") for v in given)
            if not lo < hi:
                raise InputError(f"joint_range must satisfy min < max, got "
                                 f"{show(self.joint_range)}")
            object.__setattr__(self, "joint_range", (lo, hi))

    @property
    def l_float(self) -> float:
        """The leg length as a float (mm)."""
        return float(self.l)

    def constraints(self) -> list[sp.Expr]:
        """The constraint polynomials F(ρ, X) with this robot's ``l`` substituted.

        Examples
        --------
        >>> Orthoglide().constraints()[0]
        y**2 + z**2 + (-rho1 + x)**2 - 96100
        """
        return constraints(self.l)


#: The prototype of the paper: l = 310 mm, 1.2 m/s, 13 m/s², no joint limits.
PROTOTYPE = Orthoglide()


def check_robot(robot, name: str = "robot") -> Orthoglide:
    """Refuse anything that is not an :class:`Orthoglide`.

    Parameters
    ----------
    robot : Orthoglide or Mechanism
        The value to check.
    name : str
        The argument's name in the error message.

    Returns
    -------
    Orthoglide
        ``robot``, checked.

    Examples
    --------
    >>> check_robot(PROTOTYPE).l
    310
    >>> check_robot("x")
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: robot must be an Orthoglide, got 'x' (a str)
    """
    if not isinstance(robot, Orthoglide):
        raise InputError(f"{name} must be an Orthoglide, got {show(robot)} "
                         f"(a {type(robot).__name__})")
    return robot


def constraints(l: sp.Expr | int | None = None) -> list[sp.Expr]:
    """The three constraint polynomials of Eq. 1, ``F_i = ||X - rho_i e_i||^2 - l^2``.

    Parameters
    ----------
    l : sympy expression, int or None
        Leg length; ``None`` keeps the symbol :data:`L`.

    Returns
    -------
    list of sympy.Expr
        ``[F1, F2, F3]``, polynomials in x, y, z, rho1, rho2, rho3 (and l).

    Examples
    --------
    >>> constraints()[2]
    -l**2 + x**2 + y**2 + (-rho3 + z)**2
    >>> constraints(310)[1].subs({X_SYMBOLS[1]: 0, RHO_SYMBOLS[1]: 310})
    x**2 + z**2
    """
    length = exact_length(l)
    out = []
    for i in range(3):
        terms = [X_SYMBOLS[j] - (RHO_SYMBOLS[i] if i == j else 0) for j in range(3)]
        out.append(sum(term**2 for term in terms) - length**2)
    return out


def exact_length(l) -> sp.Expr:
    """A leg length for the polynomials: ``None`` is the symbol :data:`L`, a sympy expression
    is kept as given, anything else becomes an exact positive rational by
    :func:`orthoglide_cas.base.numbers.exact_rational` (a string is parsed, never evaluated) in
    [:data:`~orthoglide_cas.base.limits.MIN_LENGTH`, :data:`~orthoglide_cas.base.limits.MAX_LENGTH`]
    mm, as the Orthoglide's.

    Parameters
    ----------
    l : None, sympy.Expr, number or str
        The leg length, mm.

    Returns
    -------
    sympy.Expr
        The symbol ``l``, the expression as given, or an exact positive rational.

    Examples
    --------
    >>> exact_length(None), exact_length(310.5), exact_length("310")
    (l, 621/2, 310)
    """
    if l is None:
        return L
    if isinstance(l, sp.Basic) and not isinstance(l, sp.Number):
        return l
    # the Orthoglide's range (1e-3 to 1e6 mm): a length of 10**5000 would make the
    # eliminations' integers thousands of digits long (minutes), 1e-320 is no robot
    return exact_rational(l, "leg length l", positive=True, minimum=MIN_LENGTH,
                          maximum=MAX_LENGTH)


def flint_constraints(l: int | None = LEG_LENGTH):
    """The constraints as python-flint ``fmpz_mpoly`` polynomials.

    Parameters
    ----------
    l : int or None
        Integer leg length (default :data:`orthoglide_cas.base.paper.LEG_LENGTH`), or ``None`` to
        keep ``l`` as the last variable.

    Returns
    -------
    (list of flint.fmpz_mpoly, flint.fmpz_mpoly_ctx)
        Polynomials in the variables ``x, y, z, rho1, rho2, rho3`` (then ``l``), lex order.

    Examples
    --------
    >>> polys, ctx = flint_constraints()
    >>> ctx.names()
    ('x', 'y', 'z', 'rho1', 'rho2', 'rho3')
    >>> polys[0](310, 0, 0, 0, 0, 0)
    0
    """
    import flint

    names = ["x", "y", "z", "rho1", "rho2", "rho3"] + ([] if l is not None else ["l"])
    ctx = flint.fmpz_mpoly_ctx.get(tuple(names), "lex")
    gens = ctx.gens()
    xs, rhos = gens[:3], gens[3:6]
    length = gens[6] if l is None else l
    polys = []
    for i in range(3):
        poly = -(length**2)
        for j in range(3):
            poly += (xs[j] - rhos[i]) ** 2 if i == j else xs[j] ** 2
        polys.append(poly)
    return polys, ctx
