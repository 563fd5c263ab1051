#include "problems/blade/airfoil_nose.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace bladepath {
namespace {

// Discrete curvature at p[i]: the circle through it and its neighbours.
double CircleCurvature(const std::vector<double>& x,
                       const std::vector<double>& y, size_t i) {
  const double ax = x[i - 1], ay = y[i - 1], bx = x[i], by = y[i];
  const double cx = x[i + 1], cy = y[i + 1];
  const double sides = std::hypot(bx - ax, by - ay) *
                       std::hypot(cx - bx, cy - by) *
                       std::hypot(cx - ax, cy - ay);
  const double cross = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  return sides > 0 ? 2 * std::abs(cross) / sides : 0.0;  // 0: not judged
}

// The nose band (chord fractions aft of the leading-edge point) whose flanks
// carry the fit, and the ratio of leading-edge to fitted curvature beyond
// which the nose is taken as an artefact: a threshold well between the
// ratios of sound noses and of sections re-interpolated onto a fixed x
// grid on the reference airfoils (docs/blades.md gives both ranges).
constexpr double kNoseInner = 1e-3, kNoseOuter = 2e-2;
constexpr double kNoseOutlierRatio = 5.0;

}  // namespace

bool RefitSpikyNose(AirfoilShape& a) {
  std::vector<double>& x = a.x;
  const std::vector<double>& y = a.y;
  const size_t le = std::min_element(x.begin(), x.end()) - x.begin();
  if (le == 0 || le + 1 >= x.size()) return false;
  const double x0 = x[le], y0 = y[le];
  std::vector<size_t> flank;
  int above = 0, below = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double d = x[i] - x0;
    if (d < kNoseInner || d > kNoseOuter) continue;
    flank.push_back(i);
    (y[i] > y0 ? above : below)++;
  }
  if (above < 3 || below < 3) return false;
  double scale = 0.0;  // conditions the powers of y - y0
  for (size_t i : flank) scale = std::max(scale, std::abs(y[i] - y0));
  Eigen::MatrixXd design(flank.size(), 4);
  Eigen::VectorXd rhs(flank.size());
  for (size_t r = 0; r < flank.size(); ++r) {
    const double t = (y[flank[r]] - y0) / scale;
    design.row(r) << t, t * t, t * t * t, t * t * t * t;
    rhs(r) = x[flank[r]] - x0;
  }
  const Eigen::Vector4d c = design.colPivHouseholderQr().solve(rhs);
  // x(y) = x0 + c1 t + c2 t^2 + ..., t = (y - y0) / scale: curvature at t = 0.
  const double d1 = c(0) / scale, d2 = 2 * c(1) / (scale * scale);
  const double fitted = std::abs(d2) / std::pow(1 + d1 * d1, 1.5);
  if (!(CircleCurvature(x, y, le) > kNoseOutlierRatio * fitted)) return false;
  for (size_t i = 0; i < x.size(); ++i) {
    const double d = x[i] - x0;
    if (d >= kNoseOuter) continue;
    const double t = (y[i] - y0) / scale;
    const double fit = x0 + ((((c(3) * t) + c(2)) * t + c(1)) * t + c(0)) * t;
    // Smoothstep (C2) weight: 1 inside kNoseInner, 0 at kNoseOuter.
    const double u =
        std::clamp((d - kNoseInner) / (kNoseOuter - kNoseInner), 0.0, 1.0);
    const double w = 1 - u * u * u * (10 - 15 * u + 6 * u * u);
    x[i] += w * (fit - x[i]);
  }
  return true;
}

}  // namespace bladepath
