#include "solvers/ipopt/ipopt_solver.h"

#include <dlfcn.h>
#include <dmumps_c.h>  // MUMPS_VERSION

#include <algorithm>
#include <chrono>
#include <cmath>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpIpoptCalculatedQuantities.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <coin/IpUtils.hpp>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "problems/metrics.h"
#include "solvers/cut_search.h"
#include "solvers/detour_start.h"
#include "solvers/discrete_start.h"
#include "solvers/ipopt/face_assignment.h"
#include "solvers/ipopt/path_nlp.h"
#include "solvers/registry.h"
#include "solvers/search/budget.h"
#include "solvers/search/settled_cache.h"

// Ipopt 3.11 times every task (each evaluation, factorisation and solve)
// with CpuTime and SysTime, two getrusage system calls each; on this VM they
// were ~20% of a small solve. Nothing here reads those statistics, so these
// definitions interpose libipopt's (called through its PLT): CpuTime is the
// monotonic clock (vDSO, no system call), which also makes Ipopt's
// max_cpu_time the wall-clock limit that max_time_s documents, and SysTime
// is 0. IpoptSpeed.TimingHooksInterposeIpopts checks they are the ones
// libipopt calls.
namespace Ipopt {
Number CpuTime() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
Number SysTime() { return 0.0; }
}  // namespace Ipopt

// MUMPS 5.5 ends every call (each factorisation and each solve) by sizing
// what a save to disk (JOB=7) would write: DMUMPS_COMPUTE_MEMORY_SAVE walks
// the ~200 fields of its structure by name, with gfortran string compares,
// ~20% of a small solve here. The sizes only fill RINFO(7:8), RINFOG(17:18)
// and KEEP8(55:58) for the save/restore feature, which Ipopt never uses, so
// this definition interposes libdmumps's (called through its PLT) and
// reports 0. Built against another MUMPS it forwards to the real one.
extern "C" void __dmumps_save_restore_MOD_dmumps_compute_memory_save(
    void* id, std::int64_t* total_file_size, std::int64_t* total_struc_size) {
  constexpr bool kMumps55 = MUMPS_VERSION[0] == '5' &&
                            MUMPS_VERSION[1] == '.' &&
                            MUMPS_VERSION[2] == '5' && MUMPS_VERSION[3] == '.';
  if (!kMumps55) {
    using Real = void (*)(void*, std::int64_t*, std::int64_t*);
    static const Real real = reinterpret_cast<Real>(dlsym(
        RTLD_NEXT, "__dmumps_save_restore_MOD_dmumps_compute_memory_save"));
    if (real != nullptr) {
      real(id, total_file_size, total_struc_size);
      return;
    }
  }
  *total_file_size = 0;
  *total_struc_size = 0;
}

