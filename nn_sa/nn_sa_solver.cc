// Solver `nn_sa`: the seed's NN/SA gradient flow behind the Solver interface.
#include "nn_sa/nn_sa_solver.h"

#include <cmath>
#include <cstdio>
#include <memory>

#include "nn_sa/alpha.h"
#include "problems/result_io.h"
#include "solvers/registry.h"

namespace bladepath::nn_sa {

namespace {

using Type = OptionSpec::Type;

std::vector<OptionSpec> Specs() {
  return {
      {"schedule", Type::kString, "weighted", ScheduleNames(),
       "temperature update: weighted (eq. 13), boltzmann, cauchy, ingber, "
       "geometric"},
      {"alpha",
       Type::kDouble,
       nullptr,
       {},
       "eq. 13 weight; unset: alpha_preset, else eq. 14 from the geometry"},
      {"alpha_form",
       Type::kString,
       "mean",
       {"mean", "sum"},
       "eq. 14's sum over faces: mean, (1/M) sum_m; sum, sum_m (flat faces "
       "add nothing)"},
      {"alpha_preset",
       Type::kString,
       "none",
       {"none", "root", "middle", "tip"},
       "the paper's alpha: root 0.36, middle 0.57, tip 0.59"},
      {"beta0", Type::kDouble, 0.3, {}, "initial output-layer temperature"},
      {"beta_m",
       Type::kDouble,
       0.3,
       {},
       "initial Interlayer-2 temperature (times |grad F_m|, see "
       "face_temperature)"},
      {"face_temperature",
       Type::kString,
       "gradient",
       {"gradient", "uniform"},
       "gradient: face m starts at beta_m |grad F_m|; uniform: at beta_m"},
      {"eta1", Type::kDouble, 1.0, {}, "eq. 11 rate (inside)"},
      {"eta2", Type::kDouble, 0.5, {}, "eq. 12 rate (outside); < eta1"},
      {"step", Type::kDouble, 0.05, {}, "ODE time advanced per loop"},
      {"clock",
       Type::kString,
       "loop",
       {"loop", "time"},
       "eq. 13's t: loop, the loop number K; time, the ODE time K * step"},
      {"theta_i",
       Type::kDouble,
       nullptr,
       {},
       "output threshold; unset: -(M - 1/2)"},
      {"integrator",
       Type::kString,
       "rk4",
       {"rk4", "dopri5"},
       "rk4: one classical step per loop; dopri5: error-controlled "
       "sub-steps"},
      {"substeps",
       Type::kInt,
       1,
       {},
       "rk4: equal steps per loop (1: the faithful one step per loop)"},
      {"step_control",
       Type::kString,
       "none",
       {"none", "stability"},
       "rk4: none, substeps per loop; stability, at least enough sub-steps "
       "for RK4's stability limit at the loop's start"},
      {"rtol", Type::kDouble, 1e-4, {}, "dopri5 relative tolerance"},
      {"atol", Type::kDouble, 1e-7, {}, "dopri5 absolute tolerance (m)"},
      {"quick", Type::kBool, false, {}, "Step two's start-point update"},
      {"flow",
       Type::kString,
       "faithful",
       {"faithful", "covariant"},
       "faithful: the integrator above; covariant: one step per loop "
       "preconditioned by the path Laplacian (CHOLMOD)"},
      {"covariant_smoothing",
       Type::kDouble,
       0.5,
       {},
       "covariant: kappa in W = I + kappa (N-1)^2/pi^2 L"},
      {"covariant_step",
       Type::kDouble,
       0.5,
       {},
       "covariant: a waypoint's own step per loop (replaces step)"},
      {"covariant_implicit",
       Type::kString,
       "penalty",
       {"none", "penalty", "all"},
       "covariant: terms treated linearly implicitly; none, the constant W "
       "(thrown off the surface at N = 10^4); penalty; all, penalty and "
       "length"},
      {"covariant_trust",
       Type::kDouble,
       1.0,
       {},
       "covariant: a loop moves no waypoint farther than this times the "
       "sigmoid width beta_m factor(t) (m); 0: unbounded"},
      {"step_three",
       Type::kString,
       "eq11",
       {"eq11", "inside_test", "eq12"},
       "Step three's rule: eq11 every waypoint (gradient flow of E); "
       "inside_test eq. 11 inside, eq. 12 outside; eq12 the literal text"},
      {"stable_loops",
       Type::kInt,
       10,
       {},
       "loops in a row with |dE| < tolerance that end Step three"},
      {"ingber_c", Type::kDouble, 1.0, {}, "ingber: c in exp(-c t^(1/D))"},
      {"ingber_dim",
       Type::kDouble,
       nullptr,
       {},
       "ingber: D; unset: 3 (N - 2), the number of free coordinates"},
      {"geometric_a", Type::kDouble, 0.95, {}, "geometric: a in a^t"},
      {"trace",
       Type::kString,
       "",
       {},
       "write a CSV trace per loop to this file"},
  };
}

AlphaForm AlphaFormFromRequest(const SolveRequest& request) {
  return request.options.at("alpha_form").get<std::string>() == "sum"
             ? AlphaForm::kSum
             : AlphaForm::kMean;
}

double PositiveOption(const nlohmann::json& o, const char* key) {
  const double v = o.at(key).get<double>();
  if (!(v > 0.0)) {
    throw InputError(std::string("nn_sa.") + key, "must be positive");
  }
  return v;
}

class NnSaSolver final : public Solver {
 public:
  std::string name() const override { return "nn_sa"; }
  std::vector<OptionSpec> option_specs() const override { return Specs(); }

