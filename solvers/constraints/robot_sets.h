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

// Whether a solver evaluates `problem`'s rows on the pooled workers
// (problems/parallel.h): with a robot, whose rows (feet, chords) cost far
// more than handing them over (about 10 us an evaluation). Without one the
// rows are the faces' alone, and on a lofted blade the solver reuses their
// jets on its own thread, which a worker's evaluation would leave in the
// worker's cache (the faces keep them per thread): round the IEA-15 trailing
// edge (problems/blades/round-trailing-edge.json) Ceres took 38.6 ms with
// workers against 22.2 ms without, Ipopt 214.3 against 148.3 ms.
inline bool RowsOnWorkers(const Problem& problem) {
  return problem.robot.has_value();
}

// The worker of n that evaluates the rows whose first waypoint is `first`:
// a waypoint's rows of every set on one thread, where its jets are.
inline int RowWorker(int first, int n) { return first % n; }

}  // namespace bladepath::constraints