namespace bladepath {

namespace ipopt {

namespace {

using Clock = std::chrono::steady_clock;

struct CodeInfo {
  Ipopt::ApplicationReturnStatus code;
  const char* name;
  SolveStatus status;
};

// Every ApplicationReturnStatus of Ipopt 3.11 and what it means for a path.
const CodeInfo kCodes[] = {
    {Ipopt::Solve_Succeeded, "Solve_Succeeded", SolveStatus::kConverged},
    {Ipopt::Solved_To_Acceptable_Level, "Solved_To_Acceptable_Level",
     SolveStatus::kAcceptable},
    {Ipopt::Infeasible_Problem_Detected, "Infeasible_Problem_Detected",
     SolveStatus::kInfeasible},
    {Ipopt::Search_Direction_Becomes_Too_Small,
     "Search_Direction_Becomes_Too_Small", SolveStatus::kNumericalError},
    {Ipopt::Diverging_Iterates, "Diverging_Iterates",
     SolveStatus::kNumericalError},
    // Only our intermediate callback stops Ipopt, and only on the wall clock.
    {Ipopt::User_Requested_Stop, "User_Requested_Stop",
     SolveStatus::kTimeLimit},
    // A feasible point but no optimality claim (square problems, restoration).
    {Ipopt::Feasible_Point_Found, "Feasible_Point_Found",
     SolveStatus::kAcceptable},
    {Ipopt::Maximum_Iterations_Exceeded, "Maximum_Iterations_Exceeded",
     SolveStatus::kIterationLimit},
    // Restoration failing is a convergence failure, not proof of
    // infeasibility (every assignment's constraint set is non-empty).
    {Ipopt::Restoration_Failed, "Restoration_Failed",
     SolveStatus::kNumericalError},
    {Ipopt::Error_In_Step_Computation, "Error_In_Step_Computation",
     SolveStatus::kNumericalError},
    {Ipopt::Maximum_CpuTime_Exceeded, "Maximum_CpuTime_Exceeded",
     SolveStatus::kTimeLimit},
    {Ipopt::Not_Enough_Degrees_Of_Freedom, "Not_Enough_Degrees_Of_Freedom",
     SolveStatus::kNumericalError},
    {Ipopt::Invalid_Problem_Definition, "Invalid_Problem_Definition",
     SolveStatus::kNumericalError},
    {Ipopt::Invalid_Option, "Invalid_Option", SolveStatus::kNumericalError},
    {Ipopt::Invalid_Number_Detected, "Invalid_Number_Detected",
     SolveStatus::kNumericalError},
    {Ipopt::Unrecoverable_Exception, "Unrecoverable_Exception",
     SolveStatus::kNumericalError},
    {Ipopt::NonIpopt_Exception_Thrown, "NonIpopt_Exception_Thrown",
     SolveStatus::kNumericalError},
    {Ipopt::Insufficient_Memory, "Insufficient_Memory",
     SolveStatus::kNumericalError},
    {Ipopt::Internal_Error, "Internal_Error", SolveStatus::kNumericalError},
};

const CodeInfo* FindCode(int code) {
  for (const CodeInfo& info : kCodes) {
    if (static_cast<int>(info.code) == code) return &info;
  }
  return nullptr;
}

// Ipopt's registered options, built once per thread (the IpoptApplication
// constructor that registers them all took ~0.2 ms, 7% of the tip part):
// per thread, since SmartPtr reference counts are not atomic. They serve
// option typing and every solve's application.
Ipopt::SmartPtr<Ipopt::RegisteredOptions> Registry() {
  thread_local const Ipopt::SmartPtr<Ipopt::RegisteredOptions> registry = [] {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app =
        new Ipopt::IpoptApplication(false, false);
    return app->RegOptions();
  }();
  return registry;
}

// bladepath's own keys (option_specs); everything else under ipopt.* goes
// to Ipopt.
bool IsOwnKey(const std::string& key) {
  static const std::set<std::string> keys = [] {
    std::set<std::string> k;
    for (const OptionSpec& spec : IpoptSolver().option_specs()) {
      k.insert(spec.key);
    }
    return k;
  }();
  return keys.count(key) > 0;
}

// Ipopt settings bladepath changes from Ipopt's defaults (all overridable).
nlohmann::json DefaultIpoptOptions() {
  return {
      {"print_level", 0},          // nothing on stdout, which carries JSON
      {"sb", "yes"},               // no banner
      {"linear_solver", "mumps"},  // the one Debian ships
      // Inequalities are not relaxed: feasibility is judged on exact depth.
      {"bound_relax_factor", 0.0},
      // Constraint values F (about m^2) to near round-off, whatever tol is.
      {"constr_viol_tol", 1e-12},
      // lambda * slack of an inequality is energy given away: keep it tiny.
      {"compl_inf_tol", 1e-12},
      // Speed (docs/ipopt.md): no least-squares multiplier start (the first
      // Newton step finds them), AMD ordering (METIS runs are not
      // bit-reproducible here), and a MUMPS workspace sized for these
      // banded systems instead of 10x the estimate.
      {"constr_mult_init_max", 0.0},
      {"mumps_pivot_order", 0},
      {"mumps_mem_percent", 10},
      // No MUMPS scaling: its automatic choice recomputed a scaling at every
      // factorisation, which cost more than it bought on these small, well-
      // scaled systems (Ipopt's residual check still triggers refinement).
      {"mumps_scaling", 0},
      // Adaptive mu: fewer iterations when inequalities bind. LOQO's rule
      // takes as few iterations here as Mehrotra's probing, without its extra
      // (predictor) solve per iteration.
      {"mu_strategy", "adaptive"},
      {"mu_oracle", "loqo"},
      // No forced refinement solve per step: one MUMPS call less each time;
      // Ipopt still refines whenever the residual ratio exceeds its bound.
      {"min_refinement_steps", 0},
      // Inequality bound multipliers start near 0 instead of 1: most rows of
      // a start are inactive or held by pins (equalities), and z = 1 set a
      // large initial complementarity that mu then had to work off (the
      // searches' re-solves took up to 14 iterations). The Newton steps
      // find the multipliers, as with constr_mult_init_max = 0.
      {"bound_mult_init_val", 1e-8},
  };
}

constexpr double kDefaultTol = 1e-10;
// RunOutcome::code before any Ipopt run (a limit hit first).
constexpr int kNotRun = 1000;
// Re-solves the search over face changes may spend.
constexpr int kMaxCrossingTrials = 12;
// Ipopt iterations allowed to each exploratory re-solve (the searches'
// trials).
constexpr int kTrialCap = 60;
// ... and to each first-level detour start. A detour that goes round the far
// side can need many assignment rounds: on one random middle segment the
// best one was still descending at 60 and 200 and settled in the basin 27 %
// lower by 500 (docs/ipopt.md).
constexpr int kDetourStartCap = 500;

// Ipopt's tol is absolute. Below about sqrt(eps E) the energy cannot resolve
// a Newton step's decrease and the line search stalls, so the default is
// lifted to a multiple of that floor, with E_ref = |goal - start|^2 / (N - 1)
// (the straight line's energy, a lower bound). A gradient error g costs
// about n^2 g^2 / (8 L^2) of relative energy: < 1e-10 at the floor.
double DefaultTol(const Problem& problem) {
  const double e_ref = (problem.goal - problem.start).squaredNorm() /
                       (problem.num_waypoints - 1);
  const double floor =
      4.0 * std::sqrt(std::numeric_limits<double>::epsilon() * e_ref);
  return std::max(kDefaultTol, 10.0 * floor);
}

std::string Unquote(const std::string& s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') {
    return s.substr(1, s.size() - 2);
  }
  return s;
}

nlohmann::json TypeIpoptOption(const std::string& key, const std::string& raw,
                               const std::string& field) {
  Ipopt::SmartPtr<const Ipopt::RegisteredOption> opt =
      Registry()->GetOption(key);
  if (!Ipopt::IsValid(opt)) {
    throw InputError(field,
                     "unknown option; expected one of init, coarse_waypoints, "
                     "refine_ratio, max_rounds, polish, multi_start, "
                     "edge_search, reuse_settled, detour_start, "
                     "search.strategy, cut_search, discrete_start or an Ipopt "
                     "3.11 option");
  }
  const std::string value = Unquote(raw);
  switch (opt->Type()) {
    case Ipopt::OT_Integer: {
      char* end = nullptr;
      errno = 0;
      const long v = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || errno != 0 ||
          v < std::numeric_limits<int>::min() ||
          v > std::numeric_limits<int>::max() ||
          !opt->IsValidIntegerSetting(static_cast<Ipopt::Index>(v))) {
        std::ostringstream msg;
        msg << "invalid value '" << value << "'; expected an integer";
        if (opt->HasLower()) msg << " >= " << opt->LowerInteger();
        if (opt->HasUpper()) msg << " <= " << opt->UpperInteger();
        throw InputError(field, msg.str());
      }
      return static_cast<int>(v);
    }
    case Ipopt::OT_Number: {
      char* end = nullptr;
      const double v = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !std::isfinite(v) ||
          !opt->IsValidNumberSetting(v)) {
        std::ostringstream msg;
        msg << "invalid value '" << value << "'; expected a number";
        if (opt->HasLower()) {
          msg << (opt->LowerStrict() ? " > " : " >= ") << opt->LowerNumber();
        }
        if (opt->HasUpper()) {
          msg << (opt->UpperStrict() ? " < " : " <= ") << opt->UpperNumber();
        }
        throw InputError(field, msg.str());
      }
      return v;
    }
    case Ipopt::OT_String: {
      if (!opt->IsValidStringSetting(value)) {
        std::string valid;
        for (const auto& entry : opt->GetValidStrings()) {
          valid += (valid.empty() ? "" : ", ") + entry.value_;
        }
        throw InputError(
            field, "unknown value '" + value + "'; expected one of " + valid);
      }
      return opt->MapStringSetting(value);
    }
    default:
      throw InputError(field, "option of unknown type");
  }
}

