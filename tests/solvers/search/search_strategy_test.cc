// The shared search phase (solvers/search/strategy.h) driven over a fake
// local solver with canned energies: which result it keeps, which re-solves
// it asks for, when it stops, and the details it writes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <vector>

#include "problems/metrics.h"
#include "solvers/search/starts.h"
#include "solvers/search/strategy.h"
#include "tests/test_util.h"

namespace bladepath::search {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kN = 9;

// Returns each re-solve's start as its result, with the next canned
// (energy, settled) pair (after the last: a high settled energy). Each
// re-solve spends one iteration of the budget.
// The heuristic searches alone (the proof that can skip them off).
SearchPhaseSettings Heuristics() {
  SearchPhaseSettings s = DefaultSearchPhaseSettings();
  s.proof_search = false;
  return s;
}

class FakeLocalSolver final : public LocalSolver {
 public:
  struct Canned {
    double energy;
    bool settled;
  };
  FakeLocalSolver(Budget* budget, std::deque<Canned> canned)
      : budget_(budget), canned_(std::move(canned)) {}

  LocalResult Resolve(const Path& start) override {
    starts.push_back(start);
    budget_->Add(1);
    Canned c{1e9, true};
    if (!canned_.empty()) {
      c = canned_.front();
      canned_.pop_front();
    }
    LocalResult r;
    r.path = start;
    r.settled = c.settled;
    r.energy = c.settled ? c.energy : kInf;
    r.state = static_cast<int>(starts.size());  // which re-solve
    return r;
  }
  Path OnBoundary(const LocalResult& result) const override {
    return result.path;
  }
  int settled_reuses() const override { return 7; }

  std::vector<Path> starts;

 private:
  Budget* budget_;
  std::deque<Canned> canned_;
};

class SearchStrategyTest : public ::testing::Test {
 protected:
  SearchStrategyTest()
      : problem_(
            ParseProblem(testing::CylinderProblemJson(1.0, kPi, 0.0, kN))) {
    // On the surface near the start for five waypoints, near the goal for
    // four, with one jump through the cylinder between them.
    Path p(kN, 3);
    for (int i = 0; i < kN; ++i) {
      const double phi = i < 5 ? 0.05 * i : kPi - 0.05 * (kN - 1 - i);
      p.row(i) << std::cos(phi), std::sin(phi), 0.5;
    }
    incumbent_.path = p;
    incumbent_.settled = true;
    incumbent_.state = 0;
  }

  // Round the lateral face from the start to the goal, no segment cutting
  // the solid and no corner: the cut search has no move to try.
  static Path Helix() {
    Path p(kN, 3);
    for (int i = 0; i < kN; ++i) {
      const double phi = kPi * i / (kN - 1);
      p.row(i) << std::cos(phi), std::sin(phi), 0.5;
    }
    return p;
  }

  double IncumbentEnergy() const { return PathEnergy(incumbent_.path); }

