#!/usr/bin/env bash
# Regenerates everything in results/ (tables, reports and figures) from the
# committed suites and problem files. About 10-20 minutes on 2 cores.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/scripts/setup.sh"
BIN="${BUILD_DIR:-$ROOT/build}/apps/bladepath"
cd "$ROOT"
JOBS="${JOBS:-$(nproc)}"

# A suite's directory is rebuilt from scratch; its hand-written README.md
# (the findings) is kept.
run_suite() {
  local dir="results/${1#results-}" readme
  readme="$(mktemp)"
  [[ -f "$dir/README.md" ]] && cp "$dir/README.md" "$readme"
  rm -rf "$dir"
  "$BIN" compare "compare/suites/$1.json" --out "$dir" --jobs "$JOBS" >/dev/null
  [[ -s "$readme" ]] && cp "$readme" "$dir/README.md"
  rm -f "$readme"
  "$BIN" figures "$dir"
}

for suite in results-parts results-scaling; do
  run_suite "$suite"
done

# Real blades (issue 16): the paper's parts fitted to two reference blades,
# then every blade problem with Ipopt and Ceres, and nn_sa on the short ones.
W=problems/blades/windio
"$BIN" blade fit "$W/IEA-15-240-RWT.windIO2.yaml" --name iea15 \
  --out problems/blades/iea15-fit >/dev/null
"$BIN" blade fit "$W/IEA-3.4-130-RWT.windIO1.yaml" --name iea34 \
  --out problems/blades/iea34-fit >/dev/null
for suite in results-blades results-blades-nn_sa; do
  run_suite "$suite"
done
"$BIN" blade table "$W/IEA-15-240-RWT.windIO2.yaml" > results/blades/table1_iea15.md
"$BIN" blade table "$W/IEA-3.4-130-RWT.windIO1.yaml" > results/blades/table1_iea34.md
cp problems/blades/iea15-fit/fit.json results/blades/fit_iea15.json
cp problems/blades/iea34-fit/fit.json results/blades/fit_iea34.json
python3 scripts/blade_convergence.py results/blades/runs.csv blade-suction-side-N \
  results/blades/convergence.md

# The paper's experiments (issues 3, 17), under nn_sa's defaults: alpha
# sweep (Figure 9), start-point update (Section 3.2), the middle part's flow
# (Figure 7).
P="problems/root.json problems/middle.json problems/tip.json"
rm -rf results/nn_sa/default results/nn_sa/dopri5
"$BIN" nn-sa-alpha-sweep $P --out results/nn_sa/default
"$BIN" nn-sa-start-update $P --out results/nn_sa/default --repeat 9

mkdir -p results/figures
for part in root:0.36 middle:0.57 tip:0.59; do
  name="${part%%:*}"; alpha="${part##*:}"
  "$BIN" plot-alpha-sweep "results/nn_sa/default/alpha_sweep_$name.csv" --paper-alpha "$alpha" \
    --title "Figure 9 analogue, $name part: nn_sa defaults (ode45)" \
    --out "results/figures/alpha_sweep_$name.png"
done
# Figure 7: the middle part's flow at chosen loops (K = 1, 5, 6, 35, 40, 71,
# 200 and the last).
trace="$(mktemp)"
"$BIN" solve problems/middle.json --solver nn_sa --set nn_sa.trace="$trace" >/dev/null
awk -F, 'NR == 1 || $1 == 1 || $1 == 5 || $1 == 6 || $1 == 35 || $1 == 40 || $1 == 71 ||
         $1 == 200 { print; next } { last = $0 } END { print last }' "$trace" \
  > results/nn_sa/default/trace_middle_snapshots.csv
rm -f "$trace"
"$BIN" plot-trace problems/middle.json results/nn_sa/default/trace_middle_snapshots.csv \
  --out results/figures/flow_middle.png
# nn_sa's defaults on every small problem file (docs/nn_sa.md's table) and
# the middle part's escape order (Figure 7).
python3 scripts/nn_sa_defaults.py "$BIN"
python3 scripts/nn_sa_escape_order.py "$BIN"
# Every robot file with Ipopt and Ceres (docs/robot.md): the report gives
# each run's robot metrics against its limits. results/robot/figures holds
# the robot figures instead of the suite's: the robot's forbidden foot zones
# on IEA-15 (docs/figures.md).
find results/robot -mindepth 1 -maxdepth 1 ! -name figures -exec rm -rf {} +
"$BIN" compare compare/suites/results-robot.json --out results/robot \
  --jobs "$JOBS" >/dev/null
"$ROOT/scripts/make_figures.sh" --robot
echo "results regenerated" >&2
