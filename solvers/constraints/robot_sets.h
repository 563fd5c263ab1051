#pragma once

#include "problems/problem.h"
#include "solvers/constraints/constraint_set.h"

namespace bladepath::constraints {

// The robot's constraint sets for `problem` next to `path` (N x 3, the ends
// fixed): reach (step_max, step_min) and, if the robot gives a clearance,
// the clearance samples. Empty without a robot. Sets whose rows depend on
// the path (clearance's faces) are rebuilt by the caller when the path has
// moved (Ipopt: every outer round; Ceres: every continuation).
ConstraintList RobotSets(const Problem& problem,
                         const Eigen::Ref<const Path>& path);

// Whether `sets`, rebuilt at `path`, would make other choices (choices()).
bool ChoicesChanged(const Problem& problem, const ConstraintList& sets,
                    const Eigen::Ref<const Path>& path);

}  // namespace bladepath::constraints