// Applies one typed option to Ipopt, by Ipopt's declared type.
void SetIpoptOption(Ipopt::OptionsList& options, const std::string& key,
                    const nlohmann::json& value) {
  Ipopt::SmartPtr<const Ipopt::RegisteredOption> opt =
      Registry()->GetOption(key);
  if (!Ipopt::IsValid(opt)) {
    throw InputError("ipopt." + key, "unknown option");
  }
  bool ok = false;
  switch (opt->Type()) {
    case Ipopt::OT_Integer:
      ok = options.SetIntegerValue(key, value.get<int>());
      break;
    case Ipopt::OT_Number:
      ok = options.SetNumericValue(key, value.get<double>());
      break;
    case Ipopt::OT_String:
      ok = options.SetStringValue(key, value.get<std::string>());
      break;
    default:
      break;
  }
  if (!ok) throw InputError("ipopt." + key, "rejected by Ipopt");
}

// The TNLP: PathNlp's evaluations plus the start point and the solution.
class PathTnlp : public Ipopt::TNLP {
 public:
  // `arrival` (optional) is asked after every iteration whether the iterate
  // (the last point a gradient was taken at) is where the run would end; if
  // so the run stops (User_Requested_Stop) and arrived() is true.
  using Arrival = std::function<bool(const double* x)>;
  PathTnlp(const PathNlp& nlp, const double* x0, Clock::time_point deadline,
           const Arrival* arrival = nullptr)
      : nlp_(nlp),
        x0_(x0),
        deadline_(deadline),
        arrival_(arrival),
        x_(x0, x0 + nlp.num_variables()),
        lambda_(nlp.num_constraints(), 0.0) {}

  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& lambda() const { return lambda_; }
  bool finalized() const { return finalized_; }
  bool arrived() const { return arrived_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = nlp_.num_variables();
    m = nlp_.num_constraints();
    nnz_jac_g = nlp_.jacobian_nnz();
    nnz_h_lag = nlp_.hessian_nnz();
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u,
                       Ipopt::Index /*m*/, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    std::fill(x_l, x_l + n, -PathNlp::kInfinity);
    std::fill(x_u, x_u + n, PathNlp::kInfinity);
    nlp_.ConstraintBounds(g_l, g_u);
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x,
                          bool /*init_z*/, Ipopt::Number* /*z_L*/,
                          Ipopt::Number* /*z_U*/, Ipopt::Index /*m*/,
                          bool /*init_lambda*/,
                          Ipopt::Number* /*lambda*/) override {
    if (init_x) std::copy(x0_, x0_ + n, x);
    return true;
  }
  bool eval_f(Ipopt::Index /*n*/, const Ipopt::Number* x, bool /*new_x*/,
              Ipopt::Number& obj_value) override {
    obj_value = nlp_.Objective(x);
    return true;
  }
  bool eval_grad_f(Ipopt::Index /*n*/, const Ipopt::Number* x, bool /*new_x*/,
                   Ipopt::Number* grad_f) override {
    nlp_.Gradient(x, grad_f);
    if (arrival_ != nullptr) iterate_.assign(x, x + nlp_.num_variables());
    return true;
  }
  bool eval_g(Ipopt::Index /*n*/, const Ipopt::Number* x, bool /*new_x*/,
              Ipopt::Index /*m*/, Ipopt::Number* g) override {
    nlp_.Constraints(x, g);
    return true;
  }
  bool eval_jac_g(Ipopt::Index /*n*/, const Ipopt::Number* x, bool /*new_x*/,
                  Ipopt::Index /*m*/, Ipopt::Index /*nele_jac*/,
                  Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override {
    if (values == nullptr) {
      nlp_.JacobianStructure(iRow, jCol);
    } else {
      nlp_.JacobianValues(x, values);
    }
    return true;
  }
  bool eval_h(Ipopt::Index /*n*/, const Ipopt::Number* x, bool /*new_x*/,
              Ipopt::Number obj_factor, Ipopt::Index /*m*/,
              const Ipopt::Number* lambda, bool /*new_lambda*/,
              Ipopt::Index /*nele_hess*/, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (values == nullptr) {
      nlp_.HessianStructure(iRow, jCol);
    } else {
      nlp_.HessianValues(x, obj_factor, lambda, values);
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn /*status*/, Ipopt::Index n,
                         const Ipopt::Number* x, const Ipopt::Number* /*z_L*/,
                         const Ipopt::Number* /*z_U*/, Ipopt::Index m,
                         const Ipopt::Number* /*g*/,
                         const Ipopt::Number* lambda,
                         Ipopt::Number /*obj_value*/,
                         const Ipopt::IpoptData* /*ip_data*/,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    if (x != nullptr) x_.assign(x, x + n);
    if (lambda != nullptr) lambda_.assign(lambda, lambda + m);
    finalized_ = true;
  }
  bool intermediate_callback(
      Ipopt::AlgorithmMode /*mode*/, Ipopt::Index /*iter*/,
      Ipopt::Number /*obj_value*/, Ipopt::Number /*inf_pr*/,
      Ipopt::Number /*inf_du*/, Ipopt::Number /*mu*/, Ipopt::Number /*d_norm*/,
      Ipopt::Number /*regularization_size*/, Ipopt::Number /*alpha_du*/,
      Ipopt::Number /*alpha_pr*/, Ipopt::Index /*ls_trials*/,
      const Ipopt::IpoptData* /*ip_data*/,
      Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    if (arrival_ != nullptr && !iterate_.empty() &&
        (*arrival_)(iterate_.data())) {
      arrived_ = true;
      return false;
    }
    return Clock::now() < deadline_;  // false: User_Requested_Stop
  }

 private:
  const PathNlp& nlp_;
  const double* x0_;
  Clock::time_point deadline_;
  const Arrival* arrival_;
  std::vector<double> iterate_;
  bool arrived_ = false;
  std::vector<double> x_;
  std::vector<double> lambda_;
  bool finalized_ = false;
};

struct SolveSettings {
  std::string init = "surface";
  int coarse_waypoints = 0;
  int refine_ratio = 8;
  int max_rounds = 20;
  bool polish = true;
  bool multi_start = true;
  bool edge_search = true;
  bool reuse_settled = true;
  bool detour_start = true;
  bool cut_search = true;
  bool discrete_start = true;
  nlohmann::json ipopt = nlohmann::json::object();  // typed Ipopt options
  double tol = kDefaultTol;
};

struct RunOutcome {
  int code = kNotRun;
  int iterations = 0;
  double kkt_error = std::numeric_limits<double>::quiet_NaN();
  double constraint_violation = std::numeric_limits<double>::quiet_NaN();
  double dual_infeasibility = std::numeric_limits<double>::quiet_NaN();
  double complementarity = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> lambda;
  bool arrived = false;  // stopped where PathTnlp's arrival test said
};

// One IpoptApplication per DoSolve, reused by every run.
Ipopt::SmartPtr<Ipopt::IpoptApplication> MakeApplication(
    const SolveSettings& settings) {
  // What IpoptApplication(false, false) builds, minus the registration.
  Ipopt::SmartPtr<Ipopt::RegisteredOptions> registry = Registry();
  Ipopt::SmartPtr<Ipopt::Journalist> journalist = new Ipopt::Journalist();
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(
      registry, new Ipopt::OptionsList(registry, journalist), journalist);
  // print_level applies to the journal named "console"; ours is stderr so
  // that a verbose run never corrupts the result JSON on stdout.
  app->Jnlst()->AddFileJournal("console", "stderr", Ipopt::J_ITERSUMMARY);
  Ipopt::OptionsList& options = *app->Options();
  options.SetNumericValue("tol", settings.tol);
  for (auto it = settings.ipopt.begin(); it != settings.ipopt.end(); ++it) {
    SetIpoptOption(options, it.key(), it.value());
  }
  std::istringstream no_options_file;  // never read ./ipopt.opt
  if (app->Initialize(no_options_file) != Ipopt::Solve_Succeeded) {
    throw std::runtime_error("Ipopt: Initialize failed");
  }
  return app;
}

// One Ipopt run of nlp from *path; writes the solution back into *path.
RunOutcome RunIpopt(Ipopt::IpoptApplication& app, const PathNlp& nlp,
                    const SolveSettings& settings, const search::Budget& budget,
                    int iteration_budget, Path* path,
                    const PathTnlp::Arrival* arrival = nullptr) {
  Ipopt::OptionsList& options = *app.Options();
  // The budgets shrink from run to run; a user's ipopt.max_iter wins.
  if (iteration_budget >= 0 && !settings.ipopt.contains("max_iter")) {
    options.SetIntegerValue("max_iter", iteration_budget);
  }
  if (budget.timed() && !settings.ipopt.contains("max_cpu_time")) {
    options.SetNumericValue("max_cpu_time",
                            std::max(budget.RemainingTime(), 1e-6));
  }
  RunOutcome out;
  Ipopt::ApplicationReturnStatus status;
  Ipopt::SmartPtr<PathTnlp> tnlp =
      new PathTnlp(nlp, path->data() + 3, budget.deadline(), arrival);
  status = app.OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)));
  out.code = status;
  out.arrived = tnlp->arrived();
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app.Statistics();
  if (Ipopt::IsValid(stats)) {
    out.iterations = stats->IterationCount();
    stats->Infeasibilities(out.dual_infeasibility, out.constraint_violation,
                           out.complementarity, out.kkt_error);
  }
  if (tnlp->finalized()) {
    std::copy(tnlp->x().begin(), tnlp->x().end(), path->data() + 3);
    out.lambda = tnlp->lambda();
  } else {
    out.lambda.assign(nlp.num_constraints(), 0.0);
  }
  return out;
}

