#pragma once

// The results one solve's searches have settled. Each is stored under the
// states (face assignment and path) it is known to follow from; most search
// trials lead back to one of them, and the rest of a local solve depends
// only on that state, so a run that reaches such a state takes the result
// instead of re-deriving it.

#include <utility>
#include <vector>

#include "problems/metrics.h"
#include "problems/problem.h"
#include "solvers/search/discrete_program.h"
#include "solvers/search/face_assignment.h"

namespace bladepath::search {

template <typename Result>
class SettledCache {
 public:
  // A state is reached within kSameStateDistance x the part's size.
  explicit SettledCache(const Problem& problem)
      : reach_(kSameStateDistance * problem.Size()) {}

  // `keys`: the states `result` follows from.
  void Add(const std::vector<std::pair<FaceAssignment, Path>>& keys,
           Result result) {
    results_.push_back(std::move(result));
    for (const auto& [faces, path] : keys) {
      entries_.push_back({faces, path, results_.size() - 1});
    }
  }
  void Add(const FaceAssignment& faces, const Path& path, Result result) {
    Add({{faces, path}}, std::move(result));
  }

  // The result of a state on `faces` whose free waypoints lie within reach
  // of `free` (the free waypoints 1..N-2 of a path), or null; valid until
  // the next Add.
  const Result* Find(const FaceAssignment& faces,
                     const Eigen::Ref<const Path>& free) const {
    for (const Entry& e : entries_) {
      if (!SameAssignment(faces, e.faces) || free.rows() + 2 != e.path.rows()) {
        continue;
      }
      if (LargestWaypointDistance(free, e.path.middleRows(1, free.rows())) <=
          reach_) {
        return &results_[e.result];
      }
    }
    return nullptr;
  }
  // Any state on `faces`.
  bool Any(const FaceAssignment& faces) const {
    for (const Entry& e : entries_) {
      if (SameAssignment(faces, e.faces)) return true;
    }
    return false;
  }

  int reuses = 0;  // results taken, counted by the caller

 private:
  struct Entry {
    FaceAssignment faces;
    Path path;
    size_t result;
  };
  double reach_;
  std::vector<Result> results_;
  std::vector<Entry> entries_;
};

}  // namespace bladepath::search
