#!/usr/bin/env python3
"""Estimate: the least chord depth of a step across IEA-15's blunt trailing
edge (docs/robot.md, "Where no plan exists"), default robot.

The section near the edge is taken flat: the trailing-edge segment of height
gap, and the two sides leaving its corners as straight lines at the corners'
interior angles (TrailingEdgeCornersOf, problems/blade/blade_curvature.h, at
one station). A footprint on a side at d from its corner, lifted h, deviates
by max(h, distance to the section of its rim points beyond the corner), as
FootDeviation does on flat faces; d_min(h) by bisection. The sides'
curvature is left out. Prints per station the least depth over lifts h in
[0, 0.95 t] of the chord between the two sides' footprints at d_min(h).
Usage: python3 scripts/robot_te_wedge_estimate.py
"""
import itertools
import math

R, T = 0.05, 0.002  # foot_radius, foot_tolerance
# s: (gap m, interior angles in degrees), TrailingEdgeCornersOf(loft, s, s).
STATIONS = {
    0.50: (0.0601448, 79.671, 101.57),
    0.53: (0.0509823, 80.6799, 102.342),
    0.55: (0.0484819, 80.7543, 102.337),
    0.56: (0.0460682, 80.7987, 102.246),
    0.57: (0.0430356, 80.8598, 102.121),
    0.58: (0.0396854, 80.9307, 101.975),
    0.59: (0.0362948, 81.0047, 101.822),
    0.60: (0.0331236, 81.0752, 101.677),
}


def seg_dist(p, a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    u = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)
    u = max(0.0, min(1.0, u))
    return math.hypot(p[0] - a[0] - u * dx, p[1] - a[1] - u * dy)


def section(gap, theta_a, theta_b):
    """Segment x = 0 from B = (0, -gap/2) to A = (0, gap/2), solid at x < 0."""
    A, B = (0.0, gap / 2), (0.0, -gap / 2)
    a, b = math.radians(theta_a), math.radians(theta_b)
    ua = (-math.sin(a), -math.cos(a))  # side from A, theta_a from A->B
    ub = (-math.sin(b), math.cos(b))  # side from B, theta_b from B->A
    SA = (A[0] + 2 * ua[0], A[1] + 2 * ua[1])
    SB = (B[0] + 2 * ub[0], B[1] + 2 * ub[1])
    poly = [SA, A, B, SB]
    segs = [(poly[i], poly[(i + 1) % 4]) for i in range(4)]

    def inside(p):
        s = [(q[0] - o[0]) * (p[1] - o[1]) - (q[1] - o[1]) * (p[0] - o[0])
             for o, q in segs]
        return all(v > 0 for v in s) or all(v < 0 for v in s)

    def dist(p):
        return min(seg_dist(p, *s) for s in segs)

    def foot(corner, u, d, h):
        n = (u[1], -u[0])
        p = (corner[0] + d * u[0], corner[1] + d * u[1])
        if inside((p[0] + 1e-7 * n[0], p[1] + 1e-7 * n[1])):
            n = (-n[0], -n[1])
        dev = h
        for k in range(201):  # rim and diameter points beyond the corner
            rho = -R + 2 * R * k / 200
            if rho < -d:
                dev = max(dev, dist((p[0] + rho * u[0] + h * n[0],
                                     p[1] + rho * u[1] + h * n[1])))
        return (p[0] + h * n[0], p[1] + h * n[1]), dev

    def depth(p, q):
        best = 0.0
        for k in range(1, 2000):
            s = k / 2000
            x = (p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1]))
            if inside(x):
                best = max(best, dist(x))
        return best

    return (lambda d, h: foot(A, ua, d, h)), (lambda d, h: foot(B, ub, d, h)), depth


def d_min(foot, h):
    lo, hi = 0.0, R
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if foot(mid, h)[1] > T else (lo, mid)
    return hi


print("| s | gap (m) | angles (deg) | d_min (m) | least depth (m) |")
print("|---|---|---|---|---|")
for s, (gap, tb, ta) in STATIONS.items():
    fa, fb, depth = section(gap, ta, tb)
    lifts = [0.95 * T * k / 4 for k in range(5)]
    least = min(depth(fa(d_min(fa, ha), ha)[0], fb(d_min(fb, hb), hb)[0])
                for ha, hb in itertools.product(lifts, lifts))
    print(f"| {s:.2f} | {gap:.4f} | {ta:.2f}, {tb:.2f} | "
          f"{d_min(fa, 0):.5f}, {d_min(fb, 0):.5f} | {least:.5f} |")
