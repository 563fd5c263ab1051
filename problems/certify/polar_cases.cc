#include "problems/certify/polar_cases.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "problems/certify/ball.h"
#include "problems/certify/rounding.h"

namespace bladepath::certify {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

PolarCases::PolarCases(const QuadricPath& qp, int face)
    : qp_(qp),
      face_(face),
      radii_(RadiiBelow(qp, face)),
      base_(PolarBound(qp, face)),
      axial_(AxialBound(qp)),
      runs_(4 * static_cast<size_t>(qp.num_free + 2),
            std::numeric_limits<double>::quiet_NaN()) {}

PolarCases::Range PolarCases::HeightRange(int face) const {
  const QuadricCoefficients& q = qp_.faces[face];
  // A plane z = -c / b_z: beyond it (F = b_z z + c <= 0) is a half-line.
  if (!q.A.isZero(0.0) || q.b.x() != 0.0 || q.b.y() != 0.0 || q.b.z() == 0.0) {
    return {-kInf, kInf};
  }
  const double h = -q.c / q.b.z();
  return q.b.z() > 0.0 ? Range{-kInf, AboveRounded(h)}
                       : Range{BelowRounded(h), kInf};
}

double PolarCases::Extra(int i, const Range& r) const {
  const int n = qp_.num_free + 1;
  const double j = i + 1.0;  // the waypoint's path point
  const double zs = qp_.start.z(), zg = qp_.goal.z();
  const double line = zs + (j / n) * (zg - zs);
  // Four roundings, each within u of a value below 2 |zs| + |zg|.
  const double err =
      AboveRounded(Gamma(8) * (2.0 * std::abs(zs) + std::abs(zg)));
  double d = 0.0;
  if (r.lo > -kInf) {
    d = std::max(d, BelowRounded(BelowRounded(r.lo - line) - err));
  }
  if (r.hi < kInf) {
    d = std::max(d, BelowRounded(BelowRounded(line - r.hi) - err));
  }
  if (!(d > 0.0)) return 0.0;
  // j (n - j) is an exact integer.
  const double w = BelowRounded(n / (j * (n - j)));
  return BelowRounded(BelowRounded(d * d) * w);
}

double PolarCases::Run(int k, bool at_start, bool at_goal) {
  double& memo = runs_[4 * static_cast<size_t>(k) + 2 * at_start + at_goal];
  if (!std::isnan(memo)) return memo;
  const int n = qp_.num_free + 1;
  const double ra = at_start ? radii_.start : radii_.cylinder;
  const double rb = at_goal ? radii_.goal : radii_.cylinder;
  const double R = radii_.cylinder;
  AngularSteps steps;
  steps.c.push_back(BelowRounded(BelowRounded(2.0 * ra * rb) / k));
  steps.count.push_back(1.0);
  int mid = n - k;
  if (!at_start) {
    steps.c.push_back(BelowRounded(2.0 * radii_.start * R));
    steps.count.push_back(1.0);
    --mid;
  }
  if (!at_goal) {
    steps.c.push_back(BelowRounded(2.0 * R * radii_.goal));
    steps.count.push_back(1.0);
    --mid;
  }
  if (mid > 0) {
    steps.c.push_back(BelowRounded(2.0 * R * R));
    steps.count.push_back(mid);
  }
  memo = AngularBound(qp_, steps);
  return memo;
}

double PolarCases::Bound(const Assignment& sigma, double energy,
                         double stop_below) {
  if (base_ < stop_below) return base_;
  // The open waypoints and, per one, the least height term of its ranges.
  std::vector<int> open;
  std::vector<double> extra;
  const int faces = static_cast<int>(qp_.faces.size());
  for (int i = 0; i < qp_.num_free; ++i) {
    if (sigma[i] == face_) continue;
    double least = kInf;
    if (sigma[i] >= 0) {
      least = Extra(i, HeightRange(sigma[i]));
    } else {
      for (int f = 0; f < faces; ++f) {
        if (f != face_ && !BallExcludes(qp_, i, f, energy)) {
          least = std::min(least, Extra(i, HeightRange(f)));
        }
      }
    }
    if (least < kInf) {
      open.push_back(i);
      extra.push_back(least);
    }
  }
  double bound = base_;
  const int last = qp_.num_free - 1;
  for (size_t a = 0; a < open.size(); ++a) {
    for (size_t b = a; b < open.size(); ++b) {
      const double run =
          Run(open[b] - open[a] + 2, open[a] == 0, open[b] == last);
      const double height = BelowRounded(axial_ + std::max(extra[a], extra[b]));
      bound = std::min(bound, BelowRounded(run + height));
      if (bound < stop_below) return bound;
    }
  }
  return bound;
}

}  // namespace bladepath::certify
