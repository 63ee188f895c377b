"""Scheduling a lowered program for the C batch loop.

Exact rewrites and a loop structure for a :class:`~orthoglide_cas.codegen.Program`, used by the
C target (a numpy target gains nothing from them: there a division costs what a
multiplication does, and every operation is already a loop of its own):

* :func:`batch_reciprocals` -- Montgomery's batch inversion.  Reciprocals whose denominators
  are available at the same *level* (:func:`levels`) share one division: the product of the
  denominators is inverted once, and each reciprocal is that inverse times the product of the
  others, from a balanced tree (``3(k - 1)`` multiplications for ``k`` denominators).  The
  divider is the slowest unit of the loop: on the benchmark machine a division costs the
  throughput of about six multiplications.
* :func:`hoist_by_level` -- sums and products reassociated so that their operands of lower
  level are combined first, in steps of that level: the work moves to the earlier phase
  loops, which wait on their square roots anyway, and fewer values pass between loops.
* :func:`phases` -- the loop body cut into phase loops.  A square root or a division has a
  latency of 15-25 cycles, and the Eq. 15 body chains three of them (IKP root, leg
  reciprocals, Eq. 15 root) through a hundred other operations: one iteration is longer than
  the out-of-order window, and a single loop waits on latency.  A phase ends at a level of
  roots and divisions, and again every :data:`SPAN` cycles of dependency chain (the
  :data:`LATENCY` model); the C batch function runs each phase as its own loop over a block
  of samples and passes the values later phases need through small arrays (a value that is
  one operation on the inputs is computed again instead).  An interface angle's ``cos`` and
  ``sin`` (:mod:`._interface`) count as a root: calls of the math library, they get a loop
  of their own (the only one they keep from vectorising) and are stored, not called again.
* :func:`checks_show_in_outputs` -- when a failed check and a non-finite input always make
  an output NaN or infinite, the phase loops need not test the inputs, the radicands and the
  denominators: a block whose outputs are all finite passed every check (its samples' codes
  are 0), and the samples of any other block are run again through the scalar function.

docs/benchmarks.md has what each of these gains on the projection.

Examples
--------
>>> from orthoglide_cas.codegen import program, operation_counts
>>> prog = program("projection", "fixed")
>>> operation_counts(prog)["div"], operation_counts(batch_reciprocals(prog))["div"]
(4, 1)
>>> max(levels(batch_reciprocals(prog)).values())
3
"""

from __future__ import annotations

import dataclasses
import heapq

import sympy as sp

from orthoglide_cas.codegen._lowering import _ELEMENTARY, _count, _free
from orthoglide_cas.codegen._program import Program, Step

__all__ = ["batch_reciprocals", "hoist_by_level", "levels", "phases", "Phase",
           "checks_show_in_outputs"]

_COSTLY = ("sqrt", "reciprocal")


def _costly(step: Step) -> bool:
    """A square root, a reciprocal, or an interface angle's ``cos``/``sin`` (a call of the
    math library: a level of its own, so that its loop is the only one not vectorised, and
    stored for later loops rather than computed again)."""
    return step.kind in _COSTLY or isinstance(step.expr, _ELEMENTARY)


def levels(prog: Program) -> dict[sp.Symbol, int]:
    """Square roots and divisions on the longest dependency path of each step's value.

    Inputs and parameters are at level 0; a ``sqrt`` or ``reciprocal`` step is one level above
    its argument; any other step is at the level of its deepest argument.

    Parameters
    ----------
    prog : Program
        A straight-line program (:func:`~orthoglide_cas.codegen.program`).

    Returns
    -------
    dict
        Each input, parameter and step symbol → its level (an int, 0 for the inputs).

    Examples
    --------
    >>> from orthoglide_cas.codegen import program
    >>> lv = levels(program("ikp", "fixed"))
    >>> lv[sp.Symbol("rad0", real=True)], lv[sp.Symbol("sq0", real=True)]
    (0, 1)
    """
    level: dict[sp.Symbol, int] = {}
    for step in prog.steps:
        deps = [level.get(s, 0) for s in _free(step.expr)]
        level[step.symbol] = max(deps, default=0) + (1 if _costly(step) else 0)
    return level