 private:
  SolveResult DoSolve(const Problem& problem,
                      const SolveRequest& request) const override {
    AlphaChoice alpha;
    ProcedureOptions options =
        ProcedureOptionsFromRequest(problem, request, &alpha);
    const std::string trace_file = request.options.value("trace", "");
    options.record_trace = !trace_file.empty();
    const Path* initial =
        request.initial_path ? &*request.initial_path : nullptr;
    ProcedureResult run = RunProcedure(problem, options, initial);

    SolveResult result;
    result.status = run.status;
    result.waypoints = std::move(run.waypoints);
    result.iterations = run.loops;
    nlohmann::json& d = result.details;
    d["loops"] = run.loops;
    d["step_two_loops"] = run.step_two_loops;
    d["waypoint_updates"] = run.waypoint_updates;
    d["rhs_evaluations"] = run.rhs_evaluations;
    d["alpha"] = alpha.value;
    d["alpha_source"] = alpha.source;
    d["alpha_eq14"] = CurvatureAlpha(problem, AlphaFormFromRequest(request));
    d["E"] = run.energy.total;
    d["E_l"] = run.energy.length;
    d["E_c"] = run.energy.penalty;
    d["final_T0"] = run.final_t0;
    d["final_Tm"] = run.final_tm;
    d["theta_i"] = std::isnan(options.theta_i)
                       ? -(problem.solid->num_faces() - 0.5)
                       : options.theta_i;
    if (options.record_trace) {
      WriteFileAtomically(trace_file, TraceCsv(run.trace));
      d["trace"] = trace_file;
    }
    return result;
  }
};

}  // namespace

ProcedureOptions ProcedureOptionsFromRequest(const Problem& problem,
                                             const SolveRequest& request,
                                             AlphaChoice* alpha) {
  const nlohmann::json& o = request.options;
  ProcedureOptions p;
  p.schedule.kind = ScheduleFromName(o.at("schedule").get<std::string>());
  const std::string preset = o.at("alpha_preset").get<std::string>();
  if (!o.at("alpha").is_null()) {
    alpha->value = o.at("alpha").get<double>();
    alpha->source = "override";
    if (!(alpha->value >= 0.0 && alpha->value <= 1.0)) {
      throw InputError("nn_sa.alpha", "must lie in [0, 1]");
    }
  } else if (preset != "none") {
    alpha->value = AlphaPreset(preset);
    alpha->source = "preset:" + preset;
  } else {
    alpha->value = CurvatureAlpha(problem, AlphaFormFromRequest(request));
    alpha->source = "eq14";
  }
  p.schedule.alpha = alpha->value;
  p.schedule.ingber_c = PositiveOption(o, "ingber_c");
  p.schedule.ingber_dim = o.at("ingber_dim").is_null()
                              ? 3.0 * NumFree(problem)
                              : PositiveOption(o, "ingber_dim");
  p.schedule.geometric_a = PositiveOption(o, "geometric_a");
  if (!(p.schedule.geometric_a < 1.0)) {
    throw InputError("nn_sa.geometric_a", "must be less than 1");
  }
  p.beta_0 = PositiveOption(o, "beta0");
  p.beta_m = PositiveOption(o, "beta_m");
  p.face_temperature = o.at("face_temperature").get<std::string>() == "uniform"
                           ? ProcedureOptions::FaceTemperature::kUniform
                           : ProcedureOptions::FaceTemperature::kGradient;
  p.eta_1 = PositiveOption(o, "eta1");
  p.eta_2 = PositiveOption(o, "eta2");
  if (!(p.eta_1 > p.eta_2)) {
    throw InputError("nn_sa.eta2", "must be less than eta1 (eta1 > eta2)");
  }
  p.step = PositiveOption(o, "step");
  p.clock = o.at("clock").get<std::string>() == "time"
                ? ProcedureOptions::Clock::kOdeTime
                : ProcedureOptions::Clock::kLoop;
  if (!o.at("theta_i").is_null()) p.theta_i = o.at("theta_i").get<double>();
  p.integrator = o.at("integrator").get<std::string>() == "dopri5"
                     ? IntegratorKind::kDormandPrince54
                     : IntegratorKind::kRk4;
  p.rk4_substeps = o.at("substeps").get<int>();
  if (p.rk4_substeps < 1) {
    throw InputError("nn_sa.substeps", "must be at least 1");
  }
  p.step_control = o.at("step_control").get<std::string>() == "stability"
                       ? ProcedureOptions::StepControl::kStability
                       : ProcedureOptions::StepControl::kNone;
  p.dopri_rtol = PositiveOption(o, "rtol");
  p.dopri_atol = PositiveOption(o, "atol");
  p.quick = o.at("quick").get<bool>();
  if (o.at("flow").get<std::string>() == "covariant") {
    p.flow = ProcedureOptions::Flow::kCovariant;
    p.covariant_smoothing = PositiveOption(o, "covariant_smoothing");
    p.covariant_step = PositiveOption(o, "covariant_step");
    p.covariant_trust = o.at("covariant_trust").get<double>();
    if (!(p.covariant_trust >= 0.0)) {
      throw InputError("nn_sa.covariant_trust", "must not be negative");
    }
    const std::string implicit = o.at("covariant_implicit").get<std::string>();
    p.covariant_implicit =
        implicit == "none"  ? ProcedureOptions::CovariantImplicit::kNone
        : implicit == "all" ? ProcedureOptions::CovariantImplicit::kAll
                            : ProcedureOptions::CovariantImplicit::kPenalty;
    // W^{-1} would spread a moving waypoint's velocity onto fixed ones.
    if (p.quick) {
      throw InputError("nn_sa.quick",
                       "the covariant flow moves every waypoint; "
                       "it cannot hold passed ones fixed");
    }
  }
  const std::string s3 = o.at("step_three").get<std::string>();
  p.step_three = s3 == "eq12"          ? StepThreeReading::kEq12Only
                 : s3 == "inside_test" ? StepThreeReading::kInsideTest
                                       : StepThreeReading::kEq11All;
  p.stable_loops = o.at("stable_loops").get<int>();
  if (p.stable_loops < 1) {
    throw InputError("nn_sa.stable_loops", "must be at least 1");
  }
  const CommonOptions& c = request.common;
  if (c.max_iterations >= 0) p.max_loops = c.max_iterations;
  if (c.tolerance > 0.0) p.energy_tolerance = c.tolerance;
  p.max_time_s = c.max_time_s;
  return p;
}

std::string TraceCsv(const std::vector<TraceRow>& trace) {
  std::string out = "K,step,T0,Tm,E,E_l,E_c,inside,start";
  const Eigen::Index n = trace.empty() ? 0 : trace.front().waypoints.rows();
  for (Eigen::Index i = 1; i <= n; ++i) {
    for (const char* axis : {"x", "y", "z"}) {
      out += "," + std::string(axis) + std::to_string(i);
    }
  }
  out += "\n";
  char buf[64];
  for (const TraceRow& r : trace) {
    out += std::to_string(r.loop) + "," + std::to_string(r.step);
    for (double v :
         {r.t0, r.tm, r.energy.total, r.energy.length, r.energy.penalty}) {
      std::snprintf(buf, sizeof buf, ",%.17g", v);
      out += buf;
    }
    out += "," + std::to_string(r.inside) + "," + std::to_string(r.start_index);
    for (Eigen::Index i = 0; i < r.waypoints.rows(); ++i) {
      for (int k = 0; k < 3; ++k) {
        std::snprintf(buf, sizeof buf, ",%.17g", r.waypoints(i, k));
        out += buf;
      }
    }
    out += "\n";
  }
  return out;
}

}  // namespace bladepath::nn_sa

namespace bladepath {
std::unique_ptr<Solver> MakeNnSaSolver() {
  return std::make_unique<nn_sa::NnSaSolver>();
}
}  // namespace bladepath
