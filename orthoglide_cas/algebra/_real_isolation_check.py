"""The checks behind :func:`orthoglide_cas.algebra.real_isolation.isolate`.

Two independent parts.

**Krawczyk** (:func:`certify`).  Each box msolve reports is replaced by a box around its float
midpoint, of half-width ``1e-12 × max(1, |midpoint|)`` (at least the msolve box), inflated up to
:data:`~orthoglide_cas.algebra.krawczyk.MAX_BOX_RADIUS` relative, on which the Krawczyk
operator proves exactly one zero of the system (of a square subsystem chosen at the midpoint
when there are more equations than unknowns; see below).  The proved boxes must be pairwise
disjoint.

**The parametrization, exactly** (:func:`check_parametrization`), all in integer polynomial
arithmetic (python-flint ``fmpz_poly``):

* ``w`` is square-free (``gcd(w, w') = 1``) and the denominator is invertible at its roots
  (``gcd(w, denominator) = 1``);
* every input polynomial vanishes on the parametrization: with ``x_i = Y_i(t) / Z(t)``,
  ``Z^d f(Y/Z)`` is divisible by ``w`` (``d = deg f``), so every root of ``w`` gives a solution;
* the real roots of ``w`` are counted and isolated by ``fmpz_poly.complex_roots`` (Arb's
  certified isolation; a real root has an exactly zero imaginary part), a second method
  independent of msolve's own real root isolation;
* each real root's point, in ball arithmetic, lies in exactly one of the Krawczyk boxes, and
  no two in the same one.

With a square subsystem certified (more equations than unknowns), the box holds one zero of
the subsystem; the parametrization's point in it solves the whole system exactly, so it is
that zero.
"""

from __future__ import annotations

import math
import time
from fractions import Fraction

import flint
import numpy as np
from flint import arb, arb_mat

from orthoglide_cas.algebra.balls import eval_terms, working_precision
from orthoglide_cas.algebra.elimination import EliminationTimeout
from orthoglide_cas.algebra.krawczyk import MAX_BOX_RADIUS, KrawczykTest, krawczyk

__all__ = ["System", "certify", "disjoint", "check_parametrization"]

#: The first half-width tried, relative to ``max(1, |midpoint|)``; multiplied by 100 per retry.
FIRST_RADIUS = 1e-12
#: Working precision (bits) of the Krawczyk tests.
PRECISION = 128


class System:
    """Integer polynomials as ball evaluators: values, Jacobian, and a float Jacobian of the
    rows divided by their largest coefficient (to choose a square subsystem).

    Examples
    --------
    >>> s = System([{(2, 0): 1, (0, 0): -2}, {(1, 0): 1, (0, 1): -1}], 2)
    >>> s.float_jacobian(np.array([1.0, 1.0])).tolist()
    [[1.0, 0.0], [1.0, -1.0]]
    """

    def __init__(self, polys: list[dict], nvars: int) -> None:
        self.nvars = nvars
        self.terms = [[(m, arb(c)) for m, c in p.items()] for p in polys]
        self.dterms = [[self._derivative(p, j) for j in range(nvars)] for p in polys]
        self.float_terms = [self._scaled(p) for p in polys]

    @staticmethod
    def _scaled(p: dict):
        """Float terms of ``p`` divided by its largest coefficient (no float overflow)."""
        top = max(abs(c) for c in p.values())
        return [(np.array(m), float(Fraction(c, top))) for m, c in p.items()]

    @staticmethod
    def _derivative(p: dict, j: int):
        out = []
        for m, c in p.items():
            if m[j]:
                d = list(m)
                d[j] -= 1
                out.append((tuple(d), arb(c * m[j])))
        return out

    def values(self, rows, Y):
        return [eval_terms(self.terms[r], Y) for r in rows]

    def jacobian(self, rows, Y) -> arb_mat:
        return arb_mat([[eval_terms(self.dterms[r][j], Y) if self.dterms[r][j] else arb(0)
                         for j in range(self.nvars)] for r in rows])

    def float_jacobian(self, y: np.ndarray) -> np.ndarray:
        J = np.zeros((len(self.float_terms), self.nvars))
        for r, terms in enumerate(self.float_terms):
            for m, c in terms:
                for j in range(self.nvars):
                    if m[j]:
                        d = m.copy()
                        d[j] -= 1
                        J[r, j] += c * m[j] * float(np.prod(y ** d))
        return J


