"""Polynomials over the mechanism's field (ℚ, or ℚ(h) for an algebraic parameter ``h``):
reduced modulo the minimal polynomial, their norms over ℚ and their factorisation over ℚ(h) by
Trager's criterion; a singularity projection presented over the field (private part of
:mod:`orthoglide_cas.analysis.assembly_modes`)."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property

import flint
import sympy as sp

from orthoglide_cas.algebra.elimination import Elimination
from orthoglide_cas.algebra.factor import factor_mpoly
from orthoglide_cas.analysis.assembly_modes._terms import (  # noqa: F401 - re-exported
    _fraction,
    _lcm,
    _Monomial,
    _primitive,
    _reduce,
    _summary,
    _text,
)
from orthoglide_cas.base.exceptions import InputError, WorkspaceError
from orthoglide_cas.base.numbers import exact_fraction
from orthoglide_cas.mechanism import Mechanism, RealAlgebraic  # noqa: F401 - the doctests
from orthoglide_cas.mechanisms.rpr3 import field_real_roots


@dataclass(frozen=True)
class FieldPolynomial:
    """A polynomial over ℚ or ℚ(h), reduced modulo the minimal polynomial of ``h``.

    Attributes
    ----------
    int_poly : dict
        ``{exponents: int}`` over ``(*variables, h)`` (``h`` last, its exponent below the
        minimal polynomial's degree) or over ``variables`` when there is no ``h``: primitive,
        positive leading coefficient in lex order.
    variables : tuple of sympy.Symbol
    algebraic : tuple or None
        ``(h, RealAlgebraic)``.

    Examples
    --------
    >>> h = sp.Symbol("h")
    >>> u, v = sp.symbols("u v")
    >>> p = FieldPolynomial.from_expr(u**2 - h * v, (u, v), (h, RealAlgebraic.sqrt(2, 1, 2)))
    >>> p.field, p.degree, p.terms, p.irreducible
    ('Q(h), h**2 - 2 = 0, h in [1, 2]', 2, 2, True)
    >>> p.norm_expr
    u**4 - 2*v**2
    """

    int_poly: dict
    variables: tuple
    algebraic: tuple | None = None

    # -- construction --------------------------------------------------------------------

    @classmethod
    def from_dict(cls, terms: dict, variables, algebraic=None) -> FieldPolynomial:
        """From rational ``{exponents: coefficient}`` over ``(*variables, h)`` (or
        ``variables``): reduced modulo the minimal polynomial, made primitive.

        Examples
        --------
        >>> u = sp.Symbol("u")
        >>> FieldPolynomial.from_dict({(2,): Fraction(1, 2), (0,): -2}, (u,)).expr
        u**2 - 4
        """
        variables = tuple(variables)
        alg = None if algebraic is None else algebraic[1]
        n = len(variables) + (alg is not None)
        if any(len(m) != n for m in terms):
            raise InputError(f"exponents must have {n} entries (the variables"
                             f"{' and h' if alg is not None else ''})")
        reduced = _primitive(_reduce(terms, alg))
        if not reduced:
            raise InputError("the zero polynomial (modulo the minimal polynomial)")
        return cls(reduced, variables, algebraic)

    @classmethod
    def from_expr(cls, expr, variables, algebraic=None) -> FieldPolynomial:
        """From a sympy polynomial in ``variables`` (and the symbol ``h``).

        Examples
        --------
        >>> u = sp.Symbol("u")
        >>> FieldPolynomial.from_expr(2 * u + 4, (u,)).expr
        u + 2
        """
        gens = (*variables, algebraic[0]) if algebraic is not None else tuple(variables)
        poly = sp.Poly(sp.expand(expr), *gens, domain=sp.QQ)
        return cls.from_dict({m: Fraction(int(c.p), int(c.q)) for m, c in poly.terms()},
                             variables, algebraic)

    # -- what it is ----------------------------------------------------------------------

    @property
    def h(self) -> sp.Symbol | None:
        """The algebraic parameter's symbol, or None over ℚ."""
        return None if self.algebraic is None else self.algebraic[0]

    @property
    def names(self) -> tuple[str, ...]:
        """The variable names, ``h`` last when there is one."""
        out = tuple(v.name for v in self.variables)
        return out if self.h is None else (*out, self.h.name)

    @property
    def field(self) -> str:
        """``"Q"`` or ``"Q(h), minpoly = 0, h in [lo, hi]"``."""
        if self.algebraic is None:
            return "Q"
        s, alg = self.algebraic
        return alg.field(s)

    @cached_property
    def expr(self) -> sp.Expr:
        """The polynomial as a sympy expression (``h`` as its symbol)."""
        gens = [sp.Symbol(n) if i >= len(self.variables) else self.variables[i]
                for i, n in enumerate(self.names)]
        if self.h is not None:
            gens[-1] = self.h
        return sp.Poly.from_dict(dict(self.int_poly), *gens, domain=sp.ZZ).as_expr()

    @property
    def degree(self) -> int:
        """Total degree in the variables (``h`` not counted)."""
        k = len(self.variables)
        return max(sum(m[:k]) for m in self.int_poly)

    @property
    def terms(self) -> int:
        """Number of terms ``c ρ^a h^j`` (over ℚ, ``h`` a symbol)."""
        return len(self.int_poly)

    @property
    def parts(self) -> list[dict]:
        """``[P0, P1, ...]``: ``P = Σ P_j h^j``, each over the variables (integer dicts)."""
        if self.h is None:
            return [dict(self.int_poly)]
        d = len(self.algebraic[1].coeffs) - 1
        out: list[dict] = [{} for _ in range(d)]
        for m, c in self.int_poly.items():
            out[m[-1]][m[:-1]] = c
        return out

    @property
    def has_h(self) -> bool:
        """Whether ``h`` occurs (P not in ℚ[variables])."""
        return self.h is not None and any(m[-1] for m in self.int_poly)

    # -- the norm and the factorisation --------------------------------------------------

    @cached_property
    def _ctx(self):
        return flint.fmpz_mpoly_ctx.get(self.names, "lex")

    @cached_property
    def norm(self) -> dict:
        """``Res_h(P, minpoly(h))`` over the variables (integer, primitive): the product of
        ``P`` and its conjugates up to a constant; ``P`` itself over ℚ."""
        if self.h is None:
            return dict(self.int_poly)
        alg = self.algebraic[1]
        k = len(self.variables)
        P = self._ctx.from_dict(self.int_poly)
        m = self._ctx.from_dict({(0,) * k + (j,): int(c) for j, c in enumerate(alg.coeffs)
                                 if c})
        N = P.resultant(m, self.h.name)
        return _primitive({mon[:k]: int(c) for mon, c in N.to_dict().items()})

    @property
    def norm_expr(self) -> sp.Expr:
        """:attr:`norm` as a sympy expression."""
        return sp.Poly.from_dict(dict(self.norm), *self.variables, domain=sp.ZZ).as_expr()

    @cached_property
    def norm_factors(self) -> list[tuple[dict, int]]:
        """Irreducible factors of the norm over ℚ (python-flint), ``[(int dict, mult)]``,
        sorted by degree then terms."""
        ctx = flint.fmpz_mpoly_ctx.get(tuple(v.name for v in self.variables), "lex")
        _c, facs = factor_mpoly(ctx.from_dict(self.norm))
        out = [(_primitive({m: int(c) for m, c in f.to_dict().items()}), int(e))
               for f, e in facs]
        return sorted(out, key=lambda fm: (max(sum(m) for m in fm[0]), len(fm[0])))

    @cached_property
    def _factorisation(self) -> tuple[list[tuple[dict, int]], str]:
        if self.h is None:
            return self.norm_factors, "python-flint's factorisation over Q"
        # the factor in Q[variables]: the gcd G of the parts P_j (1, h, ... a basis); what is
        # left has no factor in Q[variables], and Trager's criterion applies to its norm
        ctx = flint.fmpz_mpoly_ctx.get(tuple(v.name for v in self.variables), "lex")
        parts = [ctx.from_dict(p) for p in self.parts if p]
        G = parts[0]
        for q in parts[1:]:
            G = G.gcd(q)
        facs: list[tuple[dict, int]] = []
        methods = []
        if G.total_degree() > 0:
            for g, e in factor_mpoly(G)[1]:
                split = self._sympy_factors({(*m, 0): int(c) for m, c in g.to_dict().items()})
                facs += [(f, m * int(e)) for f, m in split]
            methods.append("the factor in Q[variables] (the gcd of the parts P_j, all of "
                           "P when it has no h) factored over Q by python-flint, each factor "
                           "split over the field by sympy")
        k = len(self.variables)
        rest = {}
        for j, p in enumerate(self.parts):
            if p:
                q = ctx.from_dict(p)
                q = q // G if G.total_degree() > 0 else q
                for m, c in q.to_dict().items():
                    rest[(*m, j)] = int(c)
        rest = _primitive(rest)
        if max(sum(m[:k]) for m in rest) > 0:
            cof = FieldPolynomial(rest, self.variables, self.algebraic)
            nf = cof.norm_factors
            if len(nf) == 1 and nf[0][1] == 1:
                facs.append((rest, 1))
                methods.append("Trager: the norm is irreducible over Q and P is not in "
                               "Q[variables], so P is irreducible over the field"
                               if G.total_degree() == 0 else
                               "Trager: the cofactor's norm is irreducible over Q")
            elif all(m == 1 for _f, m in nf):
                facs += [(cof._gcd_over_field(f), 1) for f, _m in nf]
                methods.append("Trager: gcds with the norm's factors over Q (the norm is "
                               "square-free)")
            else:
                facs += cof._sympy_factors(rest)
                methods.append("sympy's factorisation over the field (the norm is not "
                               "square-free: Trager's criterion does not apply)")
        facs.sort(key=lambda fm: (max(sum(m[:k]) for m in fm[0]), len(fm[0])))
        return facs, "; ".join(methods)

    @property
    def factors(self) -> list[tuple[dict, int]]:
        """Irreducible factors over the field: ``[(int dict over (*variables, h), mult)]``."""
        return self._factorisation[0]

    @property
    def factor_method(self) -> str:
        """How :attr:`factors` was decided."""
        return self._factorisation[1]

    @property
    def irreducible(self) -> bool:
        """Whether P is irreducible over the field (exact)."""
        facs = self.factors
        return len(facs) == 1 and facs[0][1] == 1

    def _field_domain(self):
        s, alg = self.algebraic
        value = alg.value
        if value.is_Rational:  # pragma: no cover - RealAlgebraic keeps the factor holding it
            raise WorkspaceError("a rational algebraic parameter")
        K = sp.QQ.algebraic_field(value)
        if sp.expand(K.ext.as_expr() - value) != 0:  # pragma: no cover - sympy's choice
            raise WorkspaceError(f"sympy's field for {s.name} has another primitive element")
        return K, value

    def _from_field_poly(self, poly) -> dict:
        """A sympy Poly over ``QQ<h>`` as a rational dict over ``(*variables, h)``."""
        K = poly.domain
        out: dict = {}
        for m, c in poly.terms():
            rep = K.from_sympy(c) if not isinstance(c, K.dtype) else c
            coeffs = list(rep.to_list())
            for j, q in enumerate(reversed(coeffs)):
                if q:
                    out[(*m, j)] = Fraction(int(q.numerator), int(q.denominator))
        return _primitive(_reduce(out, self.algebraic[1]))

    def _as_field_poly(self, terms: dict, K, value):
        k = len(self.variables)
        expr = sum(c * sp.Mul(*[v**e for v, e in zip(self.variables, m[:k], strict=True)])
                   * value ** (m[k] if len(m) > k else 0) for m, c in terms.items())
        return sp.Poly(sp.expand(expr), *self.variables, domain=K)

    def _gcd_over_field(self, factor: dict) -> dict:
        K, value = self._field_domain()
        g = sp.gcd(self._as_field_poly(self.int_poly, K, value),
                   self._as_field_poly({(*m, 0): c for m, c in factor.items()}, K, value))
        return self._from_field_poly(g)

    def _sympy_factors(self, terms: dict) -> list[tuple[dict, int]]:
        K, value = self._field_domain()
        _c, facs = self._as_field_poly(terms, K, value).factor_list()
        out = [(self._from_field_poly(f), int(m)) for f, m in facs if f.total_degree() > 0]
        return sorted(out, key=lambda fm: (max(sum(m) for m in fm[0]), len(fm[0])))

    # -- conjugates, restrictions, values ------------------------------------------------

    def conjugate(self) -> FieldPolynomial:
        """``P̄``: ``h`` replaced by ``−h`` (the conjugate for ``h = √q``, minpoly ``a u² − q``).

        Examples
        --------
        >>> h, u = sp.Symbol("h"), sp.Symbol("u")
        >>> p = FieldPolynomial.from_expr(u - h, (u,), (h, RealAlgebraic.sqrt(2, 1, 2)))
        >>> p.conjugate().expr
        h + u
        """
        if self.h is None:
            return self
        coeffs = self.algebraic[1].coeffs
        if len(coeffs) != 3 or coeffs[1] != 0:
            raise InputError(f"the conjugate h -> -h needs a minimal polynomial a*u^2 - q, got "
                             f"{coeffs}")
        terms = {m: (-c if m[-1] % 2 else c) for m, c in self.int_poly.items()}
        return FieldPolynomial.from_dict(terms, self.variables, self.algebraic)

    def associated(self, other: FieldPolynomial) -> bool:
        """Whether ``other`` is this polynomial times a non-zero element of the field (over
        ℚ(h) a primitive integer form is unique only up to such a unit).

        Examples
        --------
        >>> h, u = sp.Symbol("h"), sp.Symbol("u")
        >>> alg = (h, RealAlgebraic.sqrt(2, 1, 2))
        >>> p = FieldPolynomial.from_expr(u - h, (u,), alg)
        >>> p.associated(FieldPolynomial.from_expr((1 + h) * (u - h), (u,), alg))
        True
        >>> p.associated(p.conjugate())
        False
        """
        if tuple(self.names) != tuple(other.names):
            return False
        k = len(self.variables)
        lead = max(m[:k] for m in self.int_poly)
        lf = {(0,) * k + m[k:]: c for m, c in self.int_poly.items() if m[:k] == lead}
        lg = {(0,) * k + m[k:]: c for m, c in other.int_poly.items() if m[:k] == lead}
        if not lg:
            return False
        ctx = self._ctx
        diff = ctx.from_dict(self.int_poly) * ctx.from_dict(lg) \
            - ctx.from_dict(other.int_poly) * ctx.from_dict(lf)
        return not _reduce(diff.to_dict(), None if self.h is None else self.algebraic[1])

    def restrict(self, values: dict) -> FieldPolynomial:
        """The polynomial with some variables fixed at exact rationals (name or symbol →
        value), over the remaining ones.

        Examples
        --------
        >>> u, v = sp.symbols("u v")
        >>> FieldPolynomial.from_expr(u**2 + u * v - 6, (u, v)).restrict({"v": 1}).expr
        u**2 + u - 6
        """
        names = [v.name for v in self.variables]
        fixed = {}
        for key, val in values.items():
            name = key if isinstance(key, str) else key.name
            if name not in names:
                raise InputError(f"no variable {name!r}; the variables are {', '.join(names)}")
            fixed[names.index(name)] = exact_fraction(val, name)
        keep = [i for i in range(len(self.variables)) if i not in fixed]
        if not keep:
            raise InputError("restrict keeps at least one variable (use value for a number)")
        out: dict = {}
        for m, c in self.int_poly.items():
            coeff = Fraction(c)
            for i, val in fixed.items():
                coeff *= val ** m[i]
            mon = tuple(m[i] for i in keep) + m[len(self.variables):]
            out[mon] = out.get(mon, 0) + coeff
        out = {m: c for m, c in out.items() if c != 0}
        if not out:
            raise WorkspaceError(f"the polynomial vanishes identically at {values}")
        return FieldPolynomial.from_dict(out, tuple(self.variables[i] for i in keep),
                                         self.algebraic)

    def value(self, point: dict) -> list[Fraction]:
        """The exact value at rational values of every variable: ``[c0, c1, ...]`` with the
        value ``Σ c_j h^j`` (zero exactly when every ``c_j`` is: ``1, h, …`` is a basis).

        Examples
        --------
        >>> h, u = sp.Symbol("h"), sp.Symbol("u")
        >>> FieldPolynomial.from_expr(u**2 - h * u, (u,), (h, RealAlgebraic.sqrt(2, 1, 2))
        ...                           ).value({"u": 3})
        [Fraction(9, 1), Fraction(-3, 1)]
        """
        vals = [exact_fraction(point[v.name] if v.name in point else point[v], v.name)
                for v in self.variables]
        k = len(self.variables)
        d = 1 if self.h is None else len(self.algebraic[1].coeffs) - 1
        out = [Fraction(0)] * d
        for m, c in self.int_poly.items():
            term = Fraction(c)
            for x, e in zip(vals, m[:k], strict=True):
                term *= x**e
            out[m[k] if self.h is not None else 0] += term
        return out

    def real_roots(self) -> list[flint.arb]:
        """The distinct real roots of a univariate polynomial over the field, exactly
        isolated (:func:`~orthoglide_cas.mechanisms.rpr3.field_real_roots`).

        Examples
        --------
        >>> h, u = sp.Symbol("h"), sp.Symbol("u")
        >>> p = FieldPolynomial.from_expr(u**2 - h, (u,), (h, RealAlgebraic.sqrt(2, 1, 2)))
        >>> [round(float(r.mid()), 6) for r in p.real_roots()]
        [-1.189207, 1.189207]
        """
        if len(self.variables) != 1:
            raise InputError(f"real_roots needs a univariate polynomial, got variables "
                             f"{', '.join(v.name for v in self.variables)}")
        alg = None if self.h is None else self.algebraic[1]
        terms = {(m[0], m[1] if alg is not None else 0): c for m, c in self.int_poly.items()}
        coeffs = [0] * (max(m[0] for m in self.norm) + 1)
        for (i,), c in self.norm.items():
            coeffs[i] = c
        return field_real_roots(terms, alg, flint.fmpz_poly(coeffs))

    # -- presentation --------------------------------------------------------------------

    def describe_factors(self) -> str:
        """One line: irreducible, or the factors' degrees, and how it was decided."""
        facs = self.factors
        if self.irreducible:
            return f"irreducible ({self.factor_method})"
        k = len(self.variables)
        parts = [f"degree {max(sum(m[:k]) for m in f)} ({len(f)} terms)"
                 + (f" ^{e}" if e > 1 else "") for f, e in facs]
        return (f"{len(facs)} factor{'s' if len(facs) > 1 else ''}: {', '.join(parts)} "
                f"({self.factor_method})")

    def facts(self) -> dict:
        """Short facts first, the full polynomial under ``derived`` (hidden in text output).

        Examples
        --------
        >>> u = sp.Symbol("u")
        >>> FieldPolynomial.from_expr(u**2 - 4, (u,)).facts()["factors over the field"]
        "2 factors: degree 1 (2 terms), degree 1 (2 terms) (python-flint's factorisation over Q)"
        """
        out: dict = {"variables": ", ".join(v.name for v in self.variables),
                     "degree": self.degree, "terms": self.terms}
        if self.has_h:
            parts = self.parts
            shown = " + ".join(f"{self.h.name}^{j}*P{j}" if j > 1 else
                               (f"{self.h.name}*P1" if j == 1 else "P0")
                               for j in range(len(parts)))
            out["form"] = (f"{shown}, reduced modulo the minimal polynomial ("
                           + ", ".join(f"P{j}: {len(p)} terms" for j, p in enumerate(parts))
                           + ")")
            out["degree in " + self.h.name] = max(m[-1] for m in self.int_poly)
        elif self.h is not None:
            out["form"] = f"in Q[{', '.join(v.name for v in self.variables)}] (no {self.h.name})"
        out["factors over the field"] = self.describe_factors()
        out["derived"] = _text(self.int_poly, self.names)
        return out

    def norm_facts(self) -> dict:
        """The norm over ℚ: degree, terms, factors, the full norm under ``derived``."""
        names = [v.name for v in self.variables]
        nf = self.norm_factors
        return {"what": f"Res_{self.h.name}(P, minimal polynomial): P times its conjugates, "
                        "up to a constant (the curves of every conjugate of "
                        f"{self.h.name}, over Q)",
                "degree": max(sum(m) for m in self.norm), "terms": len(self.norm),
                "factors over Q": ("irreducible" if len(nf) == 1 and nf[0][1] == 1 else
                                   f"{len(nf)} factor{'s' if len(nf) > 1 else ''}: "
                                   + ", ".join(
                                       f"degree {max(sum(m) for m in f)} ({len(f)} terms)"
                                       + (f" ^{e}" if e > 1 else "") for f, e in nf)),
                "derived": _text(self.norm, names)}

    def as_dict(self) -> dict:
        """JSON-able: field, degree, terms, the polynomial, its factors, the norm and its
        factors (sympy-parsable strings).

        Examples
        --------
        >>> u = sp.Symbol("u")
        >>> d = FieldPolynomial.from_expr(u**2 - 4, (u,)).as_dict()
        >>> d["polynomial"], d["irreducible"], [f["polynomial"] for f in d["factors"]]
        ('u**2 - 4', False, ['u - 2', 'u + 2'])
        """
        k = len(self.variables)
        out = {"field": self.field, "variables": [v.name for v in self.variables],
               "degree": self.degree, "terms": self.terms,
               "polynomial": _text(self.int_poly, self.names),
               "irreducible": self.irreducible, "factor_method": self.factor_method,
               "factors": [{"polynomial": _text(f, self.names), "multiplicity": e,
                            "degree": max(sum(m[:k]) for m in f), "terms": len(f)}
                           for f, e in self.factors]}
        if self.h is not None:
            out["algebraic"] = {"symbol": self.h.name,
                                "minimal_polynomial": sp.sstr(self.algebraic[1].minpoly(self.h)),
                                "interval": [str(self.algebraic[1].lo),
                                             str(self.algebraic[1].hi)]}
            out["parts"] = [_text(p, [v.name for v in self.variables]) for p in self.parts]
            names = [v.name for v in self.variables]
            out["norm"] = {**_summary(self.norm, names),
                           "factors": [{**_summary(f, names), "multiplicity": e}
                                       for f, e in self.norm_factors]}
        return out


@dataclass(frozen=True)
class FieldProjection:
    """A singularity projection presented over the mechanism's field.

    Attributes
    ----------
    name : str
        ``joint-singularity``, ``pose-singularity`` or ``serial-singularity``.
    mechanism : str
    elimination : Elimination
        The elimination over ℚ with ``h`` kept (:func:`~orthoglide_cas.kinematics.singularity.
        mechanism_projection`, ``over="field"``).
    polynomials : tuple of FieldPolynomial
        The generators other than the minimal polynomial, reduced modulo it.
    minimal_polynomials : tuple of sympy.Expr
    """

    name: str
    mechanism: str
    elimination: Elimination
    polynomials: tuple
    minimal_polynomials: tuple = ()

    @classmethod
    def from_elimination(cls, mech: Mechanism, name: str, el: Elimination) -> FieldProjection:
        """Present an :class:`~orthoglide_cas.algebra.elimination.Elimination` over ℚ(h).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
        >>> from orthoglide_cas.kinematics.singularity import mechanism_projection
        >>> el = mechanism_projection(ORTHOGLIDE, "joint-singularity")
        >>> fp = FieldProjection.from_elimination(ORTHOGLIDE, "joint-singularity", el)
        >>> fp.field, [(p.degree, p.terms, p.irreducible) for p in fp.polynomials]
        ('Q', [(6, 10, True)])
        """
        alg = mech.algebraic_params
        if len(alg) > 1:
            raise InputError(f"{mech.name}: one algebraic parameter is supported, got "
                             f"{len(alg)}")
        algebraic = next(iter(alg.items())) if alg else None
        names = [v.name for v in el.variables]
        kept = tuple(v for v in el.variables if algebraic is None or v != algebraic[0])
        if algebraic is not None and names[-1] != algebraic[0].name:
            raise InputError(f"the algebraic parameter {algebraic[0].name} must be the last "
                             f"kept variable, got {names}")
        polys, minpolys = [], []
        for p in el.int_polys:
            if algebraic is not None and all(not any(m[:-1]) for m in p):
                minpolys.append(sp.Poly.from_dict(dict(p), *el.variables, domain=sp.ZZ).as_expr())
                continue
            polys.append(FieldPolynomial.from_dict(p, kept, algebraic))
        return cls(name, mech.name, el, tuple(polys), tuple(minpolys))

    @property
    def field(self) -> str:
        """The field of the coefficients (text)."""
        if not self.polynomials:
            return "Q"
        return self.polynomials[0].field

    def facts(self) -> dict:
        """What ``eliminate --robot`` prints: the field, each polynomial's degree, terms and
        factors, its norm; the full polynomials under ``derived`` (JSON only).

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import RPR3
        >>> fp = field_projection(RPR3, "serial-singularity")
        >>> f = fp.facts()
        >>> f["over"].split(",")[0], f["polynomial 1"]["degree"], f["polynomial 2"]["degree"]
        ('Q(b3y)', 6, 2)
        """
        out: dict = {"over": self.field}
        many = len(self.polynomials) > 1
        for i, p in enumerate(self.polynomials, 1):
            key = f"polynomial {i}" if many else "polynomial"
            out[key] = p.facts()
            if p.has_h:
                out[f"norm over Q{f' {i}' if many else ''}"] = p.norm_facts()
        el = self.elimination
        out["elimination"] = {"variables": ", ".join(map(str, el.variables)),
                              "eliminated": ", ".join(map(str, el.eliminated)),
                              "engine": el.engine, "method": el.method,
                              "seconds": round(el.seconds, 3), "cached": el.cached}
        return out

    def as_dict(self) -> dict:
        """JSON-able: the polynomials (:meth:`FieldPolynomial.as_dict`) and the elimination.

        Examples
        --------
        >>> from orthoglide_cas.mechanisms import RPR3
        >>> d = field_projection(RPR3, "serial-singularity").as_dict()
        >>> d["field"].split(",")[0], len(d["polynomials"]), d["minimal_polynomials"]
        ('Q(b3y)', 2, ['806560000*b3y**2 - 208982941167'])
        """
        return {"name": self.name, "robot": self.mechanism, "field": self.field,
                "polynomials": [p.as_dict() for p in self.polynomials],
                "minimal_polynomials": [sp.sstr(m) for m in self.minimal_polynomials],
                "elimination": self.elimination.as_dict()}


def field_projection(mech: Mechanism, name: str, *, engine: str = "auto",
                     cache=None) -> FieldProjection:
    """A singularity projection of ``mech`` over its field (``over="field"``), presented.

    Parameters
    ----------
    mech : Mechanism
    name : {"joint-singularity", "pose-singularity", "serial-singularity"}
    engine, cache : see :func:`orthoglide_cas.algebra.elimination.eliminate`

    Returns
    -------
    FieldProjection
        The projection's generators reduced modulo the field's minimal polynomial.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import RPR3
    >>> fp = field_projection(RPR3, "pose-singularity")
    >>> [(p.degree, p.terms, p.has_h) for p in fp.polynomials]
    [(3, 18, True), (2, 3, False)]
    """
    from orthoglide_cas.kinematics.singularity import mechanism_projection

    el = mechanism_projection(mech, name, over="field", engine=engine, cache=cache)
    return FieldProjection.from_elimination(mech, name, el)


_MEMO: dict = {}


def _memo_key(mech: Mechanism, *extra) -> tuple:
    return (mech.structure_key, tuple((k, str(v)) for k, v in mech.params.items()), *extra)


def joint_singularity(mech: Mechanism, *, engine: str = "auto", cache=True) -> FieldProjection:
    """The joint-space singularity polynomial(s) over the field, computed once per mechanism
    (in this process; across processes through the elimination's disk cache).

    The 3-RPR's: one polynomial of degree 24 in ``(rho1, rho2, rho3)`` (even in each), 907
    terms ``P0 + b3y P1``, irreducible over ℚ(b3y); its norm has degree 48, 2925 terms and is
    irreducible over ℚ (``tests/analysis/test_assembly_modes.py`` and ``benchmarks/bench_rpr3.py``).

    Parameters
    ----------
    mech : Mechanism
    engine : str, optional
        The elimination engine (see :func:`orthoglide_cas.algebra.elimination.eliminate`).
    cache : bool, str or Path, optional
        The elimination's disk cache (see :func:`orthoglide_cas.algebra.elimination.eliminate`).

    Returns
    -------
    FieldProjection
        The ``joint-singularity`` projection (:func:`field_projection`), the same object on
        every later call with the same mechanism and engine.

    Examples
    --------
    >>> from orthoglide_cas.mechanisms import ORTHOGLIDE
    >>> js = joint_singularity(ORTHOGLIDE, cache=False)
    >>> js.polynomials[0].degree, js is joint_singularity(ORTHOGLIDE, cache=False)
    (6, True)
    """
    key = _memo_key(mech, "joint-singularity", engine)
    if key not in _MEMO:
        _MEMO[key] = field_projection(mech, "joint-singularity", engine=engine, cache=cache)
    return _MEMO[key]
