#!/usr/bin/env python3
"""Discrete path length against N on one blade problem family.

Reads a comparison's runs.csv and writes a Markdown table: for each N the
length of each solver's path, the change from the previous N, the ratio of
successive changes (4 for a second-order approach to the continuous
geodesic) and the Richardson estimate of the limit from the two finest N.

usage: blade_convergence.py RUNS_CSV PREFIX OUT_MD
  PREFIX: the problems' common name before N, e.g. blade-suction-side-N
"""
import csv
import sys


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    runs_csv, prefix, out_md = sys.argv[1:]
    lengths = {}  # solver -> {N: length}
    with open(runs_csv, newline="") as f:
        for row in csv.DictReader(f):
            name = row["problem"]
            if not name.startswith(prefix) or row["status"] not in (
                    "converged", "acceptable"):
                continue
            n = int(name[len(prefix):])
            lengths.setdefault(row["solver"], {})[n] = float(row["length"])
    if not lengths:
        sys.exit(f"{runs_csv}: no converged run of a problem {prefix}<N>")
    lines = [
        f"# Discrete length against N: `{prefix}<N>`", "",
        "Length of the optimal path with N waypoints (start and goal "
        "included). The change between successive N falls by the ratio "
        "shown; 4 means the discrete length approaches the continuous "
        "geodesic at second order, and the Richardson limit "
        "L(N) + (L(N) - L(N/2)) / 3 from the two finest N estimates it.", ""]
    for solver in sorted(lengths):
        by_n = lengths[solver]
        ns = sorted(by_n)
        lines += [f"## {solver}", "",
                  "| N | length (m) | change from previous N (m) | ratio |",
                  "|---|---|---|---|"]
        prev_change = None
        for i, n in enumerate(ns):
            change = by_n[n] - by_n[ns[i - 1]] if i else None
            ratio = (prev_change / change
                     if change and prev_change else None)
            lines.append("| %d | %.17g | %s | %s |" % (
                n, by_n[n], "%.3e" % change if change is not None else "",
                "%.3f" % ratio if ratio is not None else ""))
            prev_change = change
        if len(ns) >= 2:
            fine, coarse = by_n[ns[-1]], by_n[ns[-2]]
            lines += ["", "Richardson limit: %.17g m" %
                      (fine + (fine - coarse) / 3.0), ""]
    with open(out_md, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