  Problem problem_;
  LocalResult incumbent_;
};

TEST_F(SearchStrategyTest, SpentBudgetOrUnsettledIncumbentSkipsThePhase) {
  CommonOptions common;
  common.max_iterations = 0;
  Budget spent(common);
  FakeLocalSolver a(&spent, {});
  const SearchPhaseResult r1 =
      RunSearchPhase(problem_, a, Heuristics(), spent, incumbent_);
  EXPECT_FALSE(r1.ran);
  EXPECT_TRUE(a.starts.empty());

  Budget budget{CommonOptions{}};
  FakeLocalSolver b(&budget, {});
  LocalResult unsettled = incumbent_;
  unsettled.settled = false;
  const SearchPhaseResult r2 =
      RunSearchPhase(problem_, b, Heuristics(), budget, unsettled);
  EXPECT_FALSE(r2.ran);
  EXPECT_TRUE(b.starts.empty());
  EXPECT_FALSE(r2.best.settled);
  EXPECT_EQ(r2.settled_reuses, 7);
}

TEST_F(SearchStrategyTest, CutSearchKeepsTheLowerMove) {
  const double e0 = IncumbentEnergy();
  Budget budget{CommonOptions{}};
  FakeLocalSolver fake(&budget, {{1.1 * e0, true}, {0.8 * e0, true}});
  SearchPhaseSettings s = Heuristics();
  s.discrete_start = false;
  const SearchPhaseResult r =
      RunSearchPhase(problem_, fake, s, budget, incumbent_);
  EXPECT_EQ(r.cuts.accepted, 1);
  // Every trial after the kept one is higher; the search ends after a pass
  // without a gain (or its trial limit).
  EXPECT_GT(r.cuts.trials, 2);
  EXPECT_LE(r.cuts.trials, CutSearchSettings{}.max_trials);
  EXPECT_EQ(static_cast<int>(fake.starts.size()), r.cuts.trials);
  EXPECT_EQ(std::any_cast<int>(r.best.state), 2);
  EXPECT_DOUBLE_EQ(r.best.energy, 0.8 * e0);
  EXPECT_EQ(LargestWaypointDistance(r.best.path, fake.starts[1]), 0.0);
}

// The cut search alone, on `path` (a lone jump), with every re-solve higher:
// the starts it asks for and the bridge point of the jump after `j`.
struct CutTrials {
  std::vector<Path> starts;
  Vec3 bridge;
  bool new_face = false;
};
CutTrials RunCutsOnly(const Problem& problem, const Path& path, int j) {
  Budget budget{CommonOptions{}};
  FakeLocalSolver fake(&budget, {});
  SearchPhaseSettings s = Heuristics();
  s.discrete_start = false;
  LocalResult incumbent;
  incumbent.path = path;
  incumbent.settled = true;
  const SearchPhaseResult r =
      RunSearchPhase(problem, fake, s, budget, incumbent);
  EXPECT_EQ(r.cuts.accepted, 0);
  EXPECT_EQ(static_cast<int>(fake.starts.size()), r.cuts.trials);
  CutTrials out;
  out.starts = fake.starts;
  const Vec3 a = path.row(j).transpose();
  const Vec3 b = path.row(j + 1).transpose();
  EXPECT_TRUE(problem.solid->NearestBoundaryPoint(0.5 * (a + b), &out.bridge));
  out.new_face = IsNewFace(*problem.solid, out.bridge, a, b);
  return out;
}

// Starts with some waypoint at `q`.
int StartsThrough(const std::vector<Path>& starts, const Vec3& q) {
  int count = 0;
  for (const Path& p : starts) {
    bool through = false;
    for (int i = 0; i < p.rows(); ++i) {
      through = through || (p.row(i).transpose() - q).norm() < 1e-12;
    }
    count += through;
  }
  return count;
}

TEST_F(SearchStrategyTest, BridgesOnlyOntoAFaceTheJumpSkips) {
  // The fixture's jump passes near the axis: the boundary point nearest
  // its midpoint is on the bottom cap, a face neither end is on. Retreat,
  // advance, both bridges, to_goal and to_start are tried.
  const CutTrials deep = RunCutsOnly(problem_, incumbent_.path, 4);
  EXPECT_TRUE(deep.new_face);
  EXPECT_NEAR(deep.bridge.z(), 0.0, 1e-12);
  EXPECT_EQ(deep.starts.size(), 6u);
  EXPECT_EQ(StartsThrough(deep.starts, deep.bridge), 2);

  // A shallower jump (phi 0.2 -> 1.65 on the unit cylinder): its midpoint
  // is 0.25 below the lateral face and 0.5 above the cap, so the bridge
  // point is on the face both ends are on. The bridges are not tried.
  const Problem shallow =
      ParseProblem(testing::CylinderProblemJson(1.0, 1.8, 0.0, kN));
  Path p(kN, 3);
  for (int i = 0; i < kN; ++i) {
    const double phi = i < 5 ? 0.05 * i : 1.8 - 0.05 * (kN - 1 - i);
    p.row(i) << std::cos(phi), std::sin(phi), 0.5;
  }
  ASSERT_EQ(CutSegments(shallow, p), std::vector<int>{4});
  const CutTrials flat = RunCutsOnly(shallow, p, 4);
  EXPECT_FALSE(flat.new_face);
  EXPECT_NEAR(flat.bridge.head<2>().norm(), 1.0, 1e-9);
  EXPECT_EQ(flat.starts.size(), 4u);
  EXPECT_EQ(StartsThrough(flat.starts, flat.bridge), 0);
}

// Re-solves, in `starts`, from exactly `path`.
int StartsFrom(const std::vector<Path>& starts, const Path& path) {
  int count = 0;
  for (const Path& p : starts) count += LargestWaypointDistance(p, path) == 0;
  return count;
}

TEST_F(SearchStrategyTest, DiscretePathOfAKnownStructureIsNotReSolved) {
  SearchPhaseSettings s = Heuristics();
  s.cut_search = false;
  const auto program = [&](double bound) {
    return DiscretePaths(problem_, DiscreteStartSettings{}, bound).front();
  };
  DiscreteStart d = program(IncumbentEnergy());
  ASSERT_TRUE(d.run);
  ASSERT_EQ(d.path.rows(), kN);
  // The program's path crosses the bottom cap; the fixture's jumps through
  // the cylinder half-way: another structure, so it is re-solved.
  EXPECT_NE(CutSegments(problem_, d.path),
            CutSegments(problem_, incumbent_.path));
  {
    Budget budget{CommonOptions{}};
    FakeLocalSolver fake(&budget, {});
    RunSearchPhase(problem_, fake, s, budget, incumbent_);
    EXPECT_EQ(StartsFrom(fake.starts, d.path), 1);
  }
  // An incumbent across the cap too, its inside waypoints 0.3 along y: in
  // another basin by distance (IsChallenger), but the same faces and cuts
  // as the program's path, which is then not re-solved. The program's
  // sample depends on its bound, the incumbent's energy: `d` is taken at
  // the bound the phase will use.
  LocalResult same = incumbent_;
  for (int k = 0; k < 4; ++k) {
    same.path = d.path;
    same.path.col(1).segment(1, kN - 2).array() += 0.3;
    const DiscreteStart next = program(PathEnergy(same.path));
    if (LargestWaypointDistance(next.path, d.path) == 0) break;
    d = next;
  }
  ASSERT_EQ(
      LargestWaypointDistance(program(PathEnergy(same.path)).path, d.path),
      0.0);
  ASSERT_TRUE(IsChallenger(problem_, d, same.path));
  ASSERT_EQ(CutSegments(problem_, same.path), CutSegments(problem_, d.path));
  for (int i = 0; i < kN; ++i) {
    ASSERT_EQ(problem_.solid->NearestFace(same.path.row(i).transpose()),
              problem_.solid->NearestFace(d.path.row(i).transpose()));
  }
  Budget budget{CommonOptions{}};
  FakeLocalSolver fake(&budget, {});
  const SearchPhaseResult r = RunSearchPhase(problem_, fake, s, budget, same);
  EXPECT_TRUE(r.discrete.run);
  EXPECT_EQ(StartsFrom(fake.starts, d.path), 0);
}

// After a multistart the projected start at N is one more challenger; it
// replaces the incumbent only if lower. From a helix the cut search has
// nothing to try, so it is the first re-solve.
TEST_F(SearchStrategyTest, ProjectedChallengerWinsOnlyIfLower) {
  LocalResult helix = incumbent_;
  helix.path = Helix();
  ASSERT_TRUE(CutMoves(problem_, helix.path).empty());
  const double e0 = PathEnergy(helix.path);
  SearchPhaseSettings s = Heuristics();
  s.discrete_start = false;
  const SearchPhaseSettings off = s;
  s.projected_challenger = true;
  for (const double projected : {0.9 * e0, 1.1 * e0}) {
    Budget budget{CommonOptions{}};
    FakeLocalSolver fake(&budget, {{projected, true}});
    const SearchPhaseResult r =
        RunSearchPhase(problem_, fake, s, budget, helix);
    ASSERT_TRUE(r.ran);
    ASSERT_FALSE(fake.starts.empty());
    EXPECT_TRUE(fake.starts.front() == ProjectedStart(problem_, kN));
    EXPECT_DOUBLE_EQ(r.projected_energy.get<double>(), projected);
    EXPECT_EQ(r.projected_won, projected < e0);
    EXPECT_EQ(std::any_cast<int>(r.best.state), projected < e0 ? 1 : 0);
    EXPECT_DOUBLE_EQ(r.best.energy, std::min(projected, e0));
    // Above the incumbent by more than the margin: not searched further.
    if (projected > e0) {
      EXPECT_EQ(fake.starts.size(), 1u);
    }
    nlohmann::json details;
    WriteSearchDetails(r, &details);
    EXPECT_EQ(details.at("projected_start").at("energy"), r.projected_energy);
    EXPECT_EQ(details.at("projected_start").at("won").get<bool>(),
              r.projected_won);
  }
  // Off by default: no re-solve at all, a null energy.
  Budget budget{CommonOptions{}};
  FakeLocalSolver fake(&budget, {});
  const SearchPhaseResult r =
      RunSearchPhase(problem_, fake, off, budget, helix);
  EXPECT_TRUE(fake.starts.empty());
  EXPECT_TRUE(r.projected_energy.is_null());
  EXPECT_FALSE(r.projected_won);
}

TEST_F(SearchStrategyTest, DetailsHoldEveryKeyOfThePhase) {
  const double e0 = IncumbentEnergy();
  Budget budget{CommonOptions{}};
  FakeLocalSolver fake(&budget, {{0.95 * e0, true}});
  const SearchPhaseResult r =
      RunSearchPhase(problem_, fake, Heuristics(), budget, incumbent_);
  nlohmann::json details = {{"other", 1}};
  WriteSearchDetails(r, &details);
  EXPECT_EQ(details.at("other"), 1);
  EXPECT_EQ(details.at("cut_search").at("trials").get<int>(), r.cuts.trials);
  EXPECT_EQ(details.at("cut_search").at("accepted").get<int>(),
            r.cuts.accepted);
  EXPECT_EQ(details.at("settled_reuses").get<int>(), 7);
  const nlohmann::json& d = details.at("discrete_start");
  EXPECT_TRUE(d.at("run").get<bool>());
  EXPECT_EQ(d.at("run").get<bool>(), r.discrete.run);
  EXPECT_TRUE(d.at("energy").is_number());
  EXPECT_EQ(d.at("resolved_energies"), r.resolved_energies);
  EXPECT_EQ(d.at("won").get<bool>(), r.discrete_won);
  for (const char* key : {"waypoints", "samples", "candidates"}) {
    EXPECT_TRUE(d.at(key).is_number_integer()) << key;
  }
  EXPECT_FALSE(details.contains("detour_start"));
  // Every re-solve is accounted for in the list or the cut search.
  EXPECT_EQ(static_cast<int>(fake.starts.size()),
            r.cuts.trials + static_cast<int>(r.resolved_energies.size()));
}

}  // namespace
}  // namespace bladepath::search
