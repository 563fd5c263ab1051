#pragma once

// The Ipopt backend as search::Solve's backend (solvers/search/backend.h):
// a solve is the outer face-assignment loop at one waypoint count, refined
// level to level on its faces (RefinePath); a search re-solve starts from
// the start's own assignment, capped per effort, reusing the results it has
// settled; the finish polishes onto the faces.

#include <coin/IpIpoptApplication.hpp>
#include <nlohmann/json.hpp>

#include "problems/problem.h"
#include "solvers/ipopt/ipopt_local.h"
#include "solvers/search/backend.h"

namespace bladepath::ipopt {

// The settings of one solve from its resolved options.
SolveSettings ReadSolveSettings(const Problem& problem,
                                const nlohmann::json& options,
                                const CommonOptions& common);

// What a search::LocalResult of this backend carries.
struct SearchState {
  FaceAssignment faces;
  SolveStatus status = SolveStatus::kNumericalError;  // of the solve
  RunOutcome last;
  bool stable = false;
  Path polished;  // the path polished on `faces` (OnBoundary)
};

class SearchLocal final : public search::Backend {
 public:
  SearchLocal(const Problem& problem, const SolveSettings& settings,
              search::Budget* budget, Clock::time_point t0);

  search::LocalResult Resolve(const Path& start) override;
  Path OnBoundary(const search::LocalResult& result) const override;
  int settled_reuses() const override { return known_.reuses; }

  search::LocalResult SolveAt(const Path& start, bool* stop) override;
  search::LocalResult RefineTo(const search::LocalResult& coarse, int n,
                               bool* stop) override;
  std::vector<int> LevelCounts(int n) const override;
  int SurfacePathCount(int n) const override { return n; }
  double Screen(Path* candidate) override;
  search::Tightened Tighten(Path* candidate, const Path*) override;
  double Energy(const search::LocalResult& r) const override;
  bool Failed(const search::LocalResult& r) const override;
  void Finish(search::LocalResult best, SolveResult* result) override;

 private:
  Path Polished(Path path, const FaceAssignment& faces) const;
  // The first stage's solve of `path` from `faces`, uncapped (or capped).
  search::LocalResult Level(Path path, FaceAssignment faces, bool* stop,
                            int cap = -1);

  const Problem& problem_;
  const SolveSettings& settings_;
  search::Budget* budget_;
  Clock::time_point t0_;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  int total_rounds_ = 0;
  KnownResults known_;
  nlohmann::json level_log_ = nlohmann::json::array();
  nlohmann::json first_start_;
};

}  // namespace bladepath::ipopt
