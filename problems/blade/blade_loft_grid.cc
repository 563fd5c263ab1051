// The loft's surface grid, for global searches over paths on the blade.

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "problems/blade/blade_loft.h"

namespace bladepath {

namespace {

using Vec2 = Eigen::Vector2d;

// Knots every `stride`, sections whose axis points are evenly spaced in z;
// each section's span frame is made the first time one of its points is
// asked for.
class LoftGrid final : public SurfaceGrid {
 public:
  LoftGrid(const BladeSurface& surface, int stride, int nv, double z0,
           double z1)
      : SurfaceGrid(BladeSurface::kKnots / stride + 1, nv, true),
        surface_(surface),
        stride_(stride),
        z0_(z0),
        z1_(z1),
        frames_(nv) {}

  Vec3 Point(int i, int j) const override {
    std::optional<BladeSurface::Frame>& f = frames_[j];
    if (!f)
      f = surface_.SpanFrame(surface_.SpanAt(z0_ + (z1_ - z0_) * j / (nv - 1)));
    return surface_.Place(*f, surface_.KnotPoint(*f, i * stride_));
  }

 private:
  const BladeSurface& surface_;
  const int stride_;
  const double z0_, z1_;
  mutable std::vector<std::optional<BladeSurface::Frame>> frames_;
};

}  // namespace

std::unique_ptr<SurfaceGrid> BladeLoftFace::SampleGrid(const Vec3& lo,
                                                       const Vec3& hi,
                                                       double spacing) const {
  const BladeSurface& S = *surface_;
  const double s0 = std::max(S.s_min(), S.SpanAt(lo.z()));
  const double s1 = std::min(S.s_max(), S.SpanAt(hi.z()));
  if (!(s1 > s0) || !(spacing > 0.0)) return nullptr;
  const double z0 = S.Z(s0).v, z1 = S.Z(s1).v;
  // The longest section perimeter, sampled, sets the knots' mean spacing on
  // the widest section; the sections are spaced the same in z so that the
  // grid is about square there (A*'s 16 directions then err by at most a
  // few per cent in length).
  double perimeter = 0.0;
  std::vector<Vec2> knots(BladeSurface::kKnots + 1);
  for (int j = 0; j <= 20; ++j) {
    S.KnotPoints(S.SpanFrame(s0 + (s1 - s0) * j / 20), 1, knots.data());
    double length = (knots.front() - knots.back()).norm();
    for (int k = 1; k <= BladeSurface::kKnots; ++k) {
      length += (knots[k] - knots[k - 1]).norm();
    }
    perimeter = std::max(perimeter, length);
  }
  int stride = 1;
  while (stride < BladeSurface::kKnots / 32 &&
         perimeter * (2 * stride) / BladeSurface::kKnots <= spacing) {
    stride *= 2;
  }
  const double dz = perimeter * stride / BladeSurface::kKnots;
  if (!(dz > 0.0)) return nullptr;
  const int nv = std::max(2, static_cast<int>(std::ceil((z1 - z0) / dz)) + 1);
  return std::make_unique<LoftGrid>(S, stride, nv, z0, z1);
}

}  // namespace bladepath
