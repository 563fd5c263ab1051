#pragma once

#include <limits>
#include <string>
#include <vector>

#include "nn_sa/dynamics.h"
#include "nn_sa/schedule.h"
#include "problems/budget.h"
#include "problems/problem.h"
#include "problems/solver.h"

namespace bladepath::nn_sa {

// kOde45: MATLAB's ode45 per loop (the default); kRk4: classical RK4.
enum class IntegratorKind { kOde45, kRk4 };

// How Step three's "moving all waypoints according to equation set (12)" is
// read (docs/nn_sa.md): kInsideTest keeps Step two's inside test, so a
// waypoint the shortening pulls back inside is pushed out by eq. 11 again;
// kEq12Only is the literal sentence (the path shortens back into a convex
// solid); kEq11All moves every waypoint by eq. 11, the gradient flow of E
// (eq. 9), of which eq. 12 is the limit where dC/dP vanishes.
enum class StepThreeReading { kInsideTest, kEq12Only, kEq11All };

struct ProcedureOptions {
  ScheduleParams schedule;
  double beta_0 = 0.3;  // output-layer initial temperature
  double beta_m = 0.3;  // Interlayer-2 initial temperature
  // kGradient: face m starts at beta_m |grad F_m| (FaceGradientScale), so
  // every face's sigmoid has the same width in metres; kUniform: beta_m.
  enum class FaceTemperature { kGradient, kUniform };
  FaceTemperature face_temperature = FaceTemperature::kGradient;
  double eta_1 = 1.0;  // eq. 11 rate (inside)
  double eta_2 = 0.5;  // eq. 12 rate (outside), eta_1 > eta_2
  double step = 0.5;   // ODE time advanced per loop
  // What eq. 13's t counts: kLoop, the loop number K; kOdeTime, the time of
  // eqs. 8-12 at the loop's end, K * step (docs/nn_sa.md).
  enum class Clock { kLoop, kOdeTime };
  Clock clock = Clock::kLoop;
  double theta_i = std::numeric_limits<double>::quiet_NaN();  // NaN: -(M-1/2)
  IntegratorKind integrator = IntegratorKind::kOde45;
  int rk4_substeps = 1;  // RK4 steps per loop
  // kStability: each loop takes at least ceil(step * lambda / 2.5) RK4
  // sub-steps, lambda bounding the flow's stiffest rate at the loop's start
  // (RK4 is stable for h lambda < 2.78); kNone: rk4_substeps.
  enum class StepControl { kNone, kStability };
  StepControl step_control = StepControl::kNone;
  double ode45_rel_tol = 1e-3;  // MATLAB's RelTol default
  double ode45_abs_tol = 1e-6;  // MATLAB's AbsTol default (m)
  // kCovariant replaces the integrator by one step per loop preconditioned
  // by the path Laplacian (nn_sa/covariant.h).
  enum class Flow { kFaithful, kCovariant };
  Flow flow = Flow::kFaithful;
  double covariant_smoothing = 0.5;  // kappa (nn_sa/covariant.h)
  // Its step h: large, since the implicit penalty lifts the explicit
  // step's stability bound (docs/performance.md).
  double covariant_step = 0.5;
  // Which terms a covariant loop treats linearly implicitly
  // (nn_sa/covariant.h): kNone, the constant W (unstable at large N:
  // docs/performance.md); kPenalty, the penalty; kAll, the penalty and the
  // length term.
  enum class CovariantImplicit { kNone, kPenalty, kAll };
  CovariantImplicit covariant_implicit = CovariantImplicit::kPenalty;
  // Trust region: a covariant loop moves no waypoint farther than this times
  // the sigmoid width in metres, beta_m * factor(t). 0: unbounded.
  double covariant_trust = 1.0;
  // clang-format off
  bool quick = false;  // Step two's start-point update
  // clang-format on
  StepThreeReading step_three = StepThreeReading::kEq11All;
  double energy_tolerance = 1e-5;  // Step three: |E_K - E_{K-1}| < this ...
  int stable_loops = 10;           // ... in this many loops in a row
  int max_loops = 20000;  // the procedure's own cap; the budget may set less
  bool record_trace = false;
};

// One loop of the procedure, after its update.
struct TraceRow {
  int loop = 0;   // K
  int step = 2;   // 2 or 3
  double t0 = 0;  // T_0(t)
  double tm = 0;  // beta_m * factor(t); face m runs at this * its scale
  EnergyTerms energy;
  int inside = 0;       // waypoints inside the solid
  int start_index = 0;  // the quick variant's current start point
  Path waypoints;
};

struct ProcedureResult {
  SolveStatus status = SolveStatus::kNumericalError;
  Path waypoints;
  int loops = 0;              // K
  int step_two_loops = -1;    // Kc; -1 if Step two never finished
  long waypoint_updates = 0;  // waypoints moved, summed over loops
  long rhs_evaluations = 0;
  EnergyTerms energy;  // at the last loop's temperatures
  double final_t0 = 0.0;
  double final_tm = 0.0;
  std::vector<TraceRow> trace;
};

// Eq. 13's t during loop K (K >= 1) under options.clock.
double ScheduleTime(const ProcedureOptions& options, int loop);

// |grad F_m| at the point of face m nearest to the solid's bounding-box
// centre: the scale that turns F_m into a distance near the surface (1 if
// the face has no such point or a vanishing gradient there).
double FaceGradientScale(const Solid& solid, int m);

// Steps one to three of Section 2.5 on `problem`; `initial` replaces the
// straight line of Step one when given (N x 3, ends fixed). Each loop draws
// one iteration from `budget` (the user's max_iterations and max_time_s, the
// same budget every solver draws on).
ProcedureResult RunProcedure(const Problem& problem,
                             const ProcedureOptions& options, Budget* budget,
                             const Path* initial = nullptr);

}  // namespace bladepath::nn_sa
