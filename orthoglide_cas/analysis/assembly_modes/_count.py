"""The number of real assembly modes on a grid, exactly, and its check against the certified
solver (private part of :mod:`orthoglide_cas.analysis.assembly_modes`)."""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction

import flint
import numpy as np
import sympy as sp

from orthoglide_cas.analysis.assembly_modes._field import _MEMO, _memo_key
from orthoglide_cas.analysis.assembly_modes._section import _joint_index, _three_joints
from orthoglide_cas.base.exceptions import InputError, WorkspaceError
from orthoglide_cas.base.numbers import exact_fraction
from orthoglide_cas.mechanism import Mechanism, RealAlgebraic
from orthoglide_cas.mechanisms.rpr3 import dkp_univariate, field_real_roots


def has_dkp_univariate(mech: Mechanism) -> bool:
    """Whether ``mech`` has the 3-RPR's DKP univariate (three joints, a pose ``(x, y, c, s)``
    with ``c² + s² − 1``, ``F_1 − F_i`` linear in ``(x, y)``).

    Parameters
    ----------
    mech : Mechanism

    Returns
    -------
    bool
        True when :func:`real_mode_count` and :func:`count_real_modes` apply to ``mech``.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE, RPR3
    >>> has_dkp_univariate(RPR3), has_dkp_univariate(ORTHOGLIDE)
    (True, False)
    """
    if not (mech.angle_pairs and len(mech.joints) == 3 and len(mech.pose) == 4):
        return False
    x, y = mech.pose[:2]
    F = [mech.over_q(f) for f in mech.constraints]
    return all(sp.Poly(sp.expand(F[0] - F[i]), x, y).total_degree() <= 1 for i in (1, 2))


@dataclass(frozen=True)
class _Sextic:
    """The symbolic univariate's terms ``{(t, e_1, e_2, e_3, j): c}`` and the field."""

    terms: dict
    algebraic: RealAlgebraic | None
    degree: int


def _sextic_terms(mech: Mechanism) -> _Sextic:
    key = _memo_key(mech, "sextic")
    if key in _MEMO:
        return _MEMO[key]
    if not has_dkp_univariate(mech):
        raise InputError(f"{mech.name} has no DKP univariate (the 3-RPR's: three joints, a pose "
                         "(x, y, c, s) with c^2 + s^2 - 1, F1 - Fi linear in (x, y)); the mode "
                         "count needs one")
    uni = dkp_univariate(mech)
    gens = [uni.t, *mech.joints]
    alg = None
    if uni.algebraic is not None:
        gens.append(uni.algebraic[0])
        alg = uni.algebraic[1]
    poly = sp.Poly(uni.poly, *gens, domain=sp.QQ)
    terms = {m if alg is not None else (*m, 0): Fraction(int(c.p), int(c.q))
             for m, c in poly.terms()}
    out = _Sextic(terms, alg, int(sp.Poly(uni.poly, uni.t).degree()))
    _MEMO[key] = out
    return out


def _specialise(terms: dict, index: int, value: Fraction) -> dict:
    """Fix joint ``index`` (0-based among the three) in ``{(t, e1, e2, e3, j): c}``."""
    out: dict = {}
    for m, c in terms.items():
        mon = m[:1 + index] + m[2 + index:]
        out[mon] = out.get(mon, 0) + c * value ** m[1 + index]
    return {m: c for m, c in out.items() if c != 0}


def _powers(x: flint.fmpq, n: int) -> list[flint.fmpq]:
    out = [flint.fmpq(1)]
    for _ in range(n):
        out.append(out[-1] * x)
    return out


def _q(x: Fraction) -> flint.fmpq:
    return flint.fmpq(x.numerator, x.denominator)