def _rows(system: System, y: np.ndarray) -> list[int]:
    """``nvars`` equations whose float Jacobian rows at ``y`` are the most independent
    (greedy Gram–Schmidt on the normalised rows); all of them for a square system."""
    m, n = len(system.terms), system.nvars
    if m == n:
        return list(range(n))
    J = system.float_jacobian(y)
    norms = np.linalg.norm(J, axis=1)
    R = np.where(norms[:, None] > 0, J / np.where(norms > 0, norms, 1)[:, None], 0.0)
    chosen: list[int] = []
    for _ in range(n):
        k = int(np.argmax(np.linalg.norm(R, axis=1) - 1e300 * np.isin(np.arange(m), chosen)))
        chosen.append(k)
        v = R[k] / max(np.linalg.norm(R[k]), 1e-300)
        R = R - np.outer(R @ v, v)
    return sorted(chosen)


def _tick(deadline: tuple[float, float | None] | None, what: str) -> None:
    """Raise :class:`EliminationTimeout` past ``deadline = (monotonic time, stated limit)``."""
    if deadline is not None and time.monotonic() > deadline[0]:
        raise EliminationTimeout(f"real isolation stopped at the time limit of "
                                 f"{deadline[1]:g} s while {what}")


def certify(system: System, mid: np.ndarray, half: np.ndarray,
            deadline: tuple[float, float | None] | None = None) -> KrawczykTest | None:
    """The first Krawczyk test that proves one zero in a box around ``mid``, or None.

    Parameters
    ----------
    system : System
    mid : numpy.ndarray
        The float midpoint of msolve's box.
    half : numpy.ndarray
        msolve's half-widths (floats), a lower bound for the radii.
    deadline : (float, float), optional
        ``(time.monotonic() deadline, the limit as stated)``: past it,
        :class:`EliminationTimeout`.

    Returns
    -------
    KrawczykTest or None
        ``status == "proved"``: exactly one zero of the (sub)system in ``test.box``.

    Examples
    --------
    >>> s = System([{(2,): 1, (0,): -2}], 1)
    >>> certify(s, np.array([1.4142135623730951]), np.array([0.0])).status
    'proved'
    """
    rows = _rows(system, mid)
    scale = max(1.0, float(np.max(np.abs(mid)))) if mid.size else 1.0
    radius = FIRST_RADIUS * scale
    with working_precision(PRECISION):
        while radius <= MAX_BOX_RADIUS * scale * (1 + 1e-9):
            _tick(deadline, "certifying the boxes")
            radii = np.maximum(radius, 2.0 * half)
            test = krawczyk(lambda Y: system.values(rows, Y),
                            lambda Y: system.jacobian(rows, Y), mid, radii, exclude=False)
            if test.status == "proved":
                return test
            radius *= 100.0
    return None


