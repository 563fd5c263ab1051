#pragma once

// Central differences of a constraint row over two waypoints (a step's
// clearance row), against the gradient the row returns.
#include <gtest/gtest.h>

#include "problems/types.h"
#include "solvers/constraints/constraint_set.h"

namespace bladepath::testing {

// Each of the 6 coordinates stepped by +-h; the difference quotient is
// within `tol` of the row's gradient there.
inline void ExpectRowGradient(const constraints::ConstraintSet& set, int row,
                              const Vec3* points, double h, double tol) {
  const constraints::RowEval e = set.Evaluate(row, points, true);
  for (int k = 0; k < 6; ++k) {
    Vec3 plus[2] = {points[0], points[1]};
    Vec3 minus[2] = {points[0], points[1]};
    plus[k / 3][k % 3] += h;
    minus[k / 3][k % 3] -= h;
    const double fd = (set.Evaluate(row, plus, false).value -
                       set.Evaluate(row, minus, false).value) /
                      (2 * h);
    EXPECT_NEAR(e.gradient[k], fd, tol) << "row " << row << " d/dx" << k;
  }
}

}  // namespace bladepath::testing
