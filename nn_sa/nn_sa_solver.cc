// Solver `nn_sa`: the seed's NN/SA gradient flow behind the Solver interface.
#include "nn_sa/nn_sa_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "nn_sa/alpha.h"
#include "nn_sa/readings.h"
#include "problems/result_io.h"

namespace bladepath::nn_sa {

namespace {

using Type = OptionSpec::Type;

// Keys nn_sa does not take, each with what replaces it: for an alias the
// reading (or alpha) its value selected, for a knob the value the flow holds
// fixed (docs/nn_sa.md).
struct Removed {
  const char* key;
  std::vector<std::pair<std::string, std::string>> by_value;  // value, use
  const char* otherwise;
};

const std::vector<Removed>& RemovedKeys() {
  static const std::string kDefault =
      std::string("nn_sa.reading=") + kDefaultReading + " (the default)";
  static const std::vector<Removed> removed = {
      {"integrator",
       {{"rk4", "nn_sa.reading=rk4"}, {"dopri5", kDefault}},
       "nn_sa.reading"},
      {"step_control",
       {{"stability", "nn_sa.reading=rk4-stability"}, {"none", kDefault}},
       "nn_sa.reading"},
      {"flow",
       {{"covariant", "nn_sa.reading=covariant"}, {"faithful", kDefault}},
       "nn_sa.reading"},
      {"step_three",
       {{"eq12", "nn_sa.reading=step-three-eq12"},
        {"inside_test", "nn_sa.reading=step-three-inside-test"},
        {"eq11", kDefault}},
       "nn_sa.reading"},
      {"clock",
       {{"time", "nn_sa.reading=clock-time"}, {"loop", kDefault}},
       "nn_sa.reading"},
      {"face_temperature",
       {{"uniform", "nn_sa.reading=uniform-face-temperature"},
        {"gradient", kDefault}},
       "nn_sa.reading"},
      {"alpha_form",
       {{"sum", "nn_sa.reading=eq14-sum"}, {"mean", kDefault}},
       "nn_sa.reading"},
      {"alpha_preset",
       {{"root", "nn_sa.alpha=0.36"},
        {"middle", "nn_sa.alpha=0.57"},
        {"tip", "nn_sa.alpha=0.59"}},
       "nn_sa.alpha"},
      {"substeps",
       {},
       "nn_sa.reading=rk4-stability, which sets RK4's sub-steps from its "
       "stability limit"},
      {"ingber_c", {}, "held fixed: schedule=ingber uses c = 1"},
      {"ingber_dim", {}, "held fixed: schedule=ingber uses D = 3 (N - 2)"},
      {"geometric_a", {}, "held fixed: schedule=geometric uses a = 0.95"},
      {"stable_loops",
       {},
       "held fixed: Step three ends after the paper's 10 stable loops"},
      {"theta_i", {}, "held fixed: the threshold is -(M - 1/2)"},
      {"atol", {}, "held fixed: ode45 uses MATLAB's AbsTol, 1e-6"},
  };
  return removed;
}

// Throws InputError("nn_sa.<key>", "removed; use ...") for a removed key.
void RejectRemovedKey(const std::string& key, const std::string& value) {
  for (const Removed& r : RemovedKeys()) {
    if (key != r.key) continue;
    std::string use = r.otherwise;
    for (const auto& [v, replacement] : r.by_value) {
      if (v == value) use = replacement;
    }
    const bool fixed = use.rfind("held fixed", 0) == 0;
    throw InputError("nn_sa." + key,
                     std::string("removed; ") + (fixed ? "" : "use ") + use);
  }
}

std::vector<OptionSpec> Specs() {
  std::string readings;
  for (const Reading& r : Readings()) {
    readings += (readings.empty() ? "" : "; ") + r.name + ", " + r.doc;
  }
  std::vector<OptionSpec> specs = {
      {"reading", Type::kString, kDefaultReading, ReadingNames(), readings},
      {"schedule", Type::kString, "weighted", ScheduleNames(),
       "temperature update: weighted (eq. 13), boltzmann, cauchy, ingber, "
       "geometric"},
      {"alpha",
       Type::kDouble,
       nullptr,
       {},
       "eq. 13 weight; unset: eq. 14 from the geometry (the default parts' "
       "files set the paper's)"},
      {"beta0", Type::kDouble, 0.3, {}, "initial output-layer temperature"},
      {"beta_m",
       Type::kDouble,
       0.3,
       {},
       "initial Interlayer-2 temperature (times |grad F_m|)"},
      {"eta1", Type::kDouble, 1.0, {}, "eq. 11 rate (inside)"},
      {"eta2", Type::kDouble, 0.5, {}, "eq. 12 rate (outside); < eta1"},
      {"step", Type::kDouble, 0.5, {}, "ODE time advanced per loop"},
      {"quick", Type::kBool, false, {}, "Step two's start-point update"},
      {"rtol",
       Type::kDouble,
       nullptr,
       {},
       "ode45 readings: RelTol; unset: 1e-3, MATLAB's default"},
      {"covariant_smoothing",
       Type::kDouble,
       nullptr,
       {},
       "reading=covariant: kappa in W = I + kappa (N-1)^2/pi^2 L; unset 0.5"},
      {"covariant_step",
       Type::kDouble,
       nullptr,
       {},
       "reading=covariant: a waypoint's own step per loop; unset 0.5"},
      {"covariant_implicit",
       Type::kString,
       nullptr,
       {"none", "penalty", "all"},
       "reading=covariant: terms treated linearly implicitly; unset penalty"},
      {"covariant_trust",
       Type::kDouble,
       nullptr,
       {},
       "reading=covariant: largest move per loop in sigmoid widths "
       "beta_m factor(t); 0 unbounded; unset 1"},
      {"trace",
       Type::kString,
       "",
       {},
       "write a CSV trace per loop to this file"},
  };
  return specs;
}

std::string ChosenReading(const nlohmann::json& o) {
  return o.at("reading").get<std::string>();
}

AlphaForm AlphaFormFromRequest(const SolveRequest& request) {
  return ChosenReading(request.options) == "eq14-sum" ? AlphaForm::kSum
                                                      : AlphaForm::kMean;
}

double OptionalDouble(const nlohmann::json& o, const char* key, double unset) {
  return o.at(key).is_null() ? unset : o.at(key).get<double>();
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
  // The paper's network only punishes waypoints inside the solid; nothing in
  // it holds a waypoint on the surface (docs/nn_sa.md), and it has no term
  // for a robot's limits: such problems are refused (exit 2, field robot).
  Capabilities capabilities() const override {
    return {{Feasibility::kOutside}, false};
  }
  nlohmann::json ResolveOptions(
      const std::map<std::string, std::string>& raw) const override {
    for (const auto& [key, value] : raw) RejectRemovedKey(key, value);
    return Solver::ResolveOptions(raw);
  }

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
    Budget budget(request.common);
    ProcedureResult run = RunProcedure(problem, options, &budget, initial);

    SolveResult result;
    result.status = run.status;
    result.waypoints = std::move(run.waypoints);
    result.iterations = run.loops;
    nlohmann::json& d = result.details;
    d["loops"] = run.loops;
    d["step_two_loops"] = run.step_two_loops;
    d["waypoint_updates"] = run.waypoint_updates;
    d["rhs_evaluations"] = run.rhs_evaluations;
    d["reading"] = ChosenReading(request.options);
    d["alpha"] = alpha.value;
    d["alpha_source"] = alpha.source;
    d["alpha_eq14"] = CurvatureAlpha(problem, AlphaFormFromRequest(request));
    d["E"] = run.energy.total;
    d["E_l"] = run.energy.length;
    d["E_c"] = run.energy.penalty;
    d["final_T0"] = run.final_t0;
    d["final_Tm"] = run.final_tm;
    d["theta_i"] = -(problem.solid->num_faces() - 0.5);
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
  const std::string reading = ChosenReading(o);
  ApplyReading(reading, &p);
  // A reading's settings belong to it alone.
  std::vector<std::string> own;
  for (const Reading& r : Readings()) {
    if (r.name == reading) own = r.settings;
  }
  for (const Reading& r : Readings()) {
    for (const std::string& key : r.settings) {
      if (o.at(key).is_null() ||
          std::find(own.begin(), own.end(), key) != own.end()) {
        continue;
      }
      throw InputError("nn_sa." + key, "is a setting of nn_sa.reading=" +
                                           r.name + ", not of " + reading);
    }
  }
  p.schedule.kind = ScheduleFromName(o.at("schedule").get<std::string>());
  if (!o.at("alpha").is_null()) {
    alpha->value = o.at("alpha").get<double>();
    alpha->source = "override";
    if (!(alpha->value >= 0.0 && alpha->value <= 1.0)) {
      throw InputError("nn_sa.alpha", "must lie in [0, 1]");
    }
  } else {
    alpha->value = CurvatureAlpha(problem, AlphaFormFromRequest(request));
    alpha->source = "eq14";
  }
  p.schedule.alpha = alpha->value;
  p.schedule.ingber_dim = 3.0 * NumFree(problem);  // the free coordinates
  p.beta_0 = PositiveOption(o, "beta0");
  p.beta_m = PositiveOption(o, "beta_m");
  p.eta_1 = PositiveOption(o, "eta1");
  p.eta_2 = PositiveOption(o, "eta2");
  if (!(p.eta_1 > p.eta_2)) {
    throw InputError("nn_sa.eta2", "must be less than eta1 (eta1 > eta2)");
  }
  p.step = PositiveOption(o, "step");
  p.ode45_rel_tol = OptionalDouble(o, "rtol", p.ode45_rel_tol);
  if (!(p.ode45_rel_tol > 0.0)) {
    throw InputError("nn_sa.rtol", "must be positive");
  }
  p.quick = o.at("quick").get<bool>();
  if (p.flow == ProcedureOptions::Flow::kCovariant) {
    p.covariant_smoothing =
        OptionalDouble(o, "covariant_smoothing", p.covariant_smoothing);
    if (!(p.covariant_smoothing > 0.0)) {
      throw InputError("nn_sa.covariant_smoothing", "must be positive");
    }
    p.covariant_step = OptionalDouble(o, "covariant_step", p.covariant_step);
    if (!(p.covariant_step > 0.0)) {
      throw InputError("nn_sa.covariant_step", "must be positive");
    }
    p.covariant_trust = OptionalDouble(o, "covariant_trust", p.covariant_trust);
    if (!(p.covariant_trust >= 0.0)) {
      throw InputError("nn_sa.covariant_trust", "must not be negative");
    }
    const std::string implicit =
        o.at("covariant_implicit").is_null()
            ? "penalty"
            : o.at("covariant_implicit").get<std::string>();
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
  if (request.common.tolerance > 0.0) {
    p.energy_tolerance = request.common.tolerance;
  }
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
