#pragma once

#include <ceres/evaluation_callback.h>

#include <vector>

#include "problems/parallel.h"
#include "problems/problem.h"
#include "problems/types.h"
#include "solvers/ceres/cost_functions.h"

namespace bladepath::ceres_backend {

// Ceres's evaluations run the residual blocks one after another; the rows
// of the constraint sets (a lofted blade's faces and feet: most of a robot
// solve's time) are independent, so before each evaluation this callback
// evaluates every row on the pooled workers (problems/parallel.h), worker w
// of n taking the blocks whose first waypoint is w modulo n (a waypoint's
// rows share its jets, which the faces keep per thread). Each row is still
// evaluated once per Ceres evaluation, at the same points, so the results
// are the same bits for any thread count. (Where a block's residual is not
// finite Ceres stops that evaluation, and the rows after it, evaluated here
// all the same, have seen one call more than on one thread without the
// prepass; the next evaluation prepares them anew either way.)
class RowPrepass final : public ceres::EvaluationCallback {
 public:
  explicit RowPrepass(const Path* path) : path_(path) {}

  // With a robot: its sets' rows (feet, chord clearance) cost far more than
  // handing them to a worker (about 10 us an evaluation). Without one the
  // rows are the faces' alone, and on a lofted blade the main thread reuses
  // their jets (its manifold steps on_surface), which a worker's evaluation
  // would leave in the worker's cache: round the IEA-15 trailing edge
  // (problems/blades/round-trailing-edge.json) Ceres took 38.6 ms with the
  // prepass against 22.2 without, medians of 7.
  static bool Pays(const Problem& problem) { return problem.robot.has_value(); }

  void Add(const ConstraintRowCost* cost) { costs_.push_back(cost); }
  bool empty() const { return costs_.empty(); }

  // Ceres has written the point to the parameter blocks (the path's rows).
  void PrepareForEvaluation(bool /*jacobians*/,
                            bool /*new_evaluation_point*/) override {
    const int workers = WorkersFor(static_cast<int>(costs_.size()));
    RunPooled(workers, [&](int w, int n) {
      for (const ConstraintRowCost* cost : costs_) {
        if (cost->first_waypoint() % n == w) cost->Prepare(*path_);
      }
    });
  }

 private:
  const Path* path_;
  std::vector<const ConstraintRowCost*> costs_;
};

}  // namespace bladepath::ceres_backend
