"""The searches on the shared subdivision behind the certified extrema and means of Eq. 15.

Branch and bound for ``max_t key(t)`` (:func:`_max_search`) and adaptive rigorous quadrature
of a Taylor form over [0, T] (:func:`_integral_search`) on a :class:`~._taylor._Tree` -- the
Orthoglide's (:mod:`._extrema`) or any mechanism's (:mod:`._mechanism_extrema`) -- and the
bounds of a square root (:func:`_sqrt_bounds`).
"""

from __future__ import annotations

import heapq
import math

from flint import arb

from orthoglide_cas.algebra.balls import bounds, lower, upper
from orthoglide_cas.certify._taylor import _UNDEFINED_DEPTH, _Node, _Tree


def _max_search(tree: _Tree, key: str, width: float):
    """Branch and bound for max_t key(t) with key > 0; returns (lower, upper, status, t)."""
    best, best_t = -math.inf, None

    def visit(nodes, into):
        nonlocal best, best_t
        for node in nodes:
            v = node.value_at_mid(key)
            if v is not None and lower(v) > best:
                best, best_t = lower(v), node.mid
            into.append(node)

    active: list[_Node] = []
    visit(tree.roots, active)
    factor = (1 + width) ** 2
    while True:
        nxt, refined = [], False
        for node in active:
            if node.enclosure(key) is not None:
                nxt.append(node)
                continue
            if node.depth >= _UNDEFINED_DEPTH or tree.exhausted:
                return best, math.inf, "undefined", (node.a, node.b)
            refined = True
            visit(tree.split(node), nxt)
        active = nxt
        if refined:
            continue
        encs = [upper(node.enclosure(key)) for node in active]
        top = max(encs)
        if top <= best * factor and best > 0:
            return best, top, "ok", best_t
        if tree.exhausted:
            return best, top, "budget", best_t
        nxt = []
        for node, hi in zip(active, encs, strict=True):
            if hi < best:
                continue
            if hi <= best * factor:
                nxt.append(node)
                continue
            visit(tree.split(node), nxt)
        active = nxt


def _integral_search(tree: _Tree, key: str, width: float):
    """Adaptive rigorous quadrature of key over [0, T]; returns (lower, upper, status)."""
    heap = []
    pending = list(tree.roots)
    radius, middle = 0.0, 0.0  # float running sums, only to steer the greedy splitting
    splits = 0
    while True:
        while pending:
            node = pending.pop()
            w = node.integral(key)
            if w is None:
                if node.depth >= _UNDEFINED_DEPTH or tree.exhausted:
                    return -math.inf, math.inf, (node.a, node.b)
                pending.extend(tree.split(node))
                continue
            rad = upper(w.rad())
            radius += rad
            middle += float(w.mid())
            heapq.heappush(heap, (-rad, id(node), node, w))
        if 2 * radius <= 0.9 * width * middle or tree.exhausted:
            total = arb(0)
            for *_, w in heap:
                total = total + w
            lo, hi = bounds(total)
            if lo > 0 and hi - lo <= width * lo:
                return lo, hi, "ok"
            if tree.exhausted:
                return lo, hi, "budget"
        # greedy: split the piece with the widest enclosure; re-sum now and then, since the
        # running float sum loses the small radii after the huge first ones are removed
        splits += 1
        if splits % 32 == 0:
            radius = math.fsum(-entry[0] for entry in heap)
            middle = math.fsum(float(entry[3].mid()) for entry in heap)
        rad, _, node, w = heapq.heappop(heap)
        radius += rad
        middle -= float(w.mid())
        pending.extend(tree.split(node))


def _sqrt_bounds(lo: float, hi: float) -> tuple[float, float]:
    a = lower(arb(max(lo, 0.0)).sqrt()) if lo > 0 else 0.0
    b = upper(arb(hi).sqrt()) if math.isfinite(hi) else math.inf
    return a, b

