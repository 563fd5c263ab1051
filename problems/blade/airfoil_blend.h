#pragma once

#include <string>
#include <vector>

#include "problems/blade/blade_interp.h"
#include "problems/blade/blade_shape.h"

namespace bladepath {

// windIO 2.x's section shapes (docs/blades.md, "Sections"): each airfoil is
// resampled on one common grid of normalised arc length tau (0 at the
// suction side's trailing-edge point, 1 at the pressure side's), and a
// section is blended point-wise at each tau from the two airfoils whose
// relative thicknesses bracket its r, with one pair of weights for every
// point (BlendWeights). Messages name `field`.

// The common grid: tau = j / kArcIntervals (a multiple of the loft's 256
// knots), each interval split in kArcRefine where the loft's knots lie
// densest in arc length: the first and last 4 intervals (split
// quadratically towards the trailing edge) and the intervals within 16 of
// any airfoil's nose (docs/blades.md says why).
inline constexpr int kArcIntervals = 4096;
inline constexpr int kArcRefine = 8;
std::vector<double> CommonArcGrid(const std::vector<double>& nose_tau);

// Largest fold in x (chords) a side of a blended section may make: the
// loft's finest knot spacing in x, (1 - cos(2 pi / 256)) / 2, next to the
// leading and trailing edges; narrower folds are below what its sections
// resolve.
inline constexpr double kMaxFold = 1.5e-4;

// Each point's polyline arc length from the first point over the total.
std::vector<double> NormalisedArcLength(const AirfoilShape& a,
                                        const std::string& field);

// x(tau) and y(tau) of an outline: C2 cubic splines through its points at
// their normalised arc length (exact repeats of a point dropped), so that the
// resampled outline keeps a curvature that converges.
struct ArcCurve {
  CubicSpline x, y;
};
ArcCurve ArcLengthCurve(const AirfoilShape& a, const std::string& field);

// The weights of the airfoils (strictly increasing r_i) at r: 1 - S(u) and
// S(u) for the two that bracket r, u = (r - r_k) / (r_k+1 - r_k), S(u) =
// 3 u^2 - 2 u^3 (C1 in r, what PCHIP gives each airfoil's own indicator data
// 1 at r_i, 0 elsewhere, between interior airfoils); the end airfoil's alone
// beyond the range. Point-wise PCHIP of the coordinates limits each point's
// slopes on its own, so neighbouring points get different weights where the
// airfoils' values cross (next to the trailing edge, where every x is near
// 1) and the blended outline wiggles; one pair of weights blends smooth
// curves into a smooth curve.
struct BlendWeight {
  size_t lo = 0;
  double w_lo = 1.0, w_hi = 0.0;  // of airfoils lo and lo + 1
  // The blend of one value per airfoil, `value(i)` for airfoil i.
  template <class Value>
  double Of(const Value& value) const {
    double v = w_lo * value(lo);
    if (w_hi != 0.0) v += w_hi * value(lo + 1);
    return v;
  }
};
BlendWeight BlendWeights(const std::vector<double>& r, double at);

// Airfoils of strictly increasing relative thickness r, blended at any r.
class ArcBlend {
 public:
  ArcBlend(const std::vector<double>& r,
           const std::vector<const AirfoilShape*>& airfoils,
           const std::string& field);
  // The point sequence at the common grid's tau: the airfoils' resampled
  // points blended with BlendWeights(r).
  AirfoilShape Blend(double r) const;
  const std::vector<double>& tau() const { return tau_; }
  // Blend(r) as an outline the loft can take: its nose (the least x of the
  // blended curve, found between grid points too) inserted, x stretched
  // from [x_nose, 1] to [0, 1], and points that fold back in x on a side
  // dropped (each side must be a graph over x). Throws InputError naming
  // `field` if a fold exceeds kMaxFold.
  struct Stats {
    double x_nose = 0.0;  // before stretching, chords
    double fold = 0.0;    // largest fold dropped, chords
  };
  AirfoilShape Section(double r, const std::string& field,
                       Stats* stats = nullptr) const;

 private:
  double BlendAt(const std::vector<CubicSpline>& sides, double tau,
                 double r) const;

  std::vector<double> r_, tau_;
  std::vector<CubicSpline> x_of_tau_, y_of_tau_;  // per airfoil
  std::vector<std::vector<double>> x_, y_;        // per airfoil, at tau_
};

}  // namespace bladepath
