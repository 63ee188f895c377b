"""Newton iterations of the generated code: what one iteration computes, once for every target.

A :class:`NewtonProgram` is a function whose outputs are the unknowns of a square polynomial
system, found by Newton's method from an initial guess: a fixed number of iterations at most,
each the lowered straight-line :class:`~orthoglide_cas.codegen.Program` ``body`` that gives the
step ``J⁻¹ G`` (by the adjugate over the guarded determinant) at the current iterate.  Each
target prints the loop around the body (:mod:`._c`, :mod:`._python`, :mod:`._octave`); the
mechanism's ``ikp_newton`` and ``dkp_newton`` are built in :mod:`._mechanism`.

A mechanism with angle pairs (:mod:`._interface`) takes ``phi`` at the interface: the
``setup`` assignments (``c = cos(phi)``, ``s = sin(phi)``) run once before the loop -- the
given pose of an IKP, or the initial guess of the unknowns ``c, s`` of a DKP -- and the
``finals`` are the outputs in the last iterate (``x, y, atan2(s, c)``).

The iteration stops, per sample, when the step's largest component is at most
``rtol * max(|given|, |unknowns|)`` (max norms; the given values make the scale for an
unknown near zero), with status OK; when the guarded determinant is zero (relative to its
Hadamard bound, below :data:`~orthoglide_cas.codegen.NEAR_SINGULAR`), with SINGULAR; when a
step is not finite or the iterations are spent, with NOT_CONVERGED.  The outputs are the last
iterate.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from orthoglide_cas.codegen._program import STATUS_SINGULAR, FunctionSpec, Program

__all__ = ["NewtonProgram", "NEWTON_MAX_ITERATIONS", "NEWTON_RTOL"]

#: Iterations at most: Newton's quadratic convergence needs 5-10 from a guess in the basin of
#: a regular root; a guess that needs more is far from its root and usually in another basin.
NEWTON_MAX_ITERATIONS = 50
#: The relative tolerance of the last step (see the module docstring): the next step would be
#: of order ``rtol**2``, below rounding.
NEWTON_RTOL = 1e-12


@dataclass(frozen=True)
class NewtonProgram:
    """A Newton iteration: the outer signature ``spec``, the lowered step ``body``.

    ``spec.inputs`` are ``given + unknowns`` (the unknowns' initial guess under their own
    names), ``spec.outputs`` the unknowns' names; ``body`` has the same inputs and outputs
    the components of the step (the new iterate is ``unknowns - step``).

    At an interface with angles, ``spec.inputs`` are the interface values instead (``phi``
    for ``c, s``): ``setup`` computes, before the loop and in order, the given values or the
    initial unknowns that are not inputs, and ``finals`` are the outputs, expressions of the
    last iterate (empty: the unknowns themselves).
    """

    spec: FunctionSpec
    body: Program
    given: tuple[sp.Symbol, ...]
    unknowns: tuple[sp.Symbol, ...]
    max_iterations: int = NEWTON_MAX_ITERATIONS
    rtol: float = NEWTON_RTOL
    setup: tuple[tuple[sp.Symbol, sp.Expr], ...] = ()
    finals: tuple[sp.Expr, ...] = ()

    @property
    def results(self) -> tuple[sp.Expr, ...]:
        """The outputs' expressions in the last iterate: ``finals``, or the unknowns."""
        return self.finals or tuple(self.unknowns)

    @property
    def singular(self) -> list[sp.Symbol]:
        """The guarded determinants of the body (zero: the iterate is singular)."""
        return [s for s, f in self.body.checks if f == STATUS_SINGULAR]

    @property
    def other_checks(self) -> list[tuple[sp.Symbol, int]]:
        """The body's checks that are not determinants (none for polynomial systems)."""
        return [(s, f) for s, f in self.body.checks if f != STATUS_SINGULAR]
