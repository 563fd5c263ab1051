#include "solvers/ipopt/search_local.h"

#include <any>
#include <string>
#include <utility>

#include "problems/metrics.h"
#include "solvers/ipopt/ipopt_solver.h"

namespace bladepath::ipopt {
namespace {

// Ipopt iterations of a multistart candidate's screening.
constexpr int kScreenCap = 4;

}  // namespace

SolveSettings ReadSolveSettings(const Problem& problem,
                                const nlohmann::json& options,
                                const CommonOptions& common) {
  SolveSettings s;
  s.init = options.at("init").get<std::string>();
  s.coarse_waypoints = options.at("coarse_waypoints").get<int>();
  s.refine_ratio = options.at("refine_ratio").get<int>();
  s.max_rounds = options.at("max_rounds").get<int>();
  s.polish = options.at("polish").get<bool>();
  s.shared = search::ReadSharedOptions(options);
  for (auto it = options.begin(); it != options.end(); ++it) {
    if (!IsOwnKey(it.key())) s.ipopt[it.key()] = it.value();
  }
  s.tol = common.tolerance > 0 ? common.tolerance : DefaultTol(problem);
  return s;
}

SearchLocal::SearchLocal(const Problem& problem, const SolveSettings& settings,
                         search::Budget* budget, Clock::time_point t0)
    : problem_(problem),
      settings_(settings),
      budget_(budget),
      t0_(t0),
      app_(MakeApplication(settings)),
      known_(problem) {}

Path SearchLocal::Polished(Path path, const FaceAssignment& faces) const {
  PolishPath(*problem_.solid, problem_.feasibility, faces, &path);
  return path;
}

search::LocalResult SearchLocal::Level(Path path, FaceAssignment faces,
                                       bool* stop, int cap) {
  const LevelOutcome o =
      SolveLevel(*app_, problem_, settings_, budget_, &path, &faces, cap);
  total_rounds_ += o.rounds;
  level_log_.push_back(LevelLog(static_cast<int>(path.rows()), o));
  SearchState state{faces, o.status, o.last, o.stable, Polished(path, faces)};
  if (first_start_.is_null()) {
    first_start_ = {{"energy", PathEnergy(state.polished)},
                    {"rounds", o.rounds},
                    {"iterations", o.iterations},
                    {"status", StatusName(o.status)}};
  }
  if (path.rows() == problem_.num_waypoints) {
    // Known to the cache, so that trials that lead back to it take it.
    LevelOutcome known;
    known.status = o.status;
    known.last = o.last;
    known.stable = o.stable;
    known_.Add(faces, path, {faces, path, known});
  }
  *stop = o.stop;
  search::LocalResult r;
  r.path = std::move(path);
  r.energy = PathEnergy(state.polished);
  r.settled = !o.stop && IsSuccess(o.status);
  r.state = std::move(state);
  return r;
}

search::LocalResult SearchLocal::SolveAt(const Path& start, bool* stop) {
  return Level(start,
               AssignFromPath(*problem_.solid, start, problem_.feasibility),
               stop);
}

search::LocalResult SearchLocal::RefineTo(const search::LocalResult& coarse,
                                          int n, bool* stop) {
  const FaceAssignment faces =
      coarse.state.has_value()
          ? std::any_cast<const SearchState&>(coarse.state).faces
          : AssignFromPath(*problem_.solid, coarse.path, problem_.feasibility);
  FaceAssignment fine;
  Path path = RefinePath(*problem_.solid, problem_.feasibility, coarse.path,
                         faces, n, &fine);
  return Level(std::move(path), std::move(fine), stop);
}

std::vector<int> SearchLocal::LevelCounts(int n) const {
  return Levels(n, settings_.coarse_waypoints, settings_.refine_ratio);
}

double SearchLocal::Screen(Path* candidate) {
  bool stop = false;
  const search::LocalResult r =
      Level(*candidate,
            AssignFromPath(*problem_.solid, *candidate, problem_.feasibility),
            &stop, kScreenCap);
  *candidate = r.path;
  return Failed(r) ? search::Tightened{}.energy : r.energy;
}

search::Tightened SearchLocal::Tighten(Path* candidate, const Path*) {
  bool stop = false;
  const search::LocalResult r = SolveAt(*candidate, &stop);
  *candidate = r.path;
  search::Tightened t;
  if (!Failed(r)) t.energy = r.energy;
  return t;
}

double SearchLocal::Energy(const search::LocalResult& r) const {
  return PathEnergy(OnBoundary(r));
}

bool SearchLocal::Failed(const search::LocalResult& r) const {
  return std::any_cast<const SearchState&>(r.state).status ==
         SolveStatus::kNumericalError;
}

search::LocalResult SearchLocal::Resolve(const Path& start) {
  search::LocalResult r;
  r.path = start;
  SearchState state;
  state.faces = AssignFromPath(*problem_.solid, r.path, problem_.feasibility);
  const LevelOutcome o =
      SolveLevel(*app_, problem_, settings_, budget_, &r.path, &state.faces,
                 kTrialCap, settings_.shared.reuse_settled ? &known_ : nullptr);
  total_rounds_ += o.rounds;
  state.status = o.status;
  state.last = o.last;
  state.stable = o.stable;
  r.settled = IsSuccess(o.status) && o.stable;
  if (r.settled) {
    if (!o.reused) known_.Add(state.faces, r.path, {state.faces, r.path, o});
    state.polished = Polished(r.path, state.faces);
    r.energy = PathEnergy(state.polished);
  }
  r.state = std::move(state);
  return r;
}

Path SearchLocal::OnBoundary(const search::LocalResult& result) const {
  const SearchState& state = std::any_cast<const SearchState&>(result.state);
  if (state.polished.rows() == result.path.rows()) return state.polished;
  return Polished(result.path, state.faces);
}

void SearchLocal::Finish(search::LocalResult best, SolveResult* result) {
  const Solid& solid = *problem_.solid;
  const int n = problem_.num_waypoints;
  SearchState& state = std::any_cast<SearchState&>(best.state);
  Path path = std::move(best.path);
  FaceAssignment faces = std::move(state.faces);
  // A run cut short at a coarse level still returns N waypoints.
  if (path.rows() != n) {
    FaceAssignment fine;
    path = RefinePath(solid, problem_.feasibility, path, faces, n, &fine);
    faces = std::move(fine);
  }
  double polish_move = 0.0;
  if (settings_.polish) {
    polish_move = PolishPath(solid, problem_.feasibility, faces, &path);
  }
  nlohmann::json per_face = nlohmann::json::object();
  for (int m = 0; m < solid.num_faces(); ++m)
    per_face[solid.face(m).name()] = 0;
  for (int i = 1; i + 1 < n; ++i) {
    nlohmann::json& count = per_face[solid.face(faces[i].face).name()];
    count = count.get<int>() + 1;
  }
  const RunOutcome& last = state.last;
  result->status = state.status;
  result->waypoints = std::move(path);
  result->iterations = budget_->used();
  result->details.update({
      {"ipopt_status", ReturnCodeName(last.code)},
      {"iterations", budget_->used()},
      {"kkt_error", last.kkt_error},
      {"constraint_violation", last.constraint_violation},
      {"dual_infeasibility", last.dual_infeasibility},
      {"complementarity", last.complementarity},
      {"assignment_rounds", total_rounds_},
      {"assignment_stable", state.stable},
      {"levels", level_log_},
      {"first_start", first_start_},
      {"tol", settings_.ipopt.contains("tol")
                  ? settings_.ipopt.at("tol").get<double>()
                  : settings_.tol},
      {"polish_max_move", polish_move},
      {"waypoints_per_face", per_face},
      {"time_ms",
       std::chrono::duration<double, std::milli>(Clock::now() - t0_).count()},
  });
  if (last.code == Ipopt::Invalid_Option) {
    result->details["note"] =
        "Ipopt rejected an option at run time (e.g. a linear solver not "
        "built into this Ipopt)";
  }
}

}  // namespace bladepath::ipopt