// Waypoint counts from coarse to fine, ending at n.
std::vector<int> Levels(int n, int coarse, int ratio) {
  std::vector<int> levels = {n};
  if (coarse <= 0) return levels;
  while (levels.front() > 2 * coarse) {
    levels.insert(levels.begin(),
                  std::max(coarse, (levels.front() - 1) / ratio + 1));
  }
  return levels;
}

// Outer face-assignment loop at one waypoint count: solve, re-assign, until
// the assignment is stable (or a limit or an Ipopt failure stops it).
struct LevelOutcome {
  SolveStatus status = SolveStatus::kConverged;
  int rounds = 0;
  int iterations = 0;
  bool stable = false;
  bool stop = false;   // a limit or a failure: no further levels
  int edge_moves = 0;  // rounds that ImproveAcrossEdges started
  RunOutcome last;
  bool reused = false;  // ended on a known result (KnownResults)
};

// A settled result as a search trial takes it: the assignment and path its
// last Ipopt run ended with, and how the level ended.
struct SettledLevel {
  FaceAssignment faces;
  Path path;
  LevelOutcome outcome;
};
using KnownResults = search::SettledCache<SettledLevel>;

// `known` (optional): settled results a run may arrive at (KnownResults).
LevelOutcome SolveLevel(Ipopt::IpoptApplication& app, const Problem& problem,
                        const SolveSettings& s, search::Budget* total,
                        Path* path, FaceAssignment* faces, int cap = -1,
                        KnownResults* known = nullptr) {
  const Solid& solid = *problem.solid;
  LevelOutcome out;
  struct KktPoint {
    Path path;
    FaceAssignment faces;
    RunOutcome last;
    double energy = 0.0;
  };
  std::optional<KktPoint> kkt;  // the last KKT point of the disjunction
  while (out.rounds < s.max_rounds) {
    int budget = -1;
    if (total->max_iterations() >= 0) {
      budget = total->RunCap();
      if (budget <= 0) {
        out.status = SolveStatus::kIterationLimit;
        out.stop = true;
        return out;
      }
    }
    if (cap >= 0) {
      // An exploratory start's own allowance (not the user's budget).
      const int left = cap - out.iterations;
      if (left <= 0) {
        out.status = SolveStatus::kIterationLimit;
        return out;
      }
      budget = budget < 0 ? left : std::min(budget, left);
    }
    if (total->TimeExhausted()) {
      out.status = SolveStatus::kTimeLimit;
      out.stop = true;
      return out;
    }
    const std::vector<ConstraintRow> rows =
        BuildRows(solid, *faces, problem.feasibility, *path);
    const PathNlp nlp(solid, problem.start, problem.goal,
                      static_cast<int>(path->rows()), rows);
    const SettledLevel* arrived_at = nullptr;
    const PathTnlp::Arrival arrival = [&](const double* x) {
      const Eigen::Map<const Path> iterate(x, path->rows() - 2, 3);
      arrived_at = known->Find(*faces, iterate);
      return arrived_at != nullptr;
    };
    const bool watch = known != nullptr && known->Any(*faces);
    out.last =
        RunIpopt(app, nlp, s, *total, budget, path, watch ? &arrival : nullptr);
    ++out.rounds;
    out.iterations += out.last.iterations;
    total->Add(out.last.iterations);
    if (out.last.arrived && arrived_at != nullptr) {
      ++known->reuses;
      *path = arrived_at->path;
      *faces = arrived_at->faces;
      out.last = arrived_at->outcome.last;
      out.status = arrived_at->outcome.status;
      out.stable = arrived_at->outcome.stable;
      out.reused = true;
      return out;
    }
    out.status = StatusFromReturnCode(out.last.code);
    if (!IsSuccess(out.status)) {
      out.stop = true;
      return out;
    }
    if (UpdateAssignment(solid, problem.feasibility, *path, rows,
                         out.last.lambda, faces) == 0) {
      // A KKT point of the disjunction. If the edge moves since the last
      // one did not lower the energy, they only cycle: keep the lower one.
      const double energy = PathEnergy(*path);
      if (kkt && !(energy < kkt->energy * (1.0 - 1e-12))) {
        *path = kkt->path;
        *faces = kkt->faces;
        out.last = kkt->last;
        out.stable = true;
        return out;
      }
      kkt = KktPoint{*path, *faces, out.last, energy};
      // Try moving waypoints across edges.
      Path moved = *path;
      if (ImproveAcrossEdges(solid, problem.feasibility, &moved, faces) == 0) {
        out.stable = true;
        return out;
      }
      *path = std::move(moved);
      ++out.edge_moves;
    }
  }
  // Still changing after max_rounds: the outer loop's own limit, unless a
  // KKT point was reached on the way (the later rounds only tried edge
  // moves from it).
  if (kkt) {
    *path = kkt->path;
    *faces = kkt->faces;
    out.last = kkt->last;
    out.stable = true;
    return out;
  }
  out.status = SolveStatus::kIterationLimit;
  return out;
}