def disjoint(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """``(k,)`` bools: box ``i`` overlaps no other box (``lo``, ``hi`` of shape ``(k, n)``).

    Examples
    --------
    >>> disjoint(np.array([[0.0], [2.0], [2.5]]), np.array([[1.0], [3.0], [4.0]])).tolist()
    [True, False, False]
    """
    k = lo.shape[0]
    if k < 2:
        return np.ones(k, dtype=bool)
    apart = (hi[:, None, :] < lo[None, :, :]) | (hi[None, :, :] < lo[:, None, :])
    separate = apart.any(axis=2)
    np.fill_diagonal(separate, True)
    return separate.all(axis=1)


def _homogeneous_vanishes(poly: dict, Y: list, Z, w, memo: dict) -> bool:
    """``Z^d poly(Y/Z) ≡ 0 mod w`` (``d`` the total degree), by Horner in ``Z``; ``memo``
    keeps the monomials ``Y^m`` across calls."""
    d = max(sum(m) for m in poly)
    parts = [flint.fmpz_poly([]) for _ in range(d + 1)]

    def mono(m: tuple):
        if m in memo:
            return memo[m]
        if not any(m):
            out = flint.fmpz_poly([1])
        else:
            k = next(i for i, e in enumerate(m) if e)
            out = mono(m[:k] + (m[k] - 1,) + m[k + 1:]) * Y[k]
        memo[m] = out
        return out

    for m, c in poly.items():
        parts[sum(m)] += c * mono(m)
    acc = parts[0]
    for k in range(1, d + 1):
        acc = acc * Z + parts[k]
    # fmpz_poly division: the remainder is 0 exactly when w divides acc over Z (w primitive,
    # so over Q too, by Gauss's lemma)
    return divmod(acc, w)[1].is_zero()


def check_parametrization(param, polys: list[dict], nvars: int, boxes: list,
                          deadline: tuple[float, float | None] | None = None) -> dict:
    """The exact checks of the module docstring; ``boxes`` the certified boxes (lists of
    ``arb``, None where not certified).

    Parameters
    ----------
    param : Parametrization
    polys : list of dict
        The input system over ``v0, …``.
    nvars : int
    boxes : list of (list of arb) or None
    deadline : (float, float), optional
        As for :func:`certify`.

    Returns
    -------
    dict
        ``squarefree``, ``denominator_coprime``, ``solves`` (bools), ``real_roots`` (int: of
        ``w``, by flint), ``matched`` (each real root's point in its own certified box).

    Examples
    --------
    >>> from orthoglide_cas.algebra._real_isolation_msolve import Parametrization
    >>> p = Parametrization(("v0",), 2, (1,), (-2, 0, 1), (0, 2), ())
    >>> b = [[arb(2).sqrt() + arb(0, 1e-9)], [-arb(2).sqrt() + arb(0, 1e-9)]]
    >>> check_parametrization(p, [{(2,): 1, (0,): -2}], 1, b)
    {'squarefree': True, 'denominator_coprime': True, 'solves': True, 'real_roots': 2, \
'matched': True}
    """
    def tick():
        _tick(deadline, "checking the parametrization")

    w = flint.fmpz_poly(list(param.elim))
    w = w // w.content() if w.content() != 1 else w
    D = flint.fmpz_poly(list(param.denom))
    out = {"squarefree": w.gcd(w.derivative()).degree() == 0,
           "denominator_coprime": not D.is_zero() and w.gcd(D).degree() == 0}
    C = math.lcm(*(c for _, c in param.coords)) if param.coords else 1
    Z = D * C
    by_name = {n: -flint.fmpz_poly(list(v)) * (C // c)
               for n, (v, c) in zip(param.names[:-1], param.coords, strict=True)}
    by_name[param.names[-1]] = flint.fmpz_poly([0, 1]) * Z
    Y = [by_name[f"v{i}"] for i in range(nvars)]
    solves, memo = True, {}
    for p in polys:
        tick()
        if not _homogeneous_vanishes(p, Y, Z, w, memo):
            solves = False
            break
    out["solves"] = solves
    out["real_roots"], out["matched"] = _match(w, Y, Z, boxes, tick)
    return out


def _match(w, Y, Z, boxes, tick) -> tuple[int, bool]:
    """The number of real roots of ``w`` and whether their points fall one in each box."""
    bits = 128
    for _ in range(8):
        tick()
        with working_precision(bits):
            roots = [r.real for r, _m in w.complex_roots() if r.imag.is_zero()]
            points = []
            for t in roots:
                z = Z(t)
                if z.contains(0):
                    break
                points.append([y(t) / z for y in Y])
            else:
                owners = [[k for k, b in enumerate(boxes) if b is not None and all(
                    bi.contains(pi) for bi, pi in zip(b, pt, strict=True))] for pt in points]
                undecided = any(len(o) == 0 and any(
                    b is not None and all(bi.overlaps(pi) for bi, pi in zip(b, pt, strict=True))
                    for b in boxes) for o, pt in zip(owners, points, strict=True))
                if not undecided:
                    flat = [o[0] for o in owners if len(o) == 1]
                    ok = all(len(o) == 1 for o in owners) and len(set(flat)) == len(flat)
                    return len(roots), ok
        bits *= 2
    return len(roots), False
