// The leading-edge re-fit of windIO airfoils (problems/blade/airfoil_nose.h): a
// NACA nose restored from its flanks, the reference blades' noses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "problems/blade/airfoil_nose.h"
#include "problems/blade/windio.h"
#include "tests/problems/blade/windio_test_util.h"

namespace bladepath {
namespace {

using testing::Data;

std::string Blade(const std::string& name) {
  return Data("problems/blades/windio/" + name);
}

// Curvature of the circle through outline point i and its neighbours.
double CircleCurvature(const AirfoilShape& a, size_t i) {
  const double ax = a.x[i - 1], ay = a.y[i - 1], bx = a.x[i], by = a.y[i];
  const double cx = a.x[i + 1], cy = a.y[i + 1];
  return 2 * ((bx - ax) * (cy - ay) - (by - ay) * (cx - ax)) /
         (std::hypot(bx - ax, by - ay) * std::hypot(cx - bx, cy - by) *
          std::hypot(cx - ax, cy - ay));
}

size_t LeadingEdge(const AirfoilShape& a) {
  return std::min_element(a.x.begin(), a.x.end()) - a.x.begin();
}

// NACA 00xx (thickness t) on n cosine-spaced stations a side; with `wedge`
// the points within 0.001 chords of the leading edge are moved onto the
// straight lines to it, as a re-interpolation onto a fixed x grid does.
AirfoilShape Naca(double t, int n, bool wedge) {
  auto half = [t](double x) {
    return 5 * t *
           (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x +
            0.2843 * x * x * x - 0.1036 * x * x * x * x);
  };
  AirfoilShape a;
  a.name = "naca";
  for (int i = -n; i <= n; ++i) {
    const double x = 0.5 * (1 - std::cos(3.14159265358979323846 * i / n));
    double y = half(x);
    if (wedge && x < 1e-3) y = half(1e-3) * x / 1e-3;
    a.x.push_back(x);
    a.y.push_back(i < 0 ? y : -y);
  }
  return a;
}

// The leading-edge re-fit restores a NACA nose from its flanks: radius
// 1.1019 t^2 in closed form, to 15 %; a sound nose is left as it is.
TEST(Windio, WedgeNoseIsRefitted) {
  const double t = 0.18, kappa = 1 / (1.1019 * t * t);
  AirfoilShape sound = Naca(t, 200, false);
  const AirfoilShape before = sound;
  EXPECT_FALSE(RefitSpikyNose(sound));
  EXPECT_EQ(sound.x, before.x);
  AirfoilShape wedge = Naca(t, 200, true);
  const std::vector<double> wedge_y = wedge.y;
  const size_t le = LeadingEdge(wedge);
  EXPECT_GT(CircleCurvature(wedge, le), 5 * kappa);
  EXPECT_TRUE(RefitSpikyNose(wedge));
  EXPECT_NEAR(CircleCurvature(wedge, le), kappa, 0.15 * kappa);
  EXPECT_EQ(wedge.y, wedge_y);
}

// On the reference blades: the sections re-sampled onto a fixed x grid are
// re-fitted (their noses then curve positively, at most 50 per chord, and
// do not trigger the criterion again); no leading edge curves more than 60
// per chord (DU08-W-210's sound nose: 51).
TEST(Windio, ReferenceNoses) {
  for (const char* file :
       {"IEA-15-240-RWT.windIO1.yaml", "IEA-15-240-RWT.windIO2.yaml",
        "IEA-3.4-130-RWT.windIO1.yaml"}) {
    const BladeOuterShape b = ReadWindioBlade(Blade(file));
    for (const AirfoilShape& a : b.airfoils) {
      AirfoilShape again = a;
      EXPECT_FALSE(RefitSpikyNose(again)) << file << " " << a.name;
      const size_t le = LeadingEdge(a);
      EXPECT_LT(CircleCurvature(a, le), 60.0) << file << " " << a.name;
    }
    for (const char* name :
         {"FFA-W3-211", "FFA-W3-241", "FFA-W3-301", "FFA-W3-360"}) {
      for (const AirfoilShape& a : b.airfoils) {
        if (a.name != name) continue;
        for (size_t i = 1; i + 1 < a.x.size(); ++i) {
          if (a.x[i] > 0.05) continue;
          const double k = CircleCurvature(a, i);
          EXPECT_GT(k, 0.0) << name << " point " << i;
          EXPECT_LT(k, 50.0) << name << " point " << i;
        }
      }
    }
  }
}

}  // namespace
}  // namespace bladepath