def _ordered(steps: list[Step], priority: dict[sp.Symbol, float]) -> list[Step]:
    """A dependency order of ``steps``, as close to ``priority`` order as the dependencies allow."""
    by_symbol = {s.symbol: s for s in steps}
    waiting = {s.symbol: {d for d in _free(s.expr) if d in by_symbol} for s in steps}
    users: dict[sp.Symbol, list[sp.Symbol]] = {s: [] for s in by_symbol}
    for sym, deps in waiting.items():
        for d in deps:
            users[d].append(sym)
    ready = [(priority[s], s.name, s) for s, deps in waiting.items() if not deps]
    heapq.heapify(ready)
    out = []
    while ready:
        _, _, sym = heapq.heappop(ready)
        out.append(by_symbol[sym])
        for u in users[sym]:
            waiting[u].discard(sym)
            if not waiting[u]:
                heapq.heappush(ready, (priority[u], u.name, u))
    if len(out) != len(steps):
        raise RuntimeError("the program's steps have a dependency cycle")
    return out


def _product_tree(items: list, block: list[Step], names):
    """A balanced product tree of ``items``: ``(value, None)`` leaves, ``(symbol, (l, r))``
    nodes, each node's product appended to ``block``."""
    if len(items) == 1:
        return items[0], None
    half = len(items) // 2
    left = _product_tree(items[:half], block, names)
    right = _product_tree(items[half:], block, names)
    sym = next(names)
    block.append(Step(sym, left[0] * right[0], "cse"))
    return sym, (left, right)


def _spread(node, inverse, target: dict, block: list[Step], names, raw: dict) -> None:
    """Append the steps of the leaves' reciprocals below ``node``, given ``1/value(node)``:
    ``1/l = (1/(l r)) r`` for each child ``l`` with sibling ``r``.  A sibling leaf that is a
    guarded denominator enters as the denominator itself (``raw``): the two are the same
    number wherever the guard passed, and where it did not the inverse is already infinite;
    the later loops then need the denominators (which they need anyway), not both."""
    value, children = node
    if children is None:
        block.append(Step(target[value], inverse, "cse"))
        return
    left, right = children
    for child, other in ((left, right), (right, left)):
        factor = raw.get(other[0], other[0]) if other[1] is None else other[0]
        if child[1] is None:
            _spread(child, inverse * factor, target, block, names, raw)
        else:
            sym = next(names)
            block.append(Step(sym, inverse * factor, "cse"))
            _spread(child, sym, target, block, names, raw)


def batch_reciprocals(prog: Program) -> Program:
    """``prog`` with the reciprocals of each level sharing one division (Montgomery's trick).

    The reciprocal steps keep their names (``inv_k``), so the rest of the program and the
    checks (which test the guarded denominators) are unchanged.  The product that is inverted
    is that of the guarded denominators (``ZeroIfBelow``), the spreading multiplies by the
    denominators themselves (see :func:`_spread`).  A zero or
    near-zero denominator makes the shared inverse infinite and every reciprocal of its group
    inf or NaN; the status code reports it as before.

    Parameters
    ----------
    prog : Program
        A lowered program (:func:`lower`).

    Returns
    -------
    Program
        ``prog`` itself when no level has two reciprocals, else a copy with each level's
        reciprocals computed from one shared division.

    Examples
    --------
    >>> from orthoglide_cas.codegen import program
    >>> prog = batch_reciprocals(program("projection", "fixed"))
    >>> [s.symbol.name for s in prog.steps if s.kind == "reciprocal"]
    ['rinv2']
    """
    level = levels(prog)
    groups: dict[int, list[Step]] = {}
    for step in prog.steps:
        if step.kind == "reciprocal":
            groups.setdefault(level[step.symbol], []).append(step)
    if all(len(g) < 2 for g in groups.values()):
        return prog
    position = {s.symbol: float(i) for i, s in enumerate(prog.steps)}
    raw = {s.symbol: s.expr.pairs()[0] for s in prog.steps if s.kind == "guard"}
    replaced: set[sp.Symbol] = set()
    new: list[Step] = []
    names = iter(sp.numbered_symbols("pr", cls=sp.Symbol, real=True))
    for lvl, group in sorted(groups.items()):
        if len(group) < 2:
            continue
        dens = [1 / s.expr for s in group]  # a reciprocal step is 1/den
        block: list[Step] = []
        tree = _product_tree(dens, block, names)
        top = sp.Symbol(f"rinv{lvl}", real=True)
        block.append(Step(top, 1 / tree[0], "reciprocal"))
        _spread(tree, top, {d: s.symbol for d, s in zip(dens, group, strict=True)}, block, names,
                raw)
        after = max((position[d] for d in dens if d in position), default=-1.0)
        for i, step in enumerate(block):
            position[step.symbol] = after + (i + 1) / (len(block) + 1)
        new += block
        replaced |= {s.symbol for s in group}
    steps = [s for s in prog.steps if s.symbol not in replaced] + new
    return dataclasses.replace(prog, steps=tuple(_ordered(steps, position)))


