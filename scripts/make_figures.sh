#!/usr/bin/env bash
# Regenerates the figures of results/ (docs/figures.md) without touching a
# table: `bladepath figures` on each suite's run files (results/<suite>/runs/
# and plan.json, written by scripts/make_results.sh and not committed), then
# the robot figures, whose three solves take seconds.
#   scripts/make_figures.sh            all figures
#   scripts/make_figures.sh --robot    the robot figures only
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="${BUILD_DIR:-$ROOT/build}/apps/bladepath"
cd "$ROOT"

if [[ "${1:-}" != "--robot" ]]; then
  for suite in parts scaling blades blades-nn_sa; do
    if [[ ! -f "results/$suite/plan.json" ]]; then
      echo "results/$suite/plan.json missing: run scripts/make_results.sh" >&2
      exit 2
    fi
  done
  for suite in parts scaling blades blades-nn_sa; do
    rm -rf "results/$suite/figures"
    "$BIN" figures "results/$suite"
  done
fi

# A robot block on a real blade: its forbidden foot zones on the unwrapped
# view, with Ipopt and Ceres (which impose its reach and clearance; nn_sa
# refuses robot problems).
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
rm -rf results/robot/figures
for problem in iea15-round-leading-edge iea15-round-leading-edge-foot-30mm \
  iea15-round-trailing-edge iea15-round-trailing-edge-foot-20mm; do
  for solver in ipopt ceres; do
    # Exit 3 is a result that breaks a limit: it is drawn as such.
    "$BIN" solve "problems/robot/$problem.json" --solver "$solver" \
      --out "$tmp/$problem-$solver.json" >/dev/null || [[ $? -eq 3 ]]
  done
  "$BIN" plot-paths "problems/robot/$problem.json" \
    "$tmp/$problem-"{ipopt,ceres}.json --out-dir results/robot/figures
done
