#pragma once

#include <string>
#include <vector>

#include "problems/blade_interp.h"
#include "problems/blade_shape.h"

namespace bladepath {

// windIO 2.x's section shapes (docs/blades.md, "Sections"): each airfoil is
// resampled on one common grid of normalised arc length tau (0 at the
// suction side's trailing-edge point, 1 at the pressure side's), and a
// section is blended point-wise at each tau across relative thickness with
// PCHIP. Messages name `field`.

// Intervals of the common grid tau_j = j / kArcIntervals (a multiple of the
// loft's 256 knots; docs/blades.md says why so many).
inline constexpr int kArcIntervals = 4096;

// Largest fold in x (chords) a side of a blended section may make: the
// loft's finest knot spacing in x, (1 - cos(2 pi / 256)) / 2, next to the
// leading and trailing edges; narrower folds are below what its sections
// resolve.
inline constexpr double kMaxFold = 1.5e-4;

// Each point's polyline arc length from the first point over the total.
std::vector<double> NormalisedArcLength(const AirfoilShape& a,
                                        const std::string& field);

// x(tau) and y(tau) of an outline: PCHIP through its points at their
// normalised arc length (exact repeats of a point dropped).
struct ArcCurve {
  Pchip x, y;
};
ArcCurve ArcLengthCurve(const AirfoilShape& a, const std::string& field);

// Airfoils of strictly increasing relative thickness r, blended at any r.
class ArcBlend {
 public:
  ArcBlend(const std::vector<double>& r,
           const std::vector<const AirfoilShape*>& airfoils,
           const std::string& field);
  // The point sequence at tau_j, j = 0..kArcIntervals: x and y each PCHIP
  // across the airfoils' r at their resampled points.
  AirfoilShape Blend(double r) const;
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
  double BlendAt(const std::vector<Pchip>& sides, double tau, double r) const;

  std::vector<double> r_;
  std::vector<Pchip> x_of_tau_, y_of_tau_;  // per airfoil
  std::vector<Pchip> x_of_r_, y_of_r_;      // per grid point
};

}  // namespace bladepath
