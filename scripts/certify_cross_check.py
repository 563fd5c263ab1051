#!/usr/bin/env python3
"""Certifies the problems of scripts/cross_check.py and settles the backends.

Run from the repository root after scripts/cross_check.py COUNT SEED with
XC_OUT=FILE (its runs) and XC_DIR (its problem files, default /tmp/xc):
  scripts/certify_cross_check.py FILE [MAX_TIME_S]
FILE "-" certifies every problem file in XC_DIR with no runs to compare;
XC_FILTER (optional) keeps the problems whose name contains it; XC_LOG
(optional) names a file that gets one line per problem (name, status, gap,
nodes, wall_time_ms), for comparing two builds problem by problem.
For every problem: `bladepath certify` with each backend's result as the
upper bound candidate. Prints, per family (cone/middle x mode), how many are
certified within 1e-6 and within 1e-3, then every problem where the two
backends are more than 1e-8 apart, with the proven bound and which backend
is within 1e-6 of it.
"""
import collections, json, os, subprocess, sys

max_time = sys.argv[2] if len(sys.argv) > 2 else "10"
xc_dir = os.environ.get("XC_DIR", "/tmp/xc")
if sys.argv[1] == "-":
    runs = {f[:-5] + "/none": {} for f in os.listdir(xc_dir)
            if f.endswith(".json")}
else:
    runs = json.load(open(sys.argv[1]))
binary = os.environ.get("XC_BIN", "build/apps/bladepath")
problems = sorted({key.split("/")[0] for key in runs
                   if os.environ.get("XC_FILTER", "") in key.split("/")[0]})
log = open(os.environ["XC_LOG"], "w") if os.environ.get("XC_LOG") else None
count = collections.Counter()
within6 = collections.Counter()
within3 = collections.Counter()
disagreements = []
for name in problems:
    family = "".join(c for c in name.split("-", 1)[1] if not c.isdigit())
    out = subprocess.run([binary, "certify", f"{xc_dir}/{name}.json",
                          "--max-time-s", max_time],
                         capture_output=True, text=True)
    cert = json.loads(out.stdout)
    lower = cert["lower_bound"]
    count[family] += 1
    gap = cert["gap"] if cert["gap"] is not None else float("inf")
    within6[family] += gap <= 1e-6
    within3[family] += gap <= 1e-3
    if log:
        print(name, cert["status"], "%.3g" % gap, cert["nodes"],
              "%.1f" % cert["wall_time_ms"], file=log, flush=True)
    e = {s: runs[f"{name}/{s}"]["energy"] for s in ("ipopt", "ceres")
         if f"{name}/{s}" in runs
         and runs[f"{name}/{s}"]["status"] in ("converged", "acceptable")}
    if len(e) == 2 and abs(e["ipopt"] - e["ceres"]) > 1e-8 * min(e.values()):
        right = [s for s, v in e.items() if (v - lower) / v <= 1e-6]
        disagreements.append((name, e["ipopt"], e["ceres"], lower,
                              cert["status"], ",".join(right) or "neither"))
print("| family | problems | certified within 1e-6 | within 1e-3 |")
print("|---|---|---|---|")
for family in sorted(count):
    print(f"| {family} | {count[family]} | {within6[family]} | {within3[family]} |")
print()
print("| problem | ipopt | ceres | proven lower bound | status | within 1e-6 |")
print("|---|---|---|---|---|---|")
for d in disagreements:
    print("| %s | %.12g | %.12g | %.12g | %s | %s |" % d)
