#include "problems/blade/blade_solid.h"

#include <algorithm>
#include <cmath>

#include "problems/blade/blade_loft.h"
#include "problems/json_fields.h"

namespace bladepath {

std::shared_ptr<const Solid> MakeBladeSolid(const BladeOuterShape& shape,
                                            double s0, double s1,
                                            const std::string& field,
                                            nlohmann::json parameters) {
  const std::string span = Join(field, "span");
  if (!(s0 >= 0.0 && s1 <= 1.0 && s0 < s1)) {
    throw InputError(span, "must be [s0, s1] with 0 <= s0 < s1 <= 1");
  }
  auto surface = std::make_shared<const BladeSurface>(shape, field);
  auto loft = std::make_unique<BladeLoftFace>("loft", surface);
  // Box: the section knots at the stations in [s0, s1] and at both ends.
  BoundingBox box{Vec3::Constant(1e300), Vec3::Constant(-1e300)};
  std::vector<double> spans = {s0, s1};
  for (int j = 0; j < BladeSurface::kStations; ++j) {
    const double s = double(j) / (BladeSurface::kStations - 1);
    if (s > s0 && s < s1) spans.push_back(s);
  }
  for (double s : spans) {
    const BladeSurface::Frame f = surface->SpanFrame(s);
    for (int k = 0; k <= BladeSurface::kKnots; ++k) {
      const Vec3 p = surface->Place(f, surface->KnotPoint(f, k));
      box.min = box.min.cwiseMin(p);
      box.max = box.max.cwiseMax(p);
    }
  }
  // Knots are 1.4 degrees apart: pad for the curve between them.
  const Vec3 pad = 1e-3 * (box.max - box.min);
  box.min -= pad;
  box.max += pad;
  std::vector<std::unique_ptr<Face>> faces;
  faces.push_back(std::move(loft));
  // Closed by the section planes at s0 and s1 (z = const when untilted).
  const BladeSurface::Frame f0 = surface->SpanFrame(s0);
  const BladeSurface::Frame f1 = surface->SpanFrame(s1);
  const Vec3 n0 = surface->Normal(f0);
  const Vec3 n1 = Vec3::Zero() - surface->Normal(f1);  // no -0 in print
  faces.push_back(std::make_unique<QuadricFace>(
      "root", QuadricCoefficients{Mat3::Zero(), n0, -n0.dot(surface->Axis(f0))},
      field));
  faces.push_back(std::make_unique<QuadricFace>(
      "tip", QuadricCoefficients{Mat3::Zero(), n1, -n1.dot(surface->Axis(f1))},
      field));
  if (parameters.is_null()) {
    parameters = {{"type", "windio_blade"}, {"span", {s0, s1}}};
  }
  return std::make_shared<Solid>("windio_blade", std::move(faces), box,
                                 std::move(parameters));
}

Vec3 BladeSurfacePoint(const Solid& solid, const nlohmann::json& coordinates,
                       const std::string& field) {
  CheckKeys(coordinates, field, {"s", "side", "x_c"});
  const BladeLoftFace* loft =
      solid.num_faces() == 3 && solid.type() == "windio_blade"
          ? dynamic_cast<const BladeLoftFace*>(&solid.face(0))
          : nullptr;
  if (loft == nullptr) {
    throw InputError(field,
                     "surface coordinates {s, side, x_c} need a "
                     "windio_blade solid (this one is " +
                         solid.type() + ")");
  }
  const double s = GetNumber(coordinates, "s", field);
  const std::string side = GetString(coordinates, "side", field);
  const double x_c = GetNumber(coordinates, "x_c", field);
  // Within the solid's span: the axis point between its cutting planes.
  const BladeSurface& surface = loft->surface();
  if (!std::isfinite(s)) {
    throw InputError(Join(field, "s"), "must lie within the solid's span");
  }
  const Vec3 axis = surface.Axis(surface.SpanFrame(s));
  const double tol = 1e-12 * (1.0 + axis.norm());
  if (!(solid.face(1).Value(axis) >= -tol &&
        solid.face(2).Value(axis) >= -tol)) {
    throw InputError(Join(field, "s"), "must lie within the solid's span");
  }
  if (side != "suction" && side != "pressure") {
    throw InputError(Join(field, "side"),
                     "must be \"suction\" or \"pressure\"");
  }
  if (!(x_c >= 0.0 && x_c <= 1.0)) {
    throw InputError(Join(field, "x_c"), "must be in [0, 1]");
  }
  // x_a = (1 + cos phi) / 2: phi in [0, pi] on the suction side.
  const double phi = std::acos(std::clamp(2.0 * x_c - 1.0, -1.0, 1.0));
  return loft->SurfacePoint(side == "suction" ? phi : 2.0 * M_PI - phi, s);
}

}  // namespace bladepath