nlohmann::json LevelLog(int waypoints, const LevelOutcome& o) {
  return {{"waypoints", waypoints},
          {"rounds", o.rounds},
          {"iterations", o.iterations},
          {"assignment_stable", o.stable},
          {"edge_move_rounds", o.edge_moves},
          {"ipopt_status", ReturnCodeName(o.last.code)}};
}

}  // namespace

std::vector<int> AllReturnCodes() {
  std::vector<int> codes;
  for (const CodeInfo& info : kCodes) codes.push_back(info.code);
  return codes;
}

std::string ReturnCodeName(int code) {
  if (code == kNotRun) return "not_run";
  const CodeInfo* info = FindCode(code);
  return info ? info->name : "unknown(" + std::to_string(code) + ")";
}

bool IsIpoptOption(const std::string& key) {
  return Ipopt::IsValid(Registry()->GetOption(key));
}

SolveStatus StatusFromReturnCode(int code) {
  const CodeInfo* info = FindCode(code);
  return info ? info->status : SolveStatus::kNumericalError;
}

}  // namespace ipopt

std::vector<OptionSpec> IpoptSolver::option_specs() const {
  using T = OptionSpec::Type;
  std::vector<OptionSpec> specs = {
      {"init",
       T::kString,
       "surface",
       {"surface", "straight"},
       "surface: the straight line projected onto the boundary, solved "
       "coarse-to-fine; straight: the plain straight line (eq. 15) at N"},
      {"coarse_waypoints",
       T::kInt,
       16,
       {},
       "first level of coarse-to-fine (N > 2x this); 0 disables it"},
      {"refine_ratio", T::kInt, 8, {}, "waypoint ratio between levels (>= 2)"},
      {"max_rounds",
       T::kInt,
       20,
       {},
       "face re-assignment rounds per level (>= 1)"},
      {"polish",
       T::kBool,
       true,
       {},
       "project waypoints onto their faces after the last solve"},
      {"multi_start",
       T::kBool,
       true,
       {},
       "if the projected straight line jumps across the solid, also start "
       "from four detours round it and keep the best"},
      {"edge_search",
       T::kBool,
       true,
       {},
       "shift each change of face by one waypoint either way while that "
       "lowers the energy"},
      {"detour_start",
       T::kBool,
       true,
       {},
       "if the solved path jumps through the solid, re-solve from four "
       "detours round the part, each also evenly spaced "
       "(docs/cut_search.md)"},
      {"reuse_settled",
       T::kBool,
       true,
       {},
       "a search trial whose iterate reaches a settled result's face "
       "assignment next to its path stops there and takes that result "
       "(docs/ipopt.md)"},
  };
  for (OptionSpec& spec : SharedSearchOptionSpecs()) {
    specs.push_back(std::move(spec));
  }
  return specs;
}

