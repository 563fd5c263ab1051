// The lower bound every result carries (problems/certify/result_bound.h) and
// search.strategy=global (solvers/search/global_strategy.h).
#include <gtest/gtest.h>

#include <cmath>

#include "problems/certify/branch_bound.h"
#include "problems/certify/result_bound.h"
#include "problems/metrics.h"
#include "tests/test_util.h"

namespace bladepath::certify {
namespace {

using bladepath::testing::CylinderProblemJson;
using bladepath::testing::LoadPart;
using bladepath::testing::SolveWith;

TEST(ResultBound, CylinderResultsEqualTheClosedForm) {
  for (double dtheta : {0.3, 0.5 * M_PI, 0.9 * M_PI}) {
    const Problem p = ParseProblem(CylinderProblemJson(0.8, dtheta, 1.5, 25));
    double closed = 0.0;
    ASSERT_TRUE(ClosedFormOptimalEnergy(p, &closed));
    for (const char* solver : {"ipopt", "ceres"}) {
      const SolveResult r = SolveWith(solver, p);
      ASSERT_TRUE(IsSuccess(r.status)) << solver;
      EXPECT_EQ(r.lower_bound_method, "assignment_dual") << solver << dtheta;
      EXPECT_LE(r.lower_bound, closed) << solver << dtheta;
      EXPECT_NEAR(r.lower_bound, closed, 1e-10 * closed) << solver << dtheta;
    }
  }
}

// A wrap of exactly pi, its balls clear of the caps: the path's own dual
// has a gap there (both ways round are optimal), and every solver's result,
// the infeasible ones too (nn_sa, the straight line), carries the polar bound,
// the closed form to 1e-12. Under pi the path's own dual is tight and stays.
TEST(ResultBound, WrapOfPiCarriesThePolarBound) {
  nlohmann::json j = CylinderProblemJson(0.95, M_PI, 1.0, 22);
  j["start"][2] = 1.0;
  j["goal"][2] = 2.0;
  j["solid"]["z_max"] = 3.0;
  const Problem p = ParseProblem(j);
  double closed = 0.0;
  ASSERT_TRUE(ClosedFormOptimalEnergy(p, &closed));
  for (const std::string& solver : SolverNames()) {
    const SolveResult r = SolveWith(solver, p);
    EXPECT_EQ(r.lower_bound_method, "polar") << solver;
    EXPECT_LE(r.lower_bound, closed) << solver;
    EXPECT_NEAR(r.lower_bound, closed, 1e-12 * closed) << solver;
  }
  const SolveResult under = SolveWith(
      "ceres", ParseProblem(CylinderProblemJson(0.95, 0.5 * M_PI, 1.0, 22)));
  EXPECT_EQ(under.lower_bound_method, "assignment_dual");
}

// Every solver's result, nn_sa's included, carries a bound below the
// certified optimum's path and below every feasible result.
TEST(ResultBound, EverySolverBelowEveryFeasiblePath) {
  for (const char* part : {"root", "middle", "tip"}) {
    const Problem p = LoadPart(part, "outside");
    BranchBoundOptions options;
    options.max_time_s = 20.0;
    const BranchBoundResult proof = BranchAndBound(p, options);
    ASSERT_EQ(proof.best_path.rows(), p.num_waypoints) << part;
    std::vector<SolveResult> results;
    for (const std::string& solver : SolverNames()) {
      results.push_back(SolveWith(solver, p));
      const SolveResult& r = results.back();
      ASSERT_TRUE(std::isfinite(r.lower_bound)) << part << solver;
      EXPECT_LE(r.lower_bound, proof.upper_bound) << part << solver;
    }
    for (const SolveResult& feasible : results) {
      if (feasible.metrics.max_penetration > 1e-9) continue;
      // The energy a path can gain by sitting its penetration inside.
      const double slack =
          4.0 * feasible.metrics.length * feasible.metrics.max_penetration +
          1e-12 * feasible.metrics.energy;
      for (const SolveResult& r : results) {
        EXPECT_LE(r.lower_bound, feasible.metrics.energy + slack) << part;
      }
    }
  }
}

// Above max_free_dual an infeasible path gets no dual bound: on the thin
// cone only the straight line's; on a cylinder the polar bound, which needs
// no path, still holds (its closed form to 1e-11).
TEST(ResultBound, StraightLineWhereNoSoundMethodApplies) {
  Problem p = LoadProblem(bladepath::testing::SourcePath("problems/tip.json"));
  p.num_waypoints = 500;
  ResultBoundOptions options;
  options.max_free_dual = 100;
  const ResultBound b = BoundFromPath(p, StraightLinePath(p), options);
  EXPECT_EQ(b.method, "straight_line");
  EXPECT_FALSE(b.reason.empty());
  const double chord2 = (p.goal - p.start).squaredNorm();
  EXPECT_LE(b.lower_bound, chord2 / (p.num_waypoints - 1));
  EXPECT_GT(b.lower_bound, chord2 / (p.num_waypoints - 1) * (1 - 1e-14));
  const Problem cyl = ParseProblem(CylinderProblemJson(0.8, 0.5, 1.5, 500));
  const ResultBound c = BoundFromPath(cyl, StraightLinePath(cyl), options);
  EXPECT_EQ(c.method, "polar");
  const double closed = CylinderOptimalEnergy(0.8, 0.5, 1.5, 500);
  EXPECT_LE(c.lower_bound, closed);
  EXPECT_NEAR(c.lower_bound, closed, 1e-11 * closed);
}

// Above max_free_dual the path's own multipliers prove 7.2e-4 below Ceres's
// path on the thin cone's tip at N = 10^4 (the KKT estimates at the tip are
// round-off); the capped ascent closes that to the target, and the bound
// stays below the path (feasible) and the certified optimum's upper bound.
TEST(ResultBound, LargeNAscentClosesTheThinConesTip) {
  const Problem p = LoadProblem(
      bladepath::testing::SourcePath("problems/extra/tip-N10000.json"));
  ASSERT_GT(p.num_waypoints - 2, ResultBoundOptions{}.max_free_dual);
  const SolveResult r = SolveWith("ceres", p);
  ASSERT_TRUE(IsSuccess(r.status));
  ASSERT_LE(r.metrics.max_penetration, 1e-9);
  const double e = PathEnergy(r.waypoints);
  EXPECT_EQ(r.lower_bound_method, "assignment_dual") << r.details.dump();
  EXPECT_LE(r.lower_bound, e);
  EXPECT_GE(r.lower_bound, e * (1 - ResultBoundOptions{}.large_gap));
  // A target the multipliers already meet: their proof alone, not tight.
  ResultBoundOptions loose;
  loose.large_gap = 0.1;
  const ResultBound quick = BoundFromPath(p, r.waypoints, loose);
  EXPECT_EQ(quick.method, "assignment_dual");
  EXPECT_LT(quick.lower_bound, e * (1 - 1e-4));
  EXPECT_GT(quick.lower_bound, r.lower_bound * (1 - 1e-3));
}

// The global strategy returns a path within search.gap of the proven bound,
// no worse than the default strategy's.
TEST(GlobalStrategy, MiddlePartCertifiedNoWorseThanTheDefault) {
  const Problem p = LoadPart("middle", "outside");
  for (const char* solver : {"ipopt", "ceres"}) {
    const SolveResult global =
        SolveWith(solver, p, {{"search.strategy", "global"}});
    const SolveResult fallback = SolveWith(solver, p);
    ASSERT_TRUE(IsSuccess(global.status)) << solver;
    EXPECT_EQ(global.details["search_global"]["status"], "certified") << solver;
    EXPECT_GE(global.lower_bound,
              global.details["search_global"]["lower_bound"].get<double>())
        << solver;
    const double e = global.metrics.energy;
    EXPECT_LE((e - global.lower_bound) / e, 1e-6) << solver;
    EXPECT_LE(e, fallback.metrics.energy * (1 + 1e-6)) << solver;
    EXPECT_LE(global.lower_bound, fallback.metrics.energy) << solver;
  }
}

// Under the default search.gap the global strategy proves to the gap at
// which Solver::Solve keeps its bound: the result's bound is the strategy's
// proof, not a second branch and bound from the returned path.
TEST(GlobalStrategy, DefaultGapsProofStandsAsTheResultsBound) {
  const Problem p = LoadPart("middle", "outside");
  for (const char* solver : {"tiny", "ceres"}) {
    const SolveResult r = SolveWith(solver, p);
    ASSERT_TRUE(IsSuccess(r.status)) << solver;
    EXPECT_EQ(r.lower_bound_method, "global_branch_and_bound") << solver;
    EXPECT_EQ(r.details["search_global"]["status"], "certified") << solver;
    const double e = r.metrics.energy;
    EXPECT_LE((e - r.lower_bound) / e, kSettledGap) << solver;
  }
}

TEST(GlobalStrategy, GapOutsideItsRangeIsAnInputError) {
  const Problem p = LoadPart("root", "outside");
  for (const char* gap : {"-1e-3", "1", "1.5"}) {
    EXPECT_THROW(
        SolveWith("ipopt", p,
                  {{"search.strategy", "global"}, {"search.gap", gap}}),
        InputError)
        << gap;
  }
}

}  // namespace
}  // namespace bladepath::certify
