#include "nn_sa/procedure.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "nn_sa/covariant.h"
#include "nn_sa/integrator.h"

namespace bladepath::nn_sa {

namespace {

std::unique_ptr<Integrator> MakeIntegrator(const ProcedureOptions& o) {
  if (o.flow == ProcedureOptions::Flow::kCovariant) {
    return std::make_unique<CovariantIntegrator>(o.covariant_step,
                                                 o.covariant_smoothing);
  }
  if (o.integrator == IntegratorKind::kOde45) {
    Ode45Integrator::Options d;
    d.rel_tol = o.ode45_rel_tol;
    d.abs_tol = o.ode45_abs_tol;
    return std::make_unique<Ode45Integrator>(d);
  }
  return std::make_unique<Rk4Integrator>(o.rk4_substeps);
}

int CountInside(const PenaltyNetwork& network, const Path& path) {
  int inside = 0;
  for (Eigen::Index i = 1; i + 1 < path.rows(); ++i) {
    if (network.Inside(path.row(i).transpose())) ++inside;
  }
  return inside;
}

// RK4 sub-steps that keep h lambda <= 2.5 for the stiffest waypoint, lambda
// bounded by eta (8 + |K_i|): 8 bounds the length term's 2 (2L) by
// Gershgorin, K_i is the PSD part of the penalty Hessian (Frobenius norm).
int StabilitySubsteps(const ProcedureOptions& options,
                      const PenaltyNetwork& network, const Temperatures& t,
                      const std::vector<WaypointRule>& rules,
                      const Path& path) {
  double lambda = 0.0;
  for (Eigen::Index i = 1; i + 1 < path.rows(); ++i) {
    if (rules[i] == WaypointRule::kEq11) {
      const double k =
          network.PenaltyStiffness(path.row(i).transpose(), t).norm();
      lambda = std::max(lambda, options.eta_1 * (8.0 + k));
    } else if (rules[i] == WaypointRule::kEq12) {
      lambda = std::max(lambda, options.eta_2 * 8.0);
    }
  }
  const double needed = std::ceil(options.step * lambda / 2.5);
  return static_cast<int>(
      std::clamp(needed, static_cast<double>(options.rk4_substeps), 10000.0));
}

}  // namespace

double ScheduleTime(const ProcedureOptions& options, int loop) {
  if (options.clock == ProcedureOptions::Clock::kLoop) return loop;
  const double h = options.flow == ProcedureOptions::Flow::kCovariant
                       ? options.covariant_step
                       : options.step;
  return loop * h;
}

double FaceGradientScale(const Solid& solid, int m) {
  const BoundingBox& box = solid.bounding_box();
  const Vec3 centre = 0.5 * (box.min + box.max);
  Vec3 q;
  if (!solid.face(m).NearestSurfacePoint(centre, &q)) return 1.0;
  const double g = solid.face(m).Gradient(q).norm();
  return std::isfinite(g) && g > 0.0 ? g : 1.0;
}

ProcedureResult RunProcedure(const Problem& problem,
                             const ProcedureOptions& options, Budget* budget,
                             const Path* initial) {
  const Solid& solid = *problem.solid;
  const PenaltyNetwork network = std::isnan(options.theta_i)
                                     ? PenaltyNetwork(solid)
                                     : PenaltyNetwork(solid, options.theta_i);
  const PathDynamics dynamics(network, options.eta_1, options.eta_2);
  std::unique_ptr<Integrator> integrator = MakeIntegrator(options);

  ProcedureResult result;
  // Step one (eq. 15): N waypoints evenly spaced on the straight line.
  Path path = initial != nullptr ? *initial : StraightLinePath(problem);
  const int n = static_cast<int>(path.rows());

  Temperatures temperatures;
  temperatures.faces.resize(solid.num_faces());
  Eigen::VectorXd beta_faces(solid.num_faces());
  for (int m = 0; m < solid.num_faces(); ++m) {
    beta_faces[m] = options.beta_m;
    if (options.face_temperature ==
        ProcedureOptions::FaceTemperature::kGradient) {
      beta_faces[m] *= FaceGradientScale(solid, m);
    }
  }
  std::vector<WaypointRule> rules(n, WaypointRule::kFixed);
  const PathRhs rhs = [&](const Eigen::Ref<const Path>& x, Eigen::Ref<Path> v) {
    dynamics.Velocity(x, temperatures, rules, v);
  };
  if (options.flow == ProcedureOptions::Flow::kCovariant &&
      options.covariant_implicit !=
          ProcedureOptions::CovariantImplicit::kNone) {
    // Only eq. 11 carries the penalty; eq. 12 and fixed rows get K = 0.
    static_cast<CovariantIntegrator*>(integrator.get())
        ->set_stiffness(
            [&](const Eigen::Ref<const Path>& x, std::vector<Mat3>* blocks) {
              for (Eigen::Index i = 0; i < x.rows(); ++i) {
                (*blocks)[i] =
                    rules[i] == WaypointRule::kEq11
                        ? Mat3(options.eta_1 *
                               network.PenaltyStiffness(x.row(i).transpose(),
                                                        temperatures))
                        : Mat3::Zero();
              }
            },
            options.covariant_implicit ==
                    ProcedureOptions::CovariantImplicit::kAll
                ? 2.0 * options.eta_1
                : 0.0);
  }

  if (budget->timed()) {
    integrator->set_stop([&] { return budget->TimeExhausted(); });
  }

  int step = 2;
  int start = 0;  // the quick variant's current start point (Step two only)
  int stable = 0;
  bool have_previous = false;
  double previous_energy = 0.0;
  int loop = 0;
  for (;;) {
    if (step == 2 && CountInside(network, path) == 0) {
      // Every waypoint is outside: Step two ends, the start point returns.
      step = 3;
      result.step_two_loops = loop;
      start = 0;
      stable = 0;
    }
    if (loop >= options.max_loops || budget->IterationsExhausted()) {
      result.status = SolveStatus::kIterationLimit;
      break;
    }
    if (budget->TimeExhausted()) {
      result.status = SolveStatus::kTimeLimit;
      break;
    }
    ++loop;
    budget->Add(1);
    // t counts loops (clock=loop); temperatures are held for the whole loop.
    FillTemperatures(options.schedule, ScheduleTime(options, loop),
                     options.beta_0, beta_faces, &temperatures);
    int moving = 0;
    for (int i = 1; i + 1 < n; ++i) {
      if (step == 2 && options.quick && i <= start) {
        rules[i] = WaypointRule::kFixed;
      } else if (step == 3 &&
                 options.step_three == StepThreeReading::kEq12Only) {
        rules[i] = WaypointRule::kEq12;
      } else if (step == 3 &&
                 options.step_three == StepThreeReading::kEq11All) {
        rules[i] = WaypointRule::kEq11;
      } else {
        rules[i] = network.Inside(path.row(i).transpose())
                       ? WaypointRule::kEq11
                       : WaypointRule::kEq12;
      }
      if (rules[i] != WaypointRule::kFixed) ++moving;
    }
    if (options.flow == ProcedureOptions::Flow::kFaithful &&
        options.integrator == IntegratorKind::kRk4 &&
        options.step_control == ProcedureOptions::StepControl::kStability) {
      static_cast<Rk4Integrator*>(integrator.get())
          ->set_substeps(
              StabilitySubsteps(options, network, temperatures, rules, path));
    }
    if (options.flow == ProcedureOptions::Flow::kCovariant &&
        options.covariant_trust > 0.0) {
      static_cast<CovariantIntegrator*>(integrator.get())
          ->set_max_move(
              options.covariant_trust * options.beta_m *
              ScheduleFactor(options.schedule, ScheduleTime(options, loop)));
    }
    if (!integrator->Advance(rhs, options.step, &path) || !path.allFinite()) {
      result.status = SolveStatus::kNumericalError;
      break;
    }
    if (integrator->stopped()) {
      result.status = SolveStatus::kTimeLimit;
      result.energy = dynamics.Energy(path, temperatures);
      break;
    }
    result.waypoint_updates += moving;
    const EnergyTerms energy = dynamics.Energy(path, temperatures);
    result.energy = energy;
    if (options.record_trace) {
      TraceRow row;
      row.loop = loop;
      row.step = step;
      row.t0 = temperatures.output;
      row.tm = options.beta_m *
               ScheduleFactor(options.schedule, ScheduleTime(options, loop));
      row.energy = energy;
      row.inside = CountInside(network, path);
      row.start_index = start;
      row.waypoints = path;
      result.trace.push_back(std::move(row));
    }
    if (step == 2) {
      // Quick variant: waypoints escape in order from the start, so the one
      // that has just reached the outside becomes the start point.
      if (options.quick) {
        while (start + 1 < n - 1 &&
               !network.Inside(path.row(start + 1).transpose())) {
          ++start;
        }
      }
    } else {
      // "the changing of the path energy value is always less than 1e-5 in
      // ten cycles continuously"
      if (have_previous &&
          std::abs(energy.total - previous_energy) < options.energy_tolerance) {
        ++stable;
      } else {
        stable = 0;
      }
      if (stable >= options.stable_loops) {
        result.status = SolveStatus::kConverged;
        previous_energy = energy.total;
        break;
      }
    }
    have_previous = true;
    previous_energy = energy.total;
  }
  result.loops = loop;
  result.waypoints = std::move(path);
  result.rhs_evaluations = integrator->evaluations();
  result.final_t0 = temperatures.output;
  result.final_tm =
      options.beta_m *
      ScheduleFactor(options.schedule, ScheduleTime(options, loop));
  return result;
}

}  // namespace bladepath::nn_sa
