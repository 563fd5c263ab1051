#pragma once

#include <limits>
#include <vector>

#include "problems/certify/polar.h"

namespace bladepath::certify {

// The polar bound (polar.h) for every path of an assignment, by cases on
// which free waypoints lie inside the cylinder's radius. A waypoint can do
// so only where it is assigned to another face, or is unassigned and its
// Cauchy-Schwarz ball at `energy` (ball.h) reaches another face: it is then
// beyond that face (F <= 0), which for a plane z = h (a cap) bounds its
// height. Either no waypoint is inside the radius (PolarBound), or m1 <= m2
// are the first and the last that are:
// - every step outside m1..m2 has both ends at radius >= R, as in
//   PolarBound;
// - the k = m2 - m1 + 2 steps from m1's predecessor a to m2's successor b
//   have, by Cauchy-Schwarz on their horizontal parts,
//   sum |dp_xy|^2 >= |b_xy - a_xy|^2 / k >= 2 r_a r_b (1 - cos delta) / k:
//   one angular step of coefficient 2 r_a r_b / k;
// - the heights add sum dz^2 with z at m1 and at m2 in their faces'
//   ranges: at least the larger of the two one-constraint minima,
//   dz^2 / n + n / (j (n - j)) dist(z_line(j), range)^2 at path point j.
// The bound is the least over the cases. A path that dips below a cap
// pays in height what its shortcut saves in angle.
class PolarCases {
 public:
  // `face` must be a circular cylinder of qp (IsCircularCylinder).
  PolarCases(const QuadricPath& qp, int face);

  // A lower bound, sound in floating point, on min(energy, E) over every
  // path of assignment sigma (PolarBound where no waypoint is open). Where
  // that bound is below `stop_below` it may return any value below it
  // instead (the cases stop there).
  double Bound(const Assignment& sigma, double energy,
               double stop_below = -std::numeric_limits<double>::infinity());

  // PolarBound(qp, face), computed once.
  double polar() const { return base_; }

 private:
  // Heights z in [lo, hi] a waypoint beyond one face may take.
  struct Range {
    double lo;
    double hi;
  };
  Range HeightRange(int face) const;
  // The second term of the one-constraint minimum at free waypoint i.
  double Extra(int i, const Range& r) const;
  // AngularBound of the steps of a case whose run has k steps, from the
  // start (at_start) or from the cylinder, to the goal or to it; memoised.
  double Run(int k, bool at_start, bool at_goal);

  const QuadricPath& qp_;
  int face_;
  PolarRadii radii_;
  double base_;   // PolarBound
  double axial_;  // AxialBound
  std::vector<double> runs_;
};

}  // namespace bladepath::certify
