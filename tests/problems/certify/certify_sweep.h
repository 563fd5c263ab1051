#pragma once
// The random problems and feasible paths that try to break the bounds:
// shared by certify_bound_test.cc and the long sweep, certify_long_test.cc.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>

#include "problems/certify/branch_bound.h"
#include "problems/certify/certificate.h"
#include "problems/certify/check.h"
#include "problems/metrics.h"
#include "tests/test_util.h"

namespace bladepath::certify::sweep {

using bladepath::testing::LoadPart;
using bladepath::testing::SolveWith;

// The first-order energy a path could gain over the true feasible set by
// sitting up to its own tolerance off the boundary.
inline double Slack(const Problem& problem, const Path& path) {
  const Metrics m = ComputeMetrics(*problem.solid, path);
  const double off = problem.feasibility == Feasibility::kOnSurface
                         ? m.max_surface_gap
                         : m.max_penetration;
  return 4.0 * m.length * off + 1e-12 * m.energy;
}

// Feasible paths about `problem`: random waypoints moved onto the solid,
// and the best path perturbed and moved back.
inline std::vector<Path> FeasiblePaths(const Problem& problem, const Path& best,
                                       std::mt19937* rng, int count) {
  std::vector<Path> paths;
  const BoundingBox& box = problem.solid->bounding_box();
  const Vec3 lo = box.min - 0.2 * (box.max - box.min);
  const Vec3 hi = box.max + 0.2 * (box.max - box.min);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int k = 0; k < count; ++k) {
    Path p = StraightLinePath(problem);
    const bool near = k % 2 == 1 && best.rows() == problem.num_waypoints;
    const double sigma = 1e-3 * std::pow(10.0, -(k % 4)) * problem.Size();
    for (int i = 1; i + 1 < problem.num_waypoints; ++i) {
      Vec3 x;
      if (near) {
        x = best.row(i).transpose() +
            sigma * Vec3(normal(*rng), normal(*rng), normal(*rng));
      } else {
        x = lo + Vec3(u(*rng), u(*rng), u(*rng)).cwiseProduct(hi - lo);
        x = problem.solid->ProjectOntoBoundary(x);
      }
      p.row(i) = x.transpose();
    }
    Path feasible;
    double e;
    if (MakeFeasible(problem, p, &feasible, &e)) paths.push_back(feasible);
  }
  return paths;
}

// Checks the bound against feasible paths; returns the result.
inline CertifyResult ExpectValid(const Problem& problem, double tol,
                                 std::mt19937* rng, int paths = 8,
                                 double max_time_s = 2.0) {
  BranchBoundOptions options;
  options.tol = tol;
  options.max_time_s = max_time_s;
  const CertifyResult r = Certify(problem, options);
  EXPECT_TRUE(std::isfinite(r.lower_bound)) << problem.name << r.reason;
  if (r.best_path.rows() == problem.num_waypoints) {
    EXPECT_LE(r.lower_bound,
              PathEnergy(r.best_path) + Slack(problem, r.best_path))
        << problem.name;
  }
  for (const Path& p : FeasiblePaths(problem, r.best_path, rng, paths)) {
    EXPECT_LE(r.lower_bound, PathEnergy(p) + Slack(problem, p))
        << problem.name << " " << FeasibilityName(problem.feasibility);
  }
  return r;
}