def _count(terms: dict, alg: RealAlgebraic | None, a: Fraction, b: Fraction,
           degree: int) -> int:
    """Real solutions of the univariate ``{(t, ea, eb, j): c}`` at the two free joints."""
    na = max(m[1] for m in terms)
    nb = max(m[2] for m in terms)
    pa, pb = _powers(_q(a), na), _powers(_q(b), nb)
    uni: dict = {}
    for (i, ea, eb, j), c in terms.items():
        key = (i, j)
        uni[key] = uni.get(key, 0) + c * pa[ea] * pb[eb]
    uni = {k: c for k, c in uni.items() if c != 0}
    if not uni:
        raise WorkspaceError("the univariate vanishes identically: infinitely many assembly "
                             "modes")
    top = max(i for i, _j in uni)
    roots = field_real_roots(uni, alg, bits=32) if top > 0 else []
    # a degree below the generic one: t = tan(phi/2) = ∞ (phi = pi) is a solution
    return len(roots) + (1 if top < degree else 0)


def real_mode_count(mech: Mechanism, rho) -> int:
    """The exact number of real assembly modes at the joints ``rho`` (rationals), by the real
    roots of the DKP univariate in ``t = tan(φ/2)`` (plus φ = π when the degree drops).

    Parameters
    ----------
    mech : Mechanism
        With a DKP univariate (:func:`has_dkp_univariate`).
    rho : sequence of three rationals
        The joint values (mechanism order), read exactly.

    Returns
    -------
    int
        The number of real solutions of the DKP at ``rho`` (exact).

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> real_mode_count(RPR3, ["14.98", "15.38", "12"])
    6
    """
    if isinstance(rho, str | bytes) or not isinstance(rho, Sequence | np.ndarray) \
            or len(rho) != 3:
        raise InputError(f"rho must be three joint values, got {rho!r:.60}")
    rho = [exact_fraction(v, f"rho[{i}]") for i, v in enumerate(rho)]
    sextic = _sextic_terms(mech)
    terms = {m: _q(c) for m, c in _specialise(sextic.terms, 0, rho[0]).items()}
    return _count(terms, sextic.algebraic, rho[1], rho[2], sextic.degree)


def grid(start, stop, step) -> tuple[Fraction, ...]:
    """Exact grid values ``start, start + step, … ≤ stop`` (decimals read exactly).

    Parameters
    ----------
    start, stop : rational
        The first value and the upper bound (ints, Fractions, decimal strings; a float means
        its shortest decimal).
    step : rational
        Positive; at most 10001 values.

    Returns
    -------
    tuple of Fraction
        ``start + k·step`` for ``k = 0, 1, …`` while ``≤ stop``.

    Examples
    --------
    >>> [str(v) for v in grid("0.5", 1, "0.25")]
    ['1/2', '3/4', '1']
    >>> grid(2, 1, 1)
    Traceback (most recent call last):
    ...
    orthoglide_cas.base.exceptions.InputError: empty range: start 2 is above stop 1
    """
    a = exact_fraction(start, "range start")
    b = exact_fraction(stop, "range stop")
    s = exact_fraction(step, "step", positive=True)
    if a > b:
        raise InputError(f"empty range: start {a} is above stop {b}")
    n = int((b - a) / s)
    if n > 10_000:
        raise InputError(f"a range of {n + 1} values: at most 10001 a side")
    return tuple(a + k * s for k in range(n + 1))


@dataclass
class ModeCheck:
    """Exact counts against the certified solver at some grid points.

    Attributes
    ----------
    indices : list of (i, j)
    exact, certified : list of int
        The univariate's count and the number of solutions of
        :func:`orthoglide_cas.kinematics.solvers.dkp_solutions`.
    proved : list of bool
        Every solution of the certified solver Krawczyk-proved.
    seconds : float
        Time of the certified solver over these points.
    """

    indices: list
    exact: list
    certified: list
    proved: list
    seconds: float

    @property
    def ok(self) -> bool:
        """Same count and every solution proved, at every point."""
        return all(p and e == c for e, c, p in zip(self.exact, self.certified, self.proved,
                                                   strict=True))

    @property
    def mismatches(self) -> list:
        """The ``(i, j)`` where the counts differ or a solution is not proved."""
        return [ij for ij, e, c, p in zip(self.indices, self.exact, self.certified,
                                          self.proved, strict=True) if not (p and e == c)]

    def as_dict(self) -> dict:
        return {"points": len(self.indices), "ok": self.ok,
                "mismatches": [list(ij) for ij in self.mismatches],
                "seconds": round(self.seconds, 3),
                "seconds_per_point": round(self.seconds / max(1, len(self.indices)), 4)}


