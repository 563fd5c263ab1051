#!/usr/bin/env python3
"""Writes the derived problem files of the result suites into problems/extra/.

Near-antipodal cylinders, scaling in N on the root cylinder and the tip cone,
and the middle part with on_surface feasibility. Rerun after changing a
default part; the files are committed so no run depends on this script.
"""
import json
import math
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
PROBLEMS = ROOT / "problems"
EXTRA = PROBLEMS / "extra"


def load(name):
    return json.loads((PROBLEMS / f"{name}.json").read_text())


def write(name, problem):
    # The paper states alpha for its three parts only: a variant drops the
    # part's solver options, so NN/SA takes eq. 14 for the new geometry.
    problem = {k: v for k, v in problem.items() if k != "options"}
    EXTRA.mkdir(exist_ok=True)
    (EXTRA / f"{name}.json").write_text(json.dumps(problem, indent=2) + "\n")


def main():
    root = load("root")
    r = root["solid"]["radius"]
    for frac in (0.5, 0.8, 0.9, 0.95, 0.99):
        theta = frac * math.pi
        p = dict(root)
        p["name"] = f"cylinder-dtheta{frac:.2f}pi"
        p["goal"] = [r * math.cos(theta), r * math.sin(theta), 1.5]
        write(p["name"], p)
    for part in ("root", "tip"):
        base = load(part)
        for n in (10, 100, 1000, 10000):
            p = dict(base)
            p["name"] = f"{part}-N{n}"
            p["waypoints"] = n
            write(p["name"], p)
    # A blunt (flatback) trailing edge 0.3 m thick: the optimum puts
    # footprints on the edge plane instead of stepping through a thin edge.
    flat = load("middle")
    flat["name"] = "middle-flatback"
    s = flat["solid"]
    s["pressure_drop"] = 0.3
    half, sag = s["chord"] / 2, s["pressure_sag"]
    r2 = (half * half + sag * sag) / (2 * sag)
    y2 = -s["pressure_drop"] + sag - r2
    flat["goal"][1] = y2 + math.sqrt(r2 * r2 - flat["goal"][0] ** 2)
    flat["waypoints"] = 19  # ceil(L / 0.15) + 1 with L ~ 2.56 m
    write(flat["name"], flat)
    middle = load("middle")
    middle["name"] = "middle-on_surface"
    middle["feasibility"] = "on_surface"
    write(middle["name"], middle)


if __name__ == "__main__":
    main()