// A random cylinder, elliptic cone or cambered segment with start and goal
// on its boundary.
inline Problem RandomProblem(std::mt19937* rng, int index) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  nlohmann::json solid;
  switch (index % 3) {
    case 0:
      solid = {{"type", "cylinder"},
               {"radius", 0.3 + 1.2 * u(*rng)},
               {"z_min", 0.0},
               {"z_max", 3.0}};
      break;
    case 1: {
      const double apex = 4.0 + 4.0 * u(*rng);
      solid = {{"type", "elliptic_cone"},
               {"semi_axis_a", 0.2 + 0.8 * u(*rng)},
               {"semi_axis_b", 0.05 + 0.45 * u(*rng)},
               {"apex_z", apex},
               {"z_min", 0.0},
               {"z_max", std::min(3.5, apex - 0.5)}};
      break;
    }
    default: {
      const double rise = 0.1 + 0.3 * u(*rng);
      const double drop = 0.05 + 0.15 * u(*rng);
      solid = {{"type", "cambered_segment"},
               {"chord", 1.0 + 1.5 * u(*rng)},
               {"suction_rise", rise},
               {"pressure_drop", drop},
               {"pressure_sag", (0.1 + 0.8 * u(*rng)) * (rise + drop)},
               {"z_min", 0.0},
               {"z_max", 3.0}};
    }
  }
  Problem p;
  p.name = "random-" + std::to_string(index);
  p.solid = MakeSolid(solid);
  p.feasibility = index % 2 ? Feasibility::kOnSurface : Feasibility::kOutside;
  p.num_waypoints = 4 + static_cast<int>(9 * u(*rng));
  const BoundingBox& box = p.solid->bounding_box();
  auto point = [&] {
    const Vec3 x =
        box.min +
        Vec3(u(*rng), u(*rng), u(*rng)).cwiseProduct(box.max - box.min);
    // Off the caps: a point a little outside the side, at a random height.
    return p.solid->ProjectOntoBoundary(x + 2.0 * (x - Vec3(0, 0, x.z())));
  };
  do {
    p.start = point();
    p.goal = point();
  } while ((p.start - p.goal).norm() < 0.1 * p.Size());
  return p;
}

// Certifies `count` random problems at `tol`; every `solve_every`-th is
// also solved by Ipopt and Ceres, whose results must not be below the bound.
inline void Sweep(int count, unsigned seed, double tol, int solve_every) {
  std::mt19937 rng(seed);
  int certified = 0;
  std::map<std::string, int> reasons;
  for (int k = 0; k < count; ++k) {
    const Problem p = RandomProblem(&rng, k);
    const CertifyResult r = ExpectValid(p, tol, &rng, 6, 1.0);
    certified += r.status == CertifyStatus::kCertified;
    if (r.status != CertifyStatus::kCertified) {
      ++reasons[std::string(CertifyStatusName(r.status)) + ": " + r.reason];
      if (std::getenv("CERTIFY_DEBUG")) {  // which problems, to study them
        std::printf("%s %s %s N=%d gap=%.3g nodes=%ld\n", p.name.c_str(),
                    p.solid->type().c_str(), FeasibilityName(p.feasibility),
                    p.num_waypoints,
                    (r.upper_bound - r.lower_bound) / r.upper_bound, r.nodes);
      }
    }
    if (k % solve_every != 0) continue;
    for (const char* solver : {"ipopt", "ceres"}) {
      const SolveResult s = SolveWith(solver, p);
      if (s.waypoints.rows() != p.num_waypoints) continue;
      const Metrics m = ComputeMetrics(*p.solid, s.waypoints);
      const bool feasible =
          m.max_penetration <= 1e-9 &&
          (p.feasibility == Feasibility::kOutside || m.max_surface_gap <= 1e-9);
      if (!feasible) continue;
      EXPECT_LE(r.lower_bound, m.energy + Slack(p, s.waypoints))
          << p.name << " " << solver;
      // The result's own bound (Solver::Solve, result_bound.h) holds too.
      EXPECT_LE(s.lower_bound, m.energy + Slack(p, s.waypoints))
          << p.name << " " << solver << " " << s.lower_bound_method;
      if (r.best_path.rows() == p.num_waypoints) {
        EXPECT_LE(s.lower_bound,
                  PathEnergy(r.best_path) + Slack(p, r.best_path))
            << p.name << " " << solver << " " << s.lower_bound_method;
      }
    }
  }
  ::testing::Test::RecordProperty("certified", certified);
  std::printf("certified %d of %d at tol %g\n", certified, count, tol);
  for (const auto& [reason, n] : reasons)
    std::printf("  %d x %s\n", n, reason.c_str());
  // Most random problems certify; the rest (wraps about pi, limits) still
  // gave valid bounds above.
  EXPECT_GE(certified, count / 2);
}
}  // namespace bladepath::certify::sweep
