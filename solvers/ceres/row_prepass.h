#pragma once

#include <ceres/evaluation_callback.h>

#include <vector>

#include "problems/parallel.h"
#include "problems/types.h"
#include "solvers/ceres/cost_functions.h"
#include "solvers/constraints/robot_sets.h"

namespace bladepath::ceres_backend {

// Ceres's evaluations run the residual blocks one after another; the rows
// of the constraint sets (a lofted blade's faces and feet: most of a robot
// solve's time) are independent, so before each evaluation this callback
// evaluates every row on the pooled workers (problems/parallel.h), each
// block on constraints::RowWorker's worker; PathLeastSquares installs it
// where constraints::RowsOnWorkers says so. Each row is still
// evaluated once per Ceres evaluation, at the same points, so the results
// are the same bits for any thread count. (Where a block's residual is not
// finite Ceres stops that evaluation, and the rows after it, evaluated here
// all the same, have seen one call more than on one thread without the
// prepass; the next evaluation prepares them anew either way.)
class RowPrepass final : public ceres::EvaluationCallback {
 public:
  explicit RowPrepass(const Path* path) : path_(path) {}

  void Add(const ConstraintRowCost* cost) { costs_.push_back(cost); }

  // Ceres has written the point to the parameter blocks (the path's rows).
  void PrepareForEvaluation(bool /*jacobians*/,
                            bool /*new_evaluation_point*/) override {
    const int workers = WorkersFor(static_cast<int>(costs_.size()));
    RunPooled(workers, [&](int w, int n) {
      for (const ConstraintRowCost* cost : costs_) {
        if (constraints::RowWorker(cost->first_waypoint(), n) == w) {
          cost->Prepare(*path_);
        }
      }
    });
  }

 private:
  const Path* path_;
  std::vector<const ConstraintRowCost*> costs_;
};

}  // namespace bladepath::ceres_backend
