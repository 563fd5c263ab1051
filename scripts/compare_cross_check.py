#!/usr/bin/env python3
"""Compares two cross-check runs written with XC_OUT (scripts/cross_check.py).

Usage: scripts/compare_cross_check.py BEFORE.json AFTER.json [TOL]
Prints, per backend, how many energies agree within TOL relative (default
1e-10), every exception (energy before and after, statuses), and the total
iterations before and after. Exits 1 if a run is missing or an energy differs.
"""
import json, sys

before = json.load(open(sys.argv[1]))
after = json.load(open(sys.argv[2]))
tol = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-10
bad = False
for backend in sorted({k.split("/")[1] for k in before}):
    keys = sorted(k for k in before if k.endswith("/" + backend))
    same, its_b, its_a = 0, 0, 0
    for k in keys:
        b, a = before[k], after.get(k)
        if a is None:
            print(backend, k, "missing after"); bad = True; continue
        its_b += b["iterations"]; its_a += a["iterations"]
        eb, ea = b["energy"], a["energy"]
        if abs(ea - eb) <= tol * abs(eb) and b["status"] == a["status"]:
            same += 1
        else:
            bad = True
            print(backend, k, "energy", eb, "->", ea,
                  "status", b["status"], "->", a["status"])
    print(f"{backend}: {same}/{len(keys)} equal within {tol:g}; "
          f"iterations {its_b} -> {its_a}")
sys.exit(1 if bad else 0)