@dataclass
class ModeCount:
    """The number of real assembly modes on a grid at ``joint = value``.

    Attributes
    ----------
    mechanism : Mechanism
    joint : str
    value : Fraction
    free : tuple of str
        The two other joints (mechanism order): the grid's axes.
    grid_a, grid_b : tuple of Fraction
    counts : numpy.ndarray
        ``counts[i, j]`` at ``free[0] = grid_a[i]``, ``free[1] = grid_b[j]``.
    seconds : float
        Time of the exact counts.
    """

    mechanism: Mechanism
    joint: str
    value: Fraction
    free: tuple
    grid_a: tuple
    grid_b: tuple
    counts: np.ndarray
    seconds: float = 0.0
    checks: list = field(default_factory=list)

    def rho(self, i: int, j: int) -> list[Fraction]:
        """The joint vector (mechanism order) of grid point ``(i, j)``."""
        names = [s.name for s in self.mechanism.joints]
        vals = {self.joint: self.value, self.free[0]: self.grid_a[i],
                self.free[1]: self.grid_b[j]}
        return [vals[n] for n in names]

    def table(self) -> dict[int, int]:
        """Number of grid points per count (every count 0, 2, …, max listed).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import RPR3
        >>> mc = count_real_modes(RPR3, "rho1", "14.98", ["15.38"], [12, 30])
        >>> mc.table()
        {0: 0, 2: 1, 4: 0, 6: 1}
        """
        top = max(6, int(self.counts.max()) if self.counts.size else 0)
        out = {k: 0 for k in range(0, top + 1, 2)}
        for v in self.counts.ravel():
            out[int(v)] = out.get(int(v), 0) + 1
        return dict(sorted(out.items()))

    @property
    def seconds_per_point(self) -> float:
        return self.seconds / max(1, self.counts.size)

    def sample(self, n: int) -> list[tuple[int, int]]:
        """``n`` grid points for :meth:`check`, deterministic: half of them spread over the
        points whose count differs from a neighbour's (next to the singular curve: the
        delicate ones), the rest spread over the whole grid.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import RPR3
        >>> count_real_modes(RPR3, "rho1", "14.98", ["15.38"], [12, 30]).sample(5)
        [(0, 0), (0, 1)]
        """
        c = self.counts
        edge = []
        for i in range(c.shape[0]):
            for j in range(c.shape[1]):
                if (i + 1 < c.shape[0] and c[i + 1, j] != c[i, j]) or \
                        (j + 1 < c.shape[1] and c[i, j + 1] != c[i, j]) or \
                        (i > 0 and c[i - 1, j] != c[i, j]) or (j > 0 and c[i, j - 1] != c[i, j]):
                    edge.append((i, j))
        n = max(0, int(n))
        every = [(i, j) for i in range(c.shape[0]) for j in range(c.shape[1])]
        picked: list = []
        if edge and n:
            stride = max(1, len(edge) // max(1, n // 2))
            picked += edge[::stride][: max(1, n // 2)]
        taken = set(picked)
        rest = [ij for ij in every if ij not in taken]
        if rest and len(picked) < n:
            k = n - len(picked)
            stride = max(1, len(rest) // k)
            picked += rest[::stride][:k]
        return sorted(set(picked))

    def check(self, points=None) -> ModeCheck:
        """Compare with :func:`orthoglide_cas.kinematics.solvers.dkp_solutions` (Krawczyk-certified)
        at
        every grid point (``points=None``), at ``points`` ``(i, j)``, or at ``points = n``
        sampled ones (:meth:`sample`).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import RPR3
        >>> mc = count_real_modes(RPR3, "rho1", "14.98", ["15.38"], [12, 30])
        >>> mc.check().ok
        True
        """
        from orthoglide_cas.kinematics import solvers

        if points is None:
            idx = [(i, j) for i in range(len(self.grid_a)) for j in range(len(self.grid_b))]
        elif isinstance(points, int):
            idx = self.sample(points)
        else:
            idx = [(int(i), int(j)) for i, j in points]
        exact, cert, proved = [], [], []
        start = time.perf_counter()
        for i, j in idx:
            sols = solvers.dkp_solutions(self.mechanism, [float(v) for v in self.rho(i, j)])
            exact.append(int(self.counts[i, j]))
            cert.append(len(sols))
            proved.append(all(s.proved for s in sols))
        out = ModeCheck(idx, exact, cert, proved, time.perf_counter() - start)
        self.checks.append(out)
        return out

    def as_dict(self) -> dict:
        """JSON-able: the grid, the counts, the table and the checks made."""
        return {"mechanism": self.mechanism.name, "joint": self.joint,
                "value": str(self.value), "free": list(self.free),
                "grid": {self.free[0]: [str(v) for v in self.grid_a],
                         self.free[1]: [str(v) for v in self.grid_b]},
                "counts": self.counts.tolist(), "table": {str(k): v for k, v in
                                                          self.table().items()},
                "seconds": round(self.seconds, 3),
                "seconds_per_point": round(self.seconds_per_point, 5),
                "checks": [c.as_dict() for c in self.checks]}


def count_real_modes(mech: Mechanism, joint, value, grid_a, grid_b) -> ModeCount:
    """The exact number of real assembly modes at every point of a grid of the other joints.

    Parameters
    ----------
    mech : Mechanism
        With a DKP univariate (:func:`has_dkp_univariate`).
    joint : str
        The fixed joint's name.
    value : rational
        Its exact value (a float means its shortest decimal).
    grid_a, grid_b : sequences of rationals
        The values of the two other joints (mechanism order), exact (:func:`grid`).

    Returns
    -------
    ModeCount
        Check it against the certified solver with :meth:`ModeCount.check`.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> mc = count_real_modes(RPR3, "rho1", "14.98", [10, "15.38"], [12])
    >>> mc.free, mc.counts.tolist()
    (('rho2', 'rho3'), [[4], [6]])
    """
    _three_joints(mech)
    k = _joint_index(mech, joint)
    name = mech.joints[k].name
    val = exact_fraction(value, name)
    ga = tuple(exact_fraction(v, "grid") for v in grid_a)
    gb = tuple(exact_fraction(v, "grid") for v in grid_b)
    if not ga or not gb:
        raise InputError("the grid is empty")
    sextic = _sextic_terms(mech)
    terms = _specialise(sextic.terms, k, val)
    free = tuple(s.name for i, s in enumerate(mech.joints) if i != k)
    counts = np.zeros((len(ga), len(gb)), dtype=int)
    start = time.perf_counter()
    terms = {m: _q(c) for m, c in terms.items()}
    na = max(m[1] for m in terms)
    for i, a in enumerate(ga):
        # fix the first free joint once per row
        pa = _powers(_q(a), na)
        row: dict = {}
        for (t, ea, eb, j), c in terms.items():
            key = (t, 0, eb, j)
            row[key] = row.get(key, 0) + c * pa[ea]
        row = {kk: c for kk, c in row.items() if c != 0}
        for j, b in enumerate(gb):
            counts[i, j] = _count(row, sextic.algebraic, Fraction(1), b, sextic.degree)
    return ModeCount(mech, name, val, free, ga, gb, counts, time.perf_counter() - start)
