#pragma once

#include "problems/problem.h"
#include "solvers/constraints/constraint_set.h"

namespace bladepath::constraints {

// The robot's constraint sets for `problem` next to `path` (N x 3, the ends
// fixed): reach (step_max, step_min) and, if the robot gives a clearance,
// the clearance samples. Empty without a robot. Sets whose rows depend on
// the path (clearance's faces) are rebuilt by the caller when the path has
// moved (Ipopt: every outer round; Ceres: every continuation).
// `prune`: leave out clearance samples far from their bound (ClearanceSet),
// for a caller that rebuilds the sets until ChoicesChanged is false; the
// rows of `previous` (an earlier build's sets, optional) are kept.
ConstraintList RobotSets(const Problem& problem,
                         const Eigen::Ref<const Path>& path, bool prune = false,
                         const ConstraintList* previous = nullptr);

// Whether `sets`, rebuilt at `path` as RobotSets(problem, path, prune,
// &sets) would build them, make other choices (choices()).
bool ChoicesChanged(const Problem& problem, const ConstraintList& sets,
                    const Eigen::Ref<const Path>& path, bool prune = false);

}  // namespace bladepath::constraints
