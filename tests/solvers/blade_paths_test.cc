// Paths on a real blade (IEA-15's loft) through the shared search: the two
// constrained backends reach the same optimum where the path has to choose
// which way round the section to go.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "problems/metrics.h"
#include "problems/problem.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

Problem Blade(const std::string& name) {
  return LoadProblem(testing::SourcePath("problems/blades/" + name + ".json"));
}

// The chord from suction to pressure side cuts through the section: Ipopt's
// projected start settles round the trailing edge, 52 % longer, unless it
// starts from the surface path (the default).
TEST(BladePaths, RoundTheLeadingEdgeBothBackendsAgree) {
  const Problem p = Blade("round-leading-edge");
  const SolveResult ipopt = testing::SolveWith("ipopt", p);
  const SolveResult ceres = testing::SolveWith("ceres", p);
  ASSERT_TRUE(IsSuccess(ipopt.status)) << StatusName(ipopt.status);
  ASSERT_TRUE(IsSuccess(ceres.status)) << StatusName(ceres.status);
  const double best = std::min(ipopt.metrics.energy, ceres.metrics.energy);
  EXPECT_LE(ipopt.metrics.energy, best * (1 + kOptimumGap));
  EXPECT_LE(ceres.metrics.energy, best * (1 + kOptimumGap));
  EXPECT_LE(ipopt.metrics.max_penetration, 1e-9);
  EXPECT_LE(ceres.metrics.max_penetration, 1e-9);
  EXPECT_EQ(ipopt.details.at("init"), "surface_path");
}

}  // namespace
}  // namespace bladepath
