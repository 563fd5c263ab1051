#!/usr/bin/env python3
"""Writes a windIO blade whose thin airfoil has N points, for timing the reader.

Usage: scripts/windio_big_airfoil.py N DIR [DIGITS]

DIR/blade.yaml is tests/data/windio_minimal.yaml with the airfoil `thin`
replaced by a NACA 0012 outline (closed trailing edge) of N points: the
suction side from x = 1 to 0 and the pressure side back, each at even x
steps, written with DIGITS significant digits (default 9; N = 1e6: 25.9 MB,
in 17 digits 42.6 MB). DIR/problem.json is a blade problem on it for
`bladepath describe` or `solve`.
tests/problems/blade/windio_long_test.cc builds the same outline.
"""
import json
import os
import sys


def naca0012(x):
    if x == 1.0:  # closed: exactly 0, not the sum's rounding
        return 0.0
    return 0.6 * (0.2969 * x ** 0.5 - 0.1260 * x - 0.3516 * x ** 2 +
                  0.2843 * x ** 3 - 0.1036 * x ** 4)


def outline(n):
    upper = n // 2
    lower = n - upper
    xs, ys = [], []
    for i in range(upper):  # x = 1 .. 0
        x = 1.0 - i / (upper - 1)
        xs.append(x)
        ys.append(naca0012(x))
    for j in range(1, lower + 1):  # x = 1/lower .. 1
        x = j / lower
        xs.append(x)
        ys.append(-naca0012(x))
    return xs, ys


def main():
    n, out = int(sys.argv[1]), sys.argv[2]
    digits = int(sys.argv[3]) if len(sys.argv) > 3 else 9
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    with open(os.path.join(root, "tests/data/windio_minimal.yaml")) as f:
        text = f.read()
    xs, ys = outline(n)
    at = text.index("name: thin")
    x0 = text.index("x: [", at)
    x1 = text.index("\n", x0)
    y0 = text.index("y: [", x1)
    y1 = text.index("\n", y0)
    fmt = lambda v: ", ".join("%.*g" % (digits, e) for e in v)
    text = (text[:x0] + "x: [" + fmt(xs) + "]" + text[x1:y0] + "y: [" +
            fmt(ys) + "]" + text[y1:])
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "blade.yaml"), "w") as f:
        f.write(text)
    problem = {
        "name": "big-airfoil",
        "solid": {"type": "windio_blade", "file": "blade.yaml",
                  "span": [0.0, 1.0]},
        "start": {"s": 0.4, "side": "suction", "x_c": 0.5},
        "goal": {"s": 0.9, "side": "suction", "x_c": 0.5},
        "waypoints": 50,
        "feasibility": "on_surface",
    }
    with open(os.path.join(out, "problem.json"), "w") as f:
        json.dump(problem, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
