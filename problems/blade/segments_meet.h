#pragma once

// Exact predicates on 2-D segments for the airfoil outline check
// (windio_airfoil.cc) and its test's all-pairs reference. P is any type
// with double members x and y.

#include <algorithm>

namespace bladepath::segments {

// Twice the signed area of triangle abc: > 0 when c is left of ab.
template <typename P>
double Orient(const P& a, const P& b, const P& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// c lies on segment ab, given it is collinear with it.
template <typename P>
bool Within(const P& a, const P& b, const P& c) {
  return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= c.y && c.y <= std::max(a.y, b.y);
}

// Closed segments ab and cd share a point.
template <typename P>
bool Meet(const P& a, const P& b, const P& c, const P& d) {
  const double d1 = Orient(c, d, a), d2 = Orient(c, d, b);
  const double d3 = Orient(a, b, c), d4 = Orient(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) &&
      ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return true;
  }
  return (d1 == 0 && Within(c, d, a)) || (d2 == 0 && Within(c, d, b)) ||
         (d3 == 0 && Within(a, b, c)) || (d4 == 0 && Within(a, b, d));
}

}  // namespace bladepath::segments
