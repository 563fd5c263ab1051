// ConstraintRowCost's prepared rows (RowPrepass, solvers/ceres/row_prepass.h)
// and the Ceres solve around them: a prepared row is read once, at the points
// it was prepared at, and the iteration callbacks see accepted paths only.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "problems/problem.h"
#include "solvers/ceres/cost_functions.h"
#include "solvers/ceres/local_solve.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

// One row on waypoint 1 whose value counts the set's Evaluate calls: which
// call a residual came from shows in it.
class CountingSet final : public constraints::ConstraintSet {
 public:
  std::string name() const override { return "counting"; }
  std::string metric() const override { return "none"; }
  int num_rows() const override { return 1; }
  int span() const override { return 1; }
  int first_waypoint(int) const override { return 1; }
  double lower(int) const override { return -constraints::kInfinity; }
  double upper(int) const override { return 0.0; }
  constraints::RowEval Evaluate(int, const Vec3*, bool) const override {
    constraints::RowEval e;
    e.value = ++calls;
    e.gradient[0] = 1.0;
    return e;
  }
  mutable int calls = 0;
};

TEST(RowPrepass, APreparedRowIsReadOnceAndOnlyAtItsPoints) {
  const CountingSet set;
  ceres_backend::PenaltyState state;
  const ceres_backend::ConstraintRowCost cost(&set, 0, 1, &state, true);
  Path path(3, 3);
  path << 0, 0, 0, 1, 2, 3, 4, 5, 6;
  const Vec3 at = path.row(1).transpose();
  const Vec3 elsewhere = at + Vec3(0.0, 0.0, 1e-12);
  double r = 0.0;
  const double* params[] = {at.data()};
  const double* other[] = {elsewhere.data()};
  cost.Prepare(path);  // call 1
  ASSERT_TRUE(cost.Evaluate(params, &r, nullptr));
  EXPECT_EQ(r, 1.0);  // Prepare's, no call of its own
  ASSERT_TRUE(cost.Evaluate(params, &r, nullptr));
  EXPECT_EQ(r, 2.0);   // read once: the set again
  cost.Prepare(path);  // call 3
  ASSERT_TRUE(cost.Evaluate(other, &r, nullptr));
  EXPECT_EQ(r, 4.0);  // other points: the set, not Prepare's
  ASSERT_TRUE(cost.Evaluate(params, &r, nullptr));
  EXPECT_EQ(r, 5.0);  // and Prepare's is gone
  EXPECT_EQ(set.calls, 5);
}

// Records the path at every iteration: after a rejected step it must be
// the path of the iteration before. With an evaluation callback Ceres
// writes every point it evaluates into the path, rejected trial points too;
// the stop rules read the path in their callbacks, so Ceres must have put
// the accepted point back by then.
class PathRecorder final : public ceres::IterationCallback {
 public:
  explicit PathRecorder(const Path* path) : path_(path) {}
  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary& s) override {
    if (!s.step_is_successful && !seen.empty()) {
      ++rejected;
      EXPECT_EQ(*path_, seen.back()) << "iteration " << s.iteration;
    }
    seen.push_back(*path_);
    return ceres::SOLVER_CONTINUE;
  }
  std::vector<Path> seen;
  int rejected = 0;

 private:
  const Path* path_;
};

// The robot root problem from a straight line through the cylinder: a path
// that moves far, so that the trust region rejects some steps.
TEST(RowPrepass, CallbacksSeeTheAcceptedPathAfterARejectedStep) {
  const Problem problem =
      LoadProblem(testing::SourcePath("problems/robot/root.json"));
  Path path(problem.num_waypoints, 3);
  for (int i = 0; i < path.rows(); ++i) {
    const double u = static_cast<double>(i) / (path.rows() - 1);
    path.row(i) = ((1.0 - u) * problem.start + u * problem.goal).transpose();
  }
  ceres_backend::PathLeastSquares ls(problem, &path);
  ls.state().sqrt_weight = 1e3;
  PathRecorder recorder(&path);
  ceres_backend::Settings settings;
  settings.linear_solver = "auto";
  settings.dense_max_waypoints = 50;
  settings.function_tolerance = 1e-12;
  Budget budget{CommonOptions{}};
  ls.Run(settings, problem.num_waypoints, &budget, &recorder);
  EXPECT_GT(recorder.seen.size(), 3u);
  EXPECT_GT(recorder.rejected, 0);
}

}  // namespace
}  // namespace bladepath
