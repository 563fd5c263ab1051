// The outline check's sweep against the all-pairs test it replaces, on
// random outlines with and without crossings, touches and shared vertices.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "problems/blade/segments_meet.h"
#include "problems/blade/windio_airfoil.h"
#include "problems/types.h"

namespace bladepath {
namespace {

struct P {
  double x, y;
};

using segments::Meet;
using segments::Orient;

// The quadratic reference: the closed polygon (no repeated neighbours) is
// simple iff no edge doubles back on the next and no two edges that are not
// neighbours share a point.
bool SimpleByAllPairs(const std::vector<P>& p) {
  const size_t m = p.size();
  for (size_t i = 0; i < m; ++i) {
    const P &a = p[i], &b = p[(i + 1) % m], &c = p[(i + 2) % m];
    const double dot = (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y);
    if (Orient(a, b, c) == 0 && dot < 0) return false;
    for (size_t j = i + 2; j < m; ++j) {
      if (i == 0 && j == m - 1) continue;
      if (Meet(a, b, p[j], p[(j + 1) % m])) return false;
    }
  }
  return true;
}

// An outline from the trailing edge round a thin ellipse, its aft points
// (x > 0.1, clear of the nose the reader may re-fit) moved at random on a
// coarse grid, so that collinear points, shared vertices and touches occur.
AirfoilShape RandomOutline(std::mt19937* rng, int n, int moves) {
  AirfoilShape a;
  a.name = "random";
  for (int i = 0; i <= n; ++i) {
    const double t = 2.0 * M_PI * i / n;
    const double x = 0.5 * (1.0 + std::cos(t)), y = 0.15 * std::sin(t);
    const bool aft = x > 0.1;  // on the grid; the nose as it is
    a.x.push_back(aft ? std::round(40.0 * x) / 40.0 : x);
    a.y.push_back(aft ? std::round(40.0 * y) / 40.0 : y);
  }
  std::uniform_int_distribution<int> index(1, n - 1), cell(0, 40);
  for (int k = 0; k < moves; ++k) {
    const int i = index(*rng);
    if (a.x[i] <= 0.1) continue;
    a.x[i] = std::max(0.15, cell(*rng) / 40.0);
    a.y[i] = (cell(*rng) - 20) / 80.0;
  }
  return a;
}

TEST(AirfoilSimple, SweepAgreesWithAllPairs) {
  std::mt19937 rng(24);
  int simple = 0, not_simple = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    AirfoilShape a = RandomOutline(&rng, 24 + 2 * (trial % 20), trial % 4);
    // The reference on the reader's polygon: exact repeats dropped, the
    // closing repeat too.
    std::vector<P> p;
    for (size_t i = 0; i < a.x.size(); ++i) {
      if (!p.empty() && p.back().x == a.x[i] && p.back().y == a.y[i]) continue;
      p.push_back({a.x[i], a.y[i]});
    }
    if (p.front().x == p.back().x && p.front().y == p.back().y) p.pop_back();
    double area = 0.0;
    for (size_t i = 0; i < p.size(); ++i) {
      const P &u = p[i], &v = p[(i + 1) % p.size()];
      area += 0.5 * (u.x * v.y - v.x * u.y);
    }
    if (std::abs(area) < 1e-6) continue;  // refused for another reason
    const bool want = SimpleByAllPairs(p);
    bool got = true;
    try {
      CheckAndOrientAirfoil(a, "a");
    } catch (const InputError& e) {
      got = false;
      const std::string what = e.what();
      EXPECT_TRUE(what.find("crosses") != std::string::npos ||
                  what.find("touches") != std::string::npos ||
                  what.find("doubles back") != std::string::npos)
          << what;
    }
    EXPECT_EQ(got, want) << "trial " << trial;
    (want ? simple : not_simple) += 1;
  }
  // Both kinds were tried.
  EXPECT_GT(simple, 300);
  EXPECT_GT(not_simple, 300);
}

}  // namespace
}  // namespace bladepath
