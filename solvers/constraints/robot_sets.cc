#include "solvers/constraints/robot_sets.h"

#include <string>
#include <vector>

#include "solvers/constraints/clearance.h"
#include "solvers/constraints/foot.h"
#include "solvers/constraints/reach.h"

namespace bladepath::constraints {

ConstraintList RobotSets(const Problem& problem,
                         const Eigen::Ref<const Path>& path, bool prune,
                         const ConstraintList* previous) {
  ConstraintList sets;
  if (!problem.robot) return sets;
  const Robot& robot = *problem.robot;
  const int n = static_cast<int>(path.rows());
  sets.push_back(std::make_shared<ReachSet>(n, robot.step_max, robot.step_min));
  // A previous build's choices of the set `name`, to keep its rows.
  const auto kept = [previous](const std::string& name) {
    std::vector<int> keep;
    if (previous == nullptr) return keep;
    for (const auto& set : *previous) {
      if (set->name() == name) keep = set->choices();
    }
    return keep;
  };
  const std::vector<int> feet = kept("foot");
  sets.push_back(std::make_shared<FootSet>(
      *problem.solid, path, robot.foot_radius, robot.foot_tolerance, prune,
      feet.empty() ? nullptr : &feet,
      problem.feasibility == Feasibility::kOutside));
  if (robot.clearance) {
    const std::vector<int> keep = kept("clearance");
    sets.push_back(
        std::make_shared<ClearanceSet>(*problem.solid, path, *robot.clearance,
                                       prune, keep.empty() ? nullptr : &keep));
  }
  return sets;
}

bool ChoicesChanged(const Problem& problem, const ConstraintList& sets,
                    const Eigen::Ref<const Path>& path, bool prune) {
  const ConstraintList now = RobotSets(problem, path, prune, &sets);
  if (now.size() != sets.size()) return true;
  for (size_t k = 0; k < sets.size(); ++k) {
    if (now[k]->choices() != sets[k]->choices()) return true;
  }
  return false;
}

}  // namespace bladepath::constraints