class Phase:
    """One loop of a split batch body: the steps computed in it (first those of earlier
    phases that it computes again from the inputs), the outputs written in it, the checks
    tested in it, the values it reads from earlier phases and those it passes on."""

    def __init__(self, index: int):
        self.index = index
        self.steps: list[Step] = []
        self.outputs: list[int] = []
        self.checks: list[tuple[sp.Symbol, int]] = []
        self.loads: list[sp.Symbol] = []
        self.stores: list[sp.Symbol] = []

    def __repr__(self) -> str:
        return (f"Phase({self.index}: {len(self.steps)} steps, loads {len(self.loads)}, "
                f"stores {len(self.stores)}, outputs {self.outputs})")


#: Cycles of dependency chain after which a phase loop is cut again (see :func:`phases`).
SPAN = 30.0

#: Latency model (cycles) of one operation: additions and multiplications, a division, a
#: square root -- typical of current x86 cores (Zen, Skylake: 3-4, 13-15, 15-21).
LATENCY = {"add": 3.0, "mul": 3.0, "div": 13.0, "sqrt": 20.0}
#: ... and of a call of ``cos``, ``sin`` or ``atan2`` (glibc: some tens of cycles).
TRIG_LATENCY = 40.0


def _latency(e, ready) -> float:
    """When ``e`` is ready, in cycles, given when its symbols are (``ready(symbol)``).

    Sums and products are evaluated as chains, the earliest operands first.

    Examples
    --------
    >>> x, y = sp.symbols("x y")
    >>> _latency(sp.sqrt(x * y + 1), lambda s: 0.0)
    26.0
    """
    if not isinstance(e, sp.Basic) or e.is_Number:
        return 0.0
    if e.is_Symbol:
        return ready(e)
    if isinstance(e, _ELEMENTARY):
        return max(_latency(a, ready) for a in e.args) + TRIG_LATENCY
    if e.is_Pow:
        base = _latency(e.base, ready)
        if e.exp == sp.Rational(1, 2):
            return base + LATENCY["sqrt"]
        if e.exp == -1:
            return base + LATENCY["div"]
        n = int(e.exp)
        return base + LATENCY["mul"] * (n.bit_length() - 1 + bin(n).count("1") - 1)
    op = LATENCY["add"] if e.is_Add else LATENCY["mul"]
    times = sorted(_latency(a, ready) for a in e.args)
    t = times[0]
    for u in times[1:]:
        t = max(t, u) + op
    return t


#: A value of an earlier phase that is one operation on the inputs (``y*y``) is computed again
#: where it is needed rather than stored and loaded: the input is loaded in the phase anyway or
#: costs one load, against a store and a load.
REMATERIALISE = 1


def _cost(expr) -> int:
    acc = {"mul": 0, "add": 0, "div": 0, "sqrt": 0}
    _count(expr, acc)
    return sum(acc.values())


