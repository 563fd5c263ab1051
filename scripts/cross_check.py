#!/usr/bin/env python3
"""Cross-checks the constrained backends against each other on random parts.

Families (fixed seed): thin elliptic cones and cambered middle segments, each
with "outside" and "on_surface" feasibility; start and goal on the surface.
Prints, per backend, the cases where it failed or is more than 1e-8 relative
above the best feasible converged energy of all backends. Run from the
repository root after building: scripts/cross_check.py [COUNT] [SEED] [off],
where "off" turns the shared cut search and discrete start off; XC_SET
(space-separated KEY=VALUE) adds --set options to the solvers they name
(search.* keys to every backend);
XC_DIR (default /tmp/xc) is where the problem files are written; XC_BIN
(default build/apps/bladepath) is the binary that solves them; XC_OUT (optional)
names a JSON file that gets every run's energy, status and iterations, keyed by
problem and backend, for comparing two builds (scripts/compare_cross_check.py).
"""
import json, math, os, random, subprocess, sys

COUNT = int(sys.argv[1]) if len(sys.argv) > 1 else 20
SEED = int(sys.argv[2]) if len(sys.argv) > 2 else 1
OFF = len(sys.argv) > 3 and sys.argv[3] == "off"
SOLVERS = ("ipopt", "ceres")
rng = random.Random(SEED)
XC_DIR = os.environ.get("XC_DIR", "/tmp/xc")
os.makedirs(XC_DIR, exist_ok=True)
XC_BIN = os.environ.get("XC_BIN", "build/apps/bladepath")


def cone():
    a = rng.uniform(0.3, 1.0); b = rng.uniform(0.05, 0.3); H = rng.uniform(4, 8)
    z0 = rng.uniform(0.1, 1.0); z1 = rng.uniform(2.0, 3.4)
    f0 = rng.uniform(-math.pi, math.pi); f1 = f0 + rng.uniform(0.5, 3.0)
    def pt(phi, z):
        s = 1 - z / H
        return [a * s * math.cos(phi), b * s * math.sin(phi), z]
    solid = {"type": "elliptic_cone", "semi_axis_a": a, "semi_axis_b": b,
             "apex_z": H, "z_min": 0.0, "z_max": 3.5}
    return solid, pt(f0, z0), pt(f1, z1)


def middle():
    c = rng.uniform(1.5, 2.5); rise = rng.uniform(0.15, 0.35)
    drop = rng.uniform(0.05, 0.35); sag = rng.uniform(0.02, min(0.08, drop + rise - 0.01))
    h = c / 2
    r1 = (h * h + rise * rise) / (2 * rise); y1 = rise - r1
    r2 = (h * h + sag * sag) / (2 * sag); y2 = -drop + sag - r2
    def suction(x, z): return [x, y1 + math.sqrt(r1 * r1 - x * x), z]
    def pressure(x, z): return [x, y2 + math.sqrt(r2 * r2 - x * x), z]
    solid = {"type": "cambered_segment", "chord": c, "suction_rise": rise,
             "pressure_drop": drop, "pressure_sag": sag, "z_min": 0.0, "z_max": 3.0}
    s = suction(rng.uniform(-0.8, 0.8) * h, rng.uniform(0.3, 1.2))
    g = pressure(rng.uniform(-0.8, 0.8) * h, rng.uniform(1.8, 2.7))
    return solid, s, g


worse = {s: [] for s in SOLVERS}
runs = {}
cases = 0
for family in (cone, middle):
    for k in range(COUNT):
        solid, start, goal = family()
        n = rng.choice([10, 18, 30, 40])
        for mode in ("outside", "on_surface"):
            name = f"{family.__name__}{k}-{mode}"
            p = {"name": name, "solid": solid, "start": start, "goal": goal,
                 "waypoints": n, "feasibility": mode}
            path = f"{XC_DIR}/s{SEED}-{name}.json"
            json.dump(p, open(path, "w"))
            e = {}
            for s in SOLVERS:
                extra = [a for kv in os.environ.get("XC_SET", "").split()
                         if kv.startswith((s + ".", "search."))
                         for a in ("--set", kv)]
                if OFF:
                    for key in ("cut_search", "discrete_start"):
                        extra += ["--set", f"search.{key}=false"]
                out = subprocess.run([XC_BIN, "solve", path, "--solver", s] + extra,
                                     capture_output=True, text=True)
                try:
                    r = json.loads(out.stdout)
                    runs[f"s{SEED}-{name}/{s}"] = {
                        "energy": r["energy"], "status": r["status"],
                        "iterations": r["iterations"],
                        "wall_time_ms": r.get("wall_time_ms")}
                    ok = r["max_penetration"] <= 1e-9 and r["status"] == "converged"
                    if mode == "on_surface":
                        ok = ok and r.get("max_surface_gap", 0.0) <= 1e-9
                    e[s] = r["energy"] if ok else math.inf
                except Exception:
                    e[s] = math.inf
            best = min(e.values()); cases += 1
            for s in SOLVERS:
                if e[s] > best * (1 + 1e-8):
                    worse[s].append((name, "failed" if math.isinf(e[s]) else (e[s] - best) / best))
if os.environ.get("XC_OUT"):
    with open(os.environ["XC_OUT"], "w") as f:
        json.dump(runs, f, indent=1, sort_keys=True)
print(cases, "cases;", {s: len(v) for s, v in worse.items()})
for s, v in worse.items():
    for item in v:
        print(s, *item)
