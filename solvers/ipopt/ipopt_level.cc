#include <algorithm>
#include <chrono>
#include <coin/IpIpoptCalculatedQuantities.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>

#include "problems/metrics.h"
#include "solvers/constraints/robot_sets.h"
#include "solvers/ipopt/ipopt_local.h"
#include "solvers/ipopt/ipopt_solver.h"
#include "solvers/ipopt/path_nlp.h"

namespace bladepath::ipopt {
namespace {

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

// One Ipopt run of nlp from *path; writes the solution back into *path.
RunOutcome RunIpopt(Ipopt::IpoptApplication& app, const PathNlp& nlp,
                    const SolveSettings& settings, const search::Budget& budget,
                    int iteration_budget, Path* path,
                    const PathTnlp::Arrival* arrival = nullptr) {
  Ipopt::OptionsList& options = *app.Options();
  // The budgets shrink from run to run; a user's ipopt.max_iter wins. An
  // uncapped run after a capped one (a multistart's screening) gets Ipopt's
  // own default back: the application keeps the last value set.
  if (!settings.ipopt.contains("max_iter")) {
    options.SetIntegerValue("max_iter", iteration_budget >= 0
                                            ? iteration_budget
                                            : kIpoptDefaultMaxIter);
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

}  // namespace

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

std::vector<int> Levels(int n, int coarse, int ratio) {
  std::vector<int> levels = {n};
  if (coarse <= 0) return levels;
  while (levels.front() > 2 * coarse) {
    levels.insert(levels.begin(),
                  std::max(coarse, (levels.front() - 1) / ratio + 1));
  }
  return levels;
}

LevelOutcome SolveLevel(Ipopt::IpoptApplication& app, const Problem& problem,
                        const SolveSettings& s, search::Budget* total,
                        Path* path, FaceAssignment* faces, int cap,
                        KnownResults* known) {
  const Solid& solid = *problem.solid;
  LevelOutcome out;
  struct KktPoint {
    Path path;
    FaceAssignment faces;
    RunOutcome last;
    double energy = 0.0;
  };
  std::optional<KktPoint> kkt;       // the last KKT point of the disjunction
  constraints::ConstraintList sets;  // the robot's, kept from round to round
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
    std::vector<ConstraintRow> rows =
        BuildRows(solid, *faces, problem.feasibility, *path);
    if (problem.robot && problem.feasibility == Feasibility::kOutside) {
      // A held waypoint's F = 0 is a warm-start device; a robot's rows may
      // need it off the face (clearance), so it is held by F <= 0 alone.
      for (ConstraintRow& row : rows) {
        if (row.kind == ConstraintRow::Kind::kEqual) {
          row.kind = ConstraintRow::Kind::kAtMost;
        }
      }
    }
    // The robot's sets (none without a robot), rebuilt with the rows.
    sets = constraints::RobotSets(problem, *path, /*prune=*/true, &sets);
    constraints::ConstraintList all = {std::make_shared<constraints::FaceSet>(
        solid, problem.feasibility, rows)};
    all.insert(all.end(), sets.begin(), sets.end());
    const PathNlp nlp(problem.start, problem.goal,
                      static_cast<int>(path->rows()), std::move(all),
                      constraints::RowsOnWorkers(problem));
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
    // A robot's rows built with other choices than the path now makes
    // (clearance faces) are another NLP: one more round.
    if (UpdateAssignment(solid, problem.feasibility, *path, rows,
                         out.last.lambda, faces) == 0 &&
        !constraints::ChoicesChanged(problem, sets, *path,
                                     /*prune=*/true)) {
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

}  // namespace bladepath::ipopt
