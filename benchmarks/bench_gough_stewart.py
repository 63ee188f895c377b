"""The Gough–Stewart DKP: msolve's raw real solving against the certified ``dkp_poses``.

Two parts.

1. For a few random rational 6-6 geometries (non-planar, seeded) at the leg lengths of a random
   rational pose: msolve's real solving alone (``isolate(..., verify=False)``: msolve's own
   wall time and the call's) against :func:`orthoglide_cas.mechanisms.gough_stewart.dkp_poses`
   (the same msolve run, then Krawczyk on every box and the exact checks of the
   parametrization), the ratio, and the real / complex counts (solutions in ``(p, q)``; poses
   are half of them).
2. A search for a geometry with many real assembly modes: random geometries and poses
   (``verify=False`` for speed), then small random moves of the best one (hill climbing on the
   number of real solutions), for ``--search-seconds``; the best is re-solved with
   ``dkp_poses`` and its count reported certified.

Run ``python3 benchmarks/bench_gough_stewart.py [--geometries N] [--repeat R]
[--search-seconds S] [--seed K]``.
"""

from __future__ import annotations

import argparse
import random
import statistics
import time

import sympy as sp

from orthoglide_cas.algebra.real_isolation import isolate
from orthoglide_cas.mechanisms.gough_stewart import dkp_poses, leg_lengths, make_gough_stewart


def _rational(rng: random.Random, lo: float, hi: float, den: int = 8) -> sp.Rational:
    return sp.Rational(rng.randint(int(lo * den), int(hi * den)), den)


def random_geometry(rng: random.Random):
    """Six base points (radius ≤ 500 mm, |z| ≤ 40) and six platform points (≤ 300, |z| ≤ 30)."""
    base = [(_rational(rng, -500, 500), _rational(rng, -500, 500), _rational(rng, -40, 40))
            for _ in range(6)]
    platform = [(_rational(rng, -300, 300), _rational(rng, -300, 300),
                 _rational(rng, -30, 30)) for _ in range(6)]
    return base, platform


def random_pose(rng: random.Random) -> list[sp.Rational]:
    """A rational pose: position above the base, a rational unit quaternion."""
    u = [sp.Rational(rng.randint(-6, 6), 10) for _ in range(3)]
    s = 1 + sum(t**2 for t in u)
    q = [(2 - s) / s, *(2 * t / s for t in u)]
    return [_rational(rng, -80, 80), _rational(rng, -80, 80), _rational(rng, 300, 500), *q]


def system(mech, lengths) -> list:
    values = dict(zip(mech.joints, lengths, strict=True))
    return [sp.expand(f.xreplace(values)) for f in mech.F] + list(mech.R)


def compare(geometries: int, repeat: int, seed: int) -> list[dict]:
    rows = []
    for g in range(geometries):
        rng = random.Random(seed + g)
        base, platform = random_geometry(rng)
        mech = make_gough_stewart(base, platform, name=f"gs{g}")
        lengths = leg_lengths(mech, random_pose(rng), exact=True)
        polys = system(mech, lengths)
        raw_t, ms_t, cert_t = [], [], []
        for _ in range(repeat):
            start = time.perf_counter()
            raw = isolate(polys, mech.pose, verify=False)
            raw_t.append(time.perf_counter() - start)
            ms_t.append(raw.msolve_seconds)
            start = time.perf_counter()
            poses = dkp_poses(mech, lengths)
            cert_t.append(time.perf_counter() - start)
        sols = poses.solutions
        rows.append({"geometry": g, "msolve": statistics.median(ms_t),
                     "raw": statistics.median(raw_t), "certified": statistics.median(cert_t),
                     "real": len(raw), "certified_real": sum(sols.certified),
                     "poses": len(poses), "complex": sols.complex_count,
                     "complete": poses.complete})
    return rows


def _perturb(rng: random.Random, geometry, pose, step: float):
    base, platform = geometry
    move = [(p[0] + _rational(rng, -step, step), p[1] + _rational(rng, -step, step),
             p[2] + _rational(rng, -step / 4, step / 4)) for p in base]
    plat = [(p[0] + _rational(rng, -step, step), p[1] + _rational(rng, -step, step),
             p[2] + _rational(rng, -step / 4, step / 4)) for p in platform]
    u = [sp.Rational(rng.randint(-6, 6), 10) for _ in range(3)]
    s = 1 + sum(t**2 for t in u)
    q = [(2 - s) / s, *(2 * t / s for t in u)]
    new_pose = [pose[0] + _rational(rng, -step, step), pose[1] + _rational(rng, -step, step),
                pose[2] + _rational(rng, -step, step), *q] if rng.random() < 0.5 else pose
    return (move, plat), new_pose


def _count(geometry, pose) -> int | None:
    try:
        mech = make_gough_stewart(*geometry, name="search")
        lengths = leg_lengths(mech, pose, exact=True)
        return len(isolate(system(mech, lengths), mech.pose, verify=False, timeout=30))
    except Exception:  # noqa: BLE001 - a degenerate draw (singular home, a timeout): skip it
        return None


def search(seconds: float, seed: int) -> dict:
    rng = random.Random(10_000 + seed)
    start = time.monotonic()
    best, tried, counts = None, 0, []
    while time.monotonic() - start < seconds / 2:
        geometry, pose = random_geometry(rng), random_pose(rng)
        n = _count(geometry, pose)
        tried += 1
        if n is not None:
            counts.append(n)
            if best is None or n > best[0]:
                best = (n, geometry, pose)
    random_best = best[0] if best else None
    climbs = 0
    while best is not None and time.monotonic() - start < seconds:
        geometry, pose = _perturb(rng, best[1], best[2], step=rng.choice([2, 10, 40]))
        n = _count(geometry, pose)
        climbs += 1
        if n is not None and n >= best[0]:
            best = (n, geometry, pose)
    if best is None:
        return {"tried": tried}
    mech = make_gough_stewart(*best[1], name="best")
    poses = dkp_poses(mech, leg_lengths(mech, best[2], exact=True))
    hist = {k: counts.count(k) for k in sorted(set(counts))}
    return {"tried": tried, "climbs": climbs, "random_best": random_best,
            "histogram": hist, "best_real": len(poses.solutions),
            "best_poses": len(poses), "best_complete": poses.complete,
            "best_certified": sum(poses.solutions.certified)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--geometries", type=int, default=4)
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--search-seconds", type=float, default=180.0)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    rows = compare(args.geometries, args.repeat, args.seed)
    print("| geometry | msolve (s) | raw isolate (s) | dkp_poses (s) | ratio | real (p, q) "
          "| certified | poses | complex | complete |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['geometry']} | {r['msolve']:.2f} | {r['raw']:.2f} | {r['certified']:.2f} "
              f"| {r['certified'] / r['raw']:.2f} | {r['real']} | {r['certified_real']} "
              f"| {r['poses']} | {r['complex']} | {r['complete']} |")
    if args.search_seconds > 0:
        found = search(args.search_seconds, args.seed)
        print(f"\nsearch ({args.search_seconds:g} s): {found}")


if __name__ == "__main__":
    main()