def phases(prog: Program) -> list[Phase]:
    """Split ``prog`` into phase loops by :func:`levels` (see the module docstring).

    Parameters
    ----------
    prog : Program
        A straight-line program (:func:`~orthoglide_cas.codegen.program`).

    Returns
    -------
    list of Phase
        The loops of the split batch body, in order: each with its ``steps``, the
        ``outputs`` and ``checks`` it writes and tests, and the values it ``loads`` from
        earlier phases and ``stores`` for later ones.

    Examples
    --------
    >>> from orthoglide_cas.codegen import program
    >>> [len(p.steps) for p in phases(program("ikp", "fixed"))]
    [9]
    """
    level = levels(prog)
    # a root or division ends the loop of its argument's level; what uses it, the next one
    first = {s.symbol: level[s.symbol] - _costly(s) for s in prog.steps}
    # then a loop whose dependency chain is long is cut every SPAN cycles
    start: dict[sp.Symbol, float] = {}
    finish: dict[sp.Symbol, float] = {}
    for step in prog.steps:
        here = first[step.symbol]

        def ready(sym, here=here):
            return finish[sym] if sym in finish and first[sym] == here else 0.0

        t0 = max((ready(d) for d in _free(step.expr)), default=0.0)
        start[step.symbol] = t0
        finish[step.symbol] = _latency(step.expr, ready)
    key = {sym: (first[sym], int(start[sym] // SPAN)) for sym in first}
    order = {k: i for i, k in enumerate(sorted(set(key.values())))}
    home = {sym: order[k] for sym, k in key.items()}
    out_home = [max((home.get(s, 0) for s in _free(e)), default=0) for e in prog.outputs]
    result = [Phase(p) for p in range(max([0, *home.values(), *out_home]) + 1)]
    for step in prog.steps:
        result[home[step.symbol]].steps.append(step)
    for i, ph in enumerate(out_home):
        result[ph].outputs.append(i)
    for sym, flag in prog.checks:
        result[home.get(sym, 0)].checks.append((sym, flag))
    by_symbol = {s.symbol: s for s in prog.steps}
    inputs = set(prog.spec.inputs) | set(prog.spec.params)
    for ph in result:
        used: list[sp.Symbol] = []
        for e in [s.expr for s in ph.steps] + [prog.outputs[i] for i in ph.outputs]:
            used += sorted(_free(e), key=lambda s: s.name)
        used += [sym for sym, _ in ph.checks]
        again = []
        loads = []
        for sym in dict.fromkeys(used):
            if home.get(sym, ph.index) >= ph.index:
                continue
            step = by_symbol[sym]
            if (not _costly(step) and _cost(step.expr) <= REMATERIALISE
                    and _free(step.expr) <= inputs):
                again.append(step)
            else:
                loads.append(sym)
        ph.steps[:0] = again
        ph.loads = loads
    for ph in result:
        for sym in ph.loads:
            if sym not in result[home[sym]].stores:
                result[home[sym]].stores.append(sym)
    for ph in result:  # drop what only the recomputing phases used
        while True:
            used = set(ph.stores) | {sym for sym, _ in ph.checks}
            for e in [s.expr for s in ph.steps] + [prog.outputs[i] for i in ph.outputs]:
                used |= _free(e)
            keep = [s for s in ph.steps if s.symbol in used]
            if len(keep) == len(ph.steps):
                break
            ph.steps = keep
    return [ph for ph in result if ph.steps or ph.outputs or ph.checks]


def checks_show_in_outputs(prog: Program) -> bool:
    """Whether every failed check and every non-finite input of ``prog`` makes some output NaN
    or infinite.

    A negative radicand makes its root NaN and a guarded denominator below its threshold is
    zero, its reciprocal infinite (or, in a shared inversion, NaN); ``+ - *``, ``sqrt``, the
    guards and reciprocals carry NaN on, and carry an infinity on as an infinity or a NaN,
    except a reciprocal of an infinity, which is zero.  So when every checked value reaches an
    output, no denominator depends on a reciprocal and every input reaches an output along a
    path without a reciprocal, finite outputs prove that every input was finite and every
    check passed: a batch function can test the outputs of a block and compute the codes only
    where one of them is not finite.  (The parameters are tested once per call.)

    Parameters
    ----------
    prog : Program
        A straight-line program (:func:`~orthoglide_cas.codegen.program`).

    Returns
    -------
    bool
        True when finite outputs prove that every check passed and every input was finite.

    Examples
    --------
    >>> from orthoglide_cas.codegen import program
    >>> checks_show_in_outputs(batch_reciprocals(program("projection", "fixed")))
    True
    """
    by_symbol = {s.symbol: s for s in prog.steps}
    reaches: dict[sp.Symbol, set] = {}  # the steps each step's value depends on, and itself

    def deps(sym):
        if sym not in reaches:
            out = {sym}
            if sym in by_symbol:
                for d in _free(by_symbol[sym].expr):
                    out |= deps(d)
            reaches[sym] = out
        return reaches[sym]

    reciprocals = {s.symbol for s in prog.steps if s.kind == "reciprocal"}
    for sym in reciprocals:
        if (deps(sym) - {sym}) & reciprocals:
            return False
    used = set().union(*(deps(d) for e in prog.outputs for d in _free(e)))
    if not all(sym in used for sym, _ in prog.checks):
        return False
    # the values that reach an output along a path without a reciprocal
    carried: set = set()
    todo = [d for e in prog.outputs for d in _free(e)]
    while todo:
        sym = todo.pop()
        if sym in carried:
            continue
        carried.add(sym)
        if sym in by_symbol and by_symbol[sym].kind != "reciprocal":
            todo += _free(by_symbol[sym].expr)
    return set(prog.spec.inputs) <= carried


def hoist_by_level(prog: Program) -> Program:
    """``prog`` with each sum and product reassociated so that its operands of lower
    :func:`levels` are combined first, in a step of their own level.

    ``-b**2 - t11 - t15 + t4*xdd`` with ``b`` after the division (level 2), ``t4`` after the
    leg roots (level 1) and ``t11, t15`` from the inputs (level 0) becomes ``g0 = -t11 - t15``
    (level 0), ``g1 = g0 + t4*xdd`` (level 1) and ``g1 - b**2``: the earlier phase loops do
    the work where the divider has them wait anyway, and pass one value on instead of three.
    Exact in real arithmetic; in floating point only the order of the additions or
    multiplications changes.

    Parameters
    ----------
    prog : Program
        A straight-line program (:func:`~orthoglide_cas.codegen.program`).

    Returns
    -------
    Program
        The same outputs, checks and operation counts, the sums and products reassociated.

    Examples
    --------
    >>> from orthoglide_cas.codegen import program, operation_counts
    >>> prog = batch_reciprocals(program("projection", "fixed"))
    >>> hoisted = hoist_by_level(prog)
    >>> operation_counts(hoisted) == operation_counts(prog)
    True
    """
    level = levels(prog)
    made: dict[sp.Expr, sp.Symbol] = {}
    names = iter(sp.numbered_symbols("g", cls=sp.Symbol, real=True))
    steps: list[Step] = []

    def lvl(e) -> int:
        return max((level.get(s, 0) for s in _free(e)), default=-1)

    def rewrite(e):
        if not isinstance(e, sp.Basic) or e.is_Atom:
            return e
        if e.is_Pow:
            return sp.Pow(rewrite(e.base), e.exp, evaluate=False)
        if not (e.is_Add or e.is_Mul):
            return e
        args = [rewrite(a) for a in e.args]
        top = max(lvl(a) for a in args)
        low = [a for a in args if not a.is_Number and lvl(a) < top]
        if len(low) < 2:
            return e.func(*args, evaluate=False)
        group = rewrite(e.func(*low, evaluate=False))
        if group not in made:
            sym = next(names)
            made[group] = sym
            level[sym] = lvl(group)
            steps.append(Step(sym, group, "cse"))
        rest = [a for a in args if a not in low]
        return e.func(made[group], *rest, evaluate=False)

    for step in prog.steps:
        expr = rewrite(step.expr) if step.kind not in _COSTLY else step.expr
        steps.append(Step(step.symbol, expr, step.kind))
    outputs = tuple(rewrite(e) for e in prog.outputs)
    return dataclasses.replace(prog, steps=tuple(steps), outputs=outputs)