nlohmann::json IpoptSolver::ResolveOptions(
    const std::map<std::string, std::string>& raw) const {
  std::map<std::string, std::string> own;
  std::map<std::string, std::string> passed;
  for (const auto& [full_key, value] : raw) {
    const std::string key =
        full_key.rfind("ipopt.", 0) == 0 ? full_key.substr(6) : full_key;
    (ipopt::IsOwnKey(key) ? own : passed)[key] = value;
  }
  nlohmann::json resolved = Solver::ResolveOptions(own);
  const int coarse = resolved["coarse_waypoints"].get<int>();
  if (coarse < 0 || coarse == 1 || coarse == 2) {
    throw InputError("ipopt.coarse_waypoints", "must be 0 (off) or at least 3");
  }
  if (resolved["refine_ratio"].get<int>() < 2) {
    throw InputError("ipopt.refine_ratio", "must be >= 2");
  }
  if (resolved["max_rounds"].get<int>() < 1) {
    throw InputError("ipopt.max_rounds", "must be >= 1");
  }
  resolved.update(ipopt::DefaultIpoptOptions());
  for (const auto& [key, value] : passed) {
    resolved[key] = ipopt::TypeIpoptOption(key, value, "ipopt." + key);
  }
  return resolved;
}

SolveResult IpoptSolver::DoSolve(const Problem& problem,
                                 const SolveRequest& request) const {
  using ipopt::Clock;
  const Clock::time_point t0 = Clock::now();
  const Solid& solid = *problem.solid;
  const Feasibility feasibility = problem.feasibility;

  // Own settings, then the Ipopt pass-through (every key not our own).
  nlohmann::json options = request.options;
  if (options.empty() || !options.contains("init")) {
    options = ResolveOptions({});
    options.update(request.options);
  }
  ipopt::SolveSettings s;
  s.init = options.at("init").get<std::string>();
  s.coarse_waypoints = options.at("coarse_waypoints").get<int>();
  s.refine_ratio = options.at("refine_ratio").get<int>();
  s.max_rounds = options.at("max_rounds").get<int>();
  s.polish = options.at("polish").get<bool>();
  s.multi_start = options.at("multi_start").get<bool>();
  s.edge_search = options.at("edge_search").get<bool>();
  s.reuse_settled = options.at("reuse_settled").get<bool>();
  s.detour_start = options.at("detour_start").get<bool>();
  s.cut_search = options.at("cut_search").get<bool>();
  s.discrete_start = options.at("discrete_start").get<bool>();
  if (options.at("search.strategy").get<std::string>() == "none") {
    // The local solver alone: the straight start at N (no coarse levels),
    // no multi-start, crossing trials, searches or detours.
    s.init = "straight";
    s.multi_start = false;
    s.edge_search = false;
    s.reuse_settled = false;
    s.detour_start = false;
    s.cut_search = false;
    s.discrete_start = false;
  }
  for (auto it = options.begin(); it != options.end(); ++it) {
    if (!ipopt::IsOwnKey(it.key())) s.ipopt[it.key()] = it.value();
  }
  s.tol = request.common.tolerance > 0 ? request.common.tolerance
                                       : ipopt::DefaultTol(problem);
  search::Budget budget(request.common, t0);

  // Initial path(s) and the waypoint counts to solve at.
  const int n = problem.num_waypoints;
  std::vector<int> levels = {n};
  std::vector<Path> starts;
  std::string init;
  if (request.initial_path) {
    starts.push_back(*request.initial_path);
    init = "warm_start";
  } else if (s.init == "straight") {
    starts.push_back(StraightLinePath(problem));
    init = "straight";
  } else {
    levels = ipopt::Levels(n, s.coarse_waypoints, s.refine_ratio);
    starts.push_back(ipopt::SurfaceInitialPath(problem, levels.front()));
    init = "surface";
  }
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = ipopt::MakeApplication(s);

  // First level: every start; the lowest polished energy wins.
  int total_rounds = 0;
  // The user's iteration or time budget is spent (checked between solves).
  const auto budget_spent = [&] { return budget.Exhausted(); };
  nlohmann::json level_log = nlohmann::json::array();
  nlohmann::json start_log = nlohmann::json::array();
  Path path;
  ipopt::FaceAssignment faces;
  ipopt::LevelOutcome outcome;
  double best_energy = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < starts.size(); ++k) {
    Path candidate = starts[k];
    ipopt::FaceAssignment candidate_faces =
        ipopt::AssignFromPath(solid, candidate, feasibility);
    const ipopt::LevelOutcome o = ipopt::SolveLevel(
        *app, problem, s, &budget, &candidate, &candidate_faces,
        k == 0 ? -1 : ipopt::kDetourStartCap);
    total_rounds += o.rounds;
    Path polished = candidate;
    ipopt::PolishPath(solid, feasibility, candidate_faces, &polished);
    const double energy = PathEnergy(polished);
    start_log.push_back({{"energy", energy},
                         {"rounds", o.rounds},
                         {"iterations", o.iterations},
                         {"status", StatusName(o.status)}});
    // A failed start only wins if nothing better exists.
    const bool better =
        k == 0 || (IsSuccess(o.status) &&
                   (!IsSuccess(outcome.status) || energy < best_energy));
    if (better) {
      best_energy = energy;
      path = std::move(candidate);
      faces = std::move(candidate_faces);
      outcome = o;
    }
    if (budget_spent()) break;
    // The projected start's solution still cuts deep through the solid: the
    // projection split it (start and goal nearly "antipodal"). Also try
    // going round each side.
    if (k == 0 && init == "surface" && s.multi_start && HasSplit(solid, path)) {
      for (Path& p : DetourPaths(problem, levels.front())) {
        starts.push_back(std::move(p));
      }
    }
  }
  level_log.push_back(ipopt::LevelLog(levels.front(), outcome));
  SolveStatus status = outcome.status;
  bool stop = outcome.stop;
  ipopt::RunOutcome last = outcome.last;
  bool stable = outcome.stable;
  for (size_t level = 1; level < levels.size() && !stop; ++level) {
    ipopt::FaceAssignment fine;
    path = ipopt::RefinePath(solid, feasibility, path, faces, levels[level],
                             &fine);
    faces = std::move(fine);
    outcome = ipopt::SolveLevel(*app, problem, s, &budget, &path, &faces);
    total_rounds += outcome.rounds;
    level_log.push_back(ipopt::LevelLog(levels[level], outcome));
    status = outcome.status;
    stop = outcome.stop;
    last = outcome.last;
    stable = outcome.stable;
  }
  // Where the path changes face is a discrete choice the smooth NLP cannot
  // make: shift each change by one waypoint either way and keep a shift that
  // lowers the (polished) energy, until none does.
  nlohmann::json crossing_log = nlohmann::json::array();
  // Only for paths over three or more face runs: a short run on an
  // intermediate face (a trailing edge between suction and pressure) is
  // where the count matters; a single change is left to ImproveAcrossEdges
  // and the multiplier tests, which keeps the default parts cheap.
  // (A run stopped at a coarse level has fewer entries: nothing to search.)
  int changes_of_face = 0;
  for (size_t i = 1; i + 2 < faces.size(); ++i) {
    changes_of_face += faces[i].face != faces[i + 1].face;
  }
  if (!stop && IsSuccess(status) && s.edge_search && path.rows() == n &&
      changes_of_face >= 2) {
    Path polished = path;
    ipopt::PolishPath(solid, feasibility, faces, &polished);
    double energy = PathEnergy(polished);
    int trials = 0;
    bool improved = true;
    while (improved && trials < ipopt::kMaxCrossingTrials) {
      improved = false;
      for (int i = 1; i + 2 < n && !improved; ++i) {
        if (faces[i].face == faces[i + 1].face) continue;
        // Waypoint i takes its successor's face, or i+1 its predecessor's.
        for (const auto& [w, face] :
             {std::pair<int, int>{i, faces[i + 1].face},
              std::pair<int, int>{i + 1, faces[i].face}}) {
          if (trials >= ipopt::kMaxCrossingTrials) break;
          Path trial = path;
          ipopt::FaceAssignment trial_faces = faces;
          if (!ipopt::MoveToFace(solid, feasibility, w, face, &trial,
                                 &trial_faces)) {
            continue;
          }
          ++trials;
          const ipopt::LevelOutcome o =
              ipopt::SolveLevel(*app, problem, s, &budget, &trial, &trial_faces,
                                ipopt::kTrialCap);
          total_rounds += o.rounds;
          Path trial_polished = trial;
          ipopt::PolishPath(solid, feasibility, trial_faces, &trial_polished);
          const double e = PathEnergy(trial_polished);
          crossing_log.push_back({{"waypoint", w},
                                  {"face", solid.face(face).name()},
                                  {"energy", e},
                                  {"status", StatusName(o.status)}});
          if (IsSuccess(o.status) && e < energy * (1 - 1e-12)) {
            energy = e;
            path = std::move(trial);
            faces = std::move(trial_faces);
            last = o.last;
            stable = o.stable;
            improved = true;
            break;
          }
          if (budget_spent()) trials = ipopt::kMaxCrossingTrials;
        }
      }
    }
  }
  // Two discrete choices the smooth NLP cannot make (docs/cut_search.md):
  // how many waypoints lie on each side of a jump through the solid or a
  // change of face (the shared local search), and which basin the path is
  // in (the shared discrete program over boundary samples, re-solved from
  // if it finds another one).
  CutSearchResult cuts;
  DiscreteStart discrete;
  bool discrete_won = false;
  nlohmann::json resolved_energies = nlohmann::json::array();
  nlohmann::json detour_energies = nlohmann::json::array();
  bool detour_won = false;
  int settled_reuses = 0;
  if (!stop && IsSuccess(status) && path.rows() == n &&
      n <= CutSearchSettings{}.max_waypoints &&
      (s.cut_search || s.discrete_start || s.detour_start)) {
    ipopt::FaceAssignment trial_faces;
    ipopt::LevelOutcome trial_outcome;
    const auto polished = [&](Path p, const ipopt::FaceAssignment& f) {
      ipopt::PolishPath(solid, feasibility, f, &p);
      return p;
    };
    std::vector<Path> solved;  // every re-solve's optimum, for the challengers
    // The incumbent and every settled re-solve, for trials that lead back.
    ipopt::KnownResults known(problem);
    {
      ipopt::LevelOutcome incumbent;
      incumbent.status = status;
      incumbent.last = last;
      incumbent.stable = stable;
      known.Add(faces, path, {faces, path, incumbent});
    }
    // Re-solves in place from a trial path (at most `cap` iterations); the
    // polished energy, or +inf if the outer loop did not settle.
    const auto resolve_capped = [&](Path* trial, int cap) {
      trial_faces = ipopt::AssignFromPath(solid, *trial, feasibility);
      trial_outcome =
          ipopt::SolveLevel(*app, problem, s, &budget, trial, &trial_faces, cap,
                            s.reuse_settled ? &known : nullptr);
      total_rounds += trial_outcome.rounds;
      if (!IsSuccess(trial_outcome.status) || !trial_outcome.stable) {
        return std::numeric_limits<double>::infinity();
      }
      if (!trial_outcome.reused) {
        known.Add(trial_faces, *trial, {trial_faces, *trial, trial_outcome});
      }
      solved.push_back(polished(*trial, trial_faces));
      return PathEnergy(solved.back());
    };
    const auto resolve = [&](Path* trial) {
      return resolve_capped(trial, ipopt::kTrialCap);
    };
    // A path being improved, with the state of the solve that gave it.
    struct Branch {
      Path path;
      ipopt::FaceAssignment faces;
      ipopt::RunOutcome last;
      bool stable = false;
      double energy = 0.0;
    };
    const auto search = [&](Branch* b) {
      if (!s.cut_search) return;
      const auto accept = [&] {
        b->faces = trial_faces;
        b->last = trial_outcome.last;
        b->stable = trial_outcome.stable;
      };
      const CutSearchResult r =
          SearchCuts(problem, CutSearchSettings{}, b->energy, &b->path, resolve,
                     accept, budget_spent);
      b->energy = r.energy;
      cuts.trials += r.trials;
      cuts.accepted += r.accepted;
    };
    const Path solved_path = polished(path, faces);
    Branch best{path, faces, last, stable, PathEnergy(solved_path)};
    // The detours' trigger: a segment over 4x the mean that cuts the solid
    // (the cut search's depth ratio, where the shared split test asks 0.25).
    const auto splits = [&](const Path& polished_path) {
      return s.detour_start &&
             HasSplit(solid, polished_path, kSplitLengthRatio, kCutDepthRatio);
    };
    // A re-solve from another basin's start: a result within
    // kChallengerSearchMargin of `reference` gets the cut search too, and
    // replaces the best if lower. Returns the re-solve's energy (+inf if it
    // did not settle); `resolved` (optional) gets its polished path.
    const auto challenge = [&](Path start, double reference, int cap, bool* won,
                               Path* resolved) {
      Branch challenger;
      challenger.path = std::move(start);
      challenger.energy = resolve_capped(&challenger.path, cap);
      const double energy = challenger.energy;
      if (resolved != nullptr && std::isfinite(energy)) {
        *resolved = solved.back();
      }
      if (energy <= reference * (1.0 + kChallengerSearchMargin)) {
        challenger.faces = trial_faces;
        challenger.last = trial_outcome.last;
        challenger.stable = trial_outcome.stable;
        search(&challenger);
        if (challenger.energy < best.energy * (1.0 - 1e-12)) {
          best = std::move(challenger);
          *won = true;
        }
      }
      return std::isfinite(energy) ? nlohmann::json(energy)
                                   : nlohmann::json(nullptr);
    };
    // Checked on the solved path, before the cut search moves its jump.
    const bool split = splits(solved_path);
    search(&best);
    if (s.discrete_start && !budget_spent()) {
      const Path incumbent = polished(best.path, best.faces);
      const std::vector<DiscreteStart> found =
          DiscretePaths(problem, DiscreteStartSettings{}, best.energy);
      discrete = found.front();
      const double incumbent_energy = best.energy;
      for (const DiscreteStart& d : found) {
        if (budget_spent() || !IsChallenger(problem, d, incumbent, solved)) {
          continue;
        }
        resolved_energies.push_back(challenge(d.path, incumbent_energy,
                                              ipopt::kTrialCap, &discrete_won,
                                              nullptr));
      }
    }
    // The path jumps through the solid: going round on some side may be
    // cheaper, in a basin the first level did not reach (its own detours
    // run only where the projected start splits). From a detour the outer
    // loop can settle with its waypoints bunched on one face, a count the
    // NLP cannot change, so each detour's result is also re-solved evenly
    // spaced (docs/cut_search.md §3).
    // (Also checked after the searches: the cut search can move a jump to
    // where it splits the path, e.g. next to the goal.)
    if (split || splits(polished(best.path, best.faces))) {
      const double incumbent_energy = best.energy;
      for (Path& start : DetourPaths(problem, n)) {
        if (budget_spent()) break;
        Path resolved;
        detour_energies.push_back(challenge(std::move(start), incumbent_energy,
                                            ipopt::kDetourStartCap, &detour_won,
                                            &resolved));
        if (resolved.rows() != n || budget_spent()) continue;
        Path spaced = EvenlySpaced(problem, resolved);
        // Re-solved only if it lies in another basin than the detour's own.
        if (LargestWaypointDistance(spaced, resolved) <=
            kAnotherBasinDistance * problem.Size()) {
          continue;
        }
        detour_energies.push_back(challenge(std::move(spaced), incumbent_energy,
                                            ipopt::kTrialCap, &detour_won,
                                            nullptr));
      }
    }
    path = std::move(best.path);
    faces = std::move(best.faces);
    last = best.last;
    stable = best.stable;
    settled_reuses = known.reuses;
  }
  // A run cut short at a coarse level still returns N waypoints.
  if (path.rows() != n) {
    ipopt::FaceAssignment fine;
    path = ipopt::RefinePath(solid, feasibility, path, faces, n, &fine);
    faces = std::move(fine);
  }
  double polish_move = 0.0;
  if (s.polish) {
    polish_move = ipopt::PolishPath(solid, feasibility, faces, &path);
  }

  nlohmann::json per_face = nlohmann::json::object();
  for (int m = 0; m < solid.num_faces(); ++m)
    per_face[solid.face(m).name()] = 0;
  for (int i = 1; i + 1 < n; ++i) {
    per_face[solid.face(faces[i].face).name()] =
        per_face[solid.face(faces[i].face).name()].get<int>() + 1;
  }
  SolveResult result;
  result.status = status;
  result.waypoints = std::move(path);
  result.iterations = budget.used();
  result.details = {
      {"ipopt_status", ipopt::ReturnCodeName(last.code)},

      {"iterations", budget.used()},
      {"kkt_error", last.kkt_error},
      {"constraint_violation", last.constraint_violation},
      {"dual_infeasibility", last.dual_infeasibility},
      {"complementarity", last.complementarity},
      {"assignment_rounds", total_rounds},
      {"assignment_stable", stable},
      {"levels", level_log},
      {"starts", start_log.size()},
      {"crossing_trials", crossing_log},
      {"cut_search", {{"trials", cuts.trials}, {"accepted", cuts.accepted}}},
      {"settled_reuses", settled_reuses},
      {"discrete_start",
       {{"run", discrete.run},
        {"waypoints", discrete.waypoints},
        {"samples", discrete.samples},
        {"candidates", discrete.candidates},
        {"energy", discrete.run ? nlohmann::json(discrete.energy)
                                : nlohmann::json(nullptr)},
        {"resolved_energies", resolved_energies},
        {"won", discrete_won}}},
      {"detour_start", {{"energies", detour_energies}, {"won", detour_won}}},
      {"start_log", start_log},
      {"init", init},
      {"tol",
       s.ipopt.contains("tol") ? s.ipopt.at("tol").get<double>() : s.tol},
      {"polish_max_move", polish_move},
      {"waypoints_per_face", per_face},
      {"time_ms",
       std::chrono::duration<double, std::milli>(Clock::now() - t0).count()},
  };
  if (last.code == Ipopt::Invalid_Option) {
    result.details["note"] =
        "Ipopt rejected an option at run time (e.g. a linear solver not "
        "built into this Ipopt)";
  }
  return result;
}

std::unique_ptr<Solver> MakeIpoptSolver() {
  return std::make_unique<IpoptSolver>();
}

}  // namespace bladepath
