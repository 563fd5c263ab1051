#!/usr/bin/env python3
"""search.strategy=global against search.strategy=search, per problem and
backend: energy, proven lower bound, gap, method and the median wall time
of REPEATS solves (timing apart from the rest).

usage: scripts/strategy_table.py [REPEATS] [PROBLEM.json ...]
"""
import json
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BIN = ROOT / "build" / "apps" / "bladepath"


def solve(problem, solver, strategy):
    out = subprocess.run(
        [str(BIN), "solve", str(problem), "--solver", solver, "--set",
         f"search.strategy={strategy}"],
        capture_output=True, text=True, check=False)
    if out.returncode not in (0, 3):
        sys.exit(f"{problem}: {solver} {strategy}: {out.stderr.strip()}")
    return json.loads(out.stdout)


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    problems = [Path(p) for p in sys.argv[2:]] or sorted(
        [ROOT / "problems" / f"{n}.json" for n in ("root", "middle", "tip")] +
        list((ROOT / "problems" / "bench").glob("*.json")))
    print("| problem | solver | strategy | status | energy | lower bound | gap "
          "| method | median ms |")
    print("|---|---|---|---|---|---|---|---|---|")
    for problem in problems:
        for solver in ("ceres", "ipopt"):
            for strategy in ("search", "global"):
                runs = [solve(problem, solver, strategy) for _ in range(repeats)]
                j = runs[0]
                ms = statistics.median(r["wall_time_ms"] for r in runs)
                print(f"| {problem.stem} | {solver} | {strategy} | {j['status']} "
                      f"| {j['energy']:.17g} | {j['lower_bound']:.17g} "
                      f"| {j['gap']:.3g} | {j['lower_bound_method']} | {ms:.3g} |")


if __name__ == "__main__":
    main()
