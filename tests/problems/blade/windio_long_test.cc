// A 1e6-point airfoil loads through the whole reader (parse, caps, outline
// checks), in 9 and in 17 significant digits: the caps admit it. The test
// prints the read's wall time and asserts none (docs/blades.md, "Checks").
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "problems/blade/windio.h"
#include "problems/types.h"
#include "tests/problems/blade/windio_test_util.h"

namespace bladepath {
namespace {

using testing::Data;
using testing::ReadText;
using testing::WriteTemp;

// NACA 0012 with a closed trailing edge (scripts/windio_big_airfoil.py).
double Naca0012(double x) {
  if (x == 1.0) return 0.0;
  return 0.6 * (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x +
                0.2843 * x * x * x - 0.1036 * x * x * x * x);
}

// The minimal blade with airfoil `thin` as an n-point NACA 0012: suction
// side from x = 1 to 0, pressure side back, each at even x steps.
std::string BigAirfoilBlade(int n, int digits) {
  const int upper = n / 2, lower = n - upper;
  std::vector<double> x, y;
  for (int i = 0; i < upper; ++i) {
    x.push_back(1.0 - static_cast<double>(i) / (upper - 1));
    y.push_back(Naca0012(x.back()));
  }
  for (int j = 1; j <= lower; ++j) {
    x.push_back(static_cast<double>(j) / lower);
    y.push_back(-Naca0012(x.back()));
  }
  auto list = [&](const std::vector<double>& v) {
    std::string out = "[";
    char buf[32];
    for (size_t i = 0; i < v.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%s%.*g", i ? ", " : "", digits, v[i]);
      out += buf;
    }
    return out + "]";
  };
  std::string text = ReadText(Data("tests/data/windio_minimal.yaml"));
  const size_t at = text.find("name: thin");
  const size_t x0 = text.find("x: [", at), x1 = text.find('\n', x0);
  const size_t y0 = text.find("y: [", x1), y1 = text.find('\n', y0);
  EXPECT_NE(at, std::string::npos);
  text.replace(y0, y1 - y0, "y: " + list(y));
  text.replace(x0, x1 - x0, "x: " + list(x));
  return text;
}

TEST(WindioLong, MillionPointAirfoilLoads) {
  constexpr int kPoints = 1000000;
  // 2 * 0.6 * (0.2969 * 2/3 - 0.126/2 - 0.3516/3 + 0.2843/4 - 0.1036/5).
  const double area =
      1.2 * (0.2969 * 2.0 / 3.0 - 0.063 - 0.1172 + 0.2843 / 4.0 - 0.1036 / 5.0);
  for (int digits : {9, 17}) {
    const std::string path = WriteTemp("airfoil_1e6_" + std::to_string(digits),
                                       BigAirfoilBlade(kPoints, digits));
    const auto start = std::chrono::steady_clock::now();
    const BladeOuterShape b = ReadWindioBlade(path);
    const std::chrono::duration<double> took =
        std::chrono::steady_clock::now() - start;
    std::printf("ReadWindioBlade, %d digits: %.3f s\n", digits, took.count());
    ASSERT_EQ(b.airfoils.size(), 3u);
    const AirfoilShape& a = b.airfoils[2];
    EXPECT_EQ(a.name, "thin");
    ASSERT_EQ(a.x.size(), static_cast<size_t>(kPoints)) << digits;
    ASSERT_EQ(a.y.size(), a.x.size());
    EXPECT_EQ(a.x.front(), 1.0);
    EXPECT_EQ(a.x.back(), 1.0);
    EXPECT_EQ(*std::min_element(a.x.begin(), a.x.end()), 0.0);
    EXPECT_GT(a.y[1], 0.0);  // suction side first, as given
    // The shoelace area against the closed form: the polygon's error is
    // O(h^1.5) at the nose (h = 2e-6), the digits' far below 1e-6.
    double twice = 0.0;
    for (size_t i = 0; i + 1 < a.x.size(); ++i) {
      twice += a.x[i] * a.y[i + 1] - a.x[i + 1] * a.y[i];
    }
    EXPECT_NEAR(0.5 * twice, area, 1e-6) << digits;
    // The other airfoils read as in the minimal file.
    EXPECT_EQ(b.airfoils[0].x.size(), 13u);
  }
}

// 5e6 nodes and one more, in a key the reader ignores: refused at the line
// of the node past the cap, naming the file.
TEST(WindioLong, NodeCapNamesTheFile) {
  std::string text = ReadText(Data("tests/data/windio_minimal.yaml"));
  text += "extra:\n  - [0";
  for (int i = 1; i < 5000000; ++i) text += i % 100000 ? ",0" : ",0]\n  - [0";
  text += "]\n";
  const std::string path = WriteTemp("node_cap", text);
  testing::ExpectReadError(path, "more than 5000000 YAML nodes");
}

}  // namespace
}  // namespace bladepath
