#include "problems/blade/airfoil_closing_segment.h"

#include <algorithm>
#include <cmath>

namespace bladepath {
namespace {

constexpr double kEdge = 1e-3;  // chords, as the reader's trailing edge
const double kCornerTurn = std::cos(M_PI / 6.0);

// Whether the outline turns by more than 30 degrees at b (a to b to c).
bool Corner(double ax, double ay, double bx, double by, double cx, double cy) {
  const double ux = bx - ax, uy = by - ay, vx = cx - bx, vy = cy - by;
  return ux * vx + uy * vy <
         kCornerTurn * std::hypot(ux, uy) * std::hypot(vx, vy);
}

}  // namespace

bool OpenDrawnTrailingEdge(AirfoilShape& a) {
  std::vector<double>& x = a.x;
  std::vector<double>& y = a.y;
  const size_t n = x.size();
  if (n < 7 || y.size() != n) return false;
  if (!(x[0] == x[n - 1] && y[0] == y[n - 1] && x[0] >= 1.0 - kEdge)) {
    return false;
  }
  const size_t l = n - 1;
  // The closing segment's halves: steeper than 45 degrees to the chord,
  // one up to the suction side, one down to the pressure side.
  const bool steep = std::abs(x[1] - x[0]) < std::abs(y[1] - y[0]) &&
                     std::abs(x[l - 1] - x[l]) < std::abs(y[l - 1] - y[l]) &&
                     y[1] > y[0] && y[l - 1] < y[l];
  if (!steep || x[1] < 1.0 - kEdge || x[l - 1] < 1.0 - kEdge) return false;
  if (!Corner(x[0], y[0], x[1], y[1], x[2], y[2]) ||
      !Corner(x[l - 2], y[l - 2], x[l - 1], y[l - 1], x[l], y[l])) {
    return false;
  }
  x.erase(x.begin() + l);
  y.erase(y.begin() + l);
  x.erase(x.begin());
  y.erase(y.begin());
  const double nose = *std::min_element(x.begin(), x.end());
  const double te = std::max(x.front(), x.back());
  for (double& v : x) v = nose + (v - nose) * (1.0 - nose) / (te - nose);
  // Exactly 1 at the farther corner, whatever the rounding of the ratio.
  (x.front() >= x.back() ? x.front() : x.back()) = 1.0;
  return true;
}

}  // namespace bladepath
