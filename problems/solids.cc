// The quadric solid types of problem files (problems/solids.h).
#include "problems/solids.h"

#include <cmath>
#include <limits>

#include "problems/json_fields.h"
#include "problems/solid.h"

namespace bladepath {
namespace {

using FaceList = std::vector<std::unique_ptr<Face>>;

void AddFace(FaceList* faces, const std::string& name, const Mat3& a,
             const Vec3& b, double c, const std::string& field) {
  faces->push_back(
      std::make_unique<QuadricFace>(name, QuadricCoefficients{a, b, c}, field));
}

// z - z_min > 0 and z_max - z > 0.
void AddSpanPlanes(FaceList* faces, double z_min, double z_max,
                   const std::string& field) {
  AddFace(faces, "bottom", Mat3::Zero(), Vec3(0, 0, 1), -z_min, field);
  AddFace(faces, "top", Mat3::Zero(), Vec3(0, 0, -1), z_max, field);
}

double Positive(const nlohmann::json& j, const std::string& key,
                const std::string& field) {
  const double v = GetNumber(j, key, field);
  if (!(v > 0.0)) throw InputError(Join(field, key), "must be positive");
  return v;
}

void CheckSpan(double z_min, double z_max, const std::string& field) {
  if (!(z_min < z_max)) {
    throw InputError(Join(field, "z_min"), "z_min must be less than z_max");
  }
}

std::shared_ptr<const Solid> MakeCylinder(const nlohmann::json& j,
                                          const std::string& field,
                                          const std::string& /*base_dir*/) {
  CheckKeys(j, field, {"type", "radius", "z_min", "z_max"});
  const double r = Positive(j, "radius", field);
  const double z_min = GetNumber(j, "z_min", field);
  const double z_max = GetNumber(j, "z_max", field);
  CheckSpan(z_min, z_max, field);
  FaceList faces;
  // R^2 - x^2 - y^2 > 0 inside.
  AddFace(&faces, "side", Vec3(-1, -1, 0).asDiagonal(), Vec3::Zero(), r * r,
          field);
  AddSpanPlanes(&faces, z_min, z_max, field);
  return std::make_shared<Solid>(
      "cylinder", std::move(faces),
      BoundingBox{Vec3(-r, -r, z_min), Vec3(r, r, z_max)}, j);
}

std::shared_ptr<const Solid> MakeEllipticCone(const nlohmann::json& j,
                                              const std::string& field,
                                              const std::string& /*base_dir*/) {
  CheckKeys(j, field,
            {"type", "semi_axis_a", "semi_axis_b", "apex_z", "z_min", "z_max"});
  const double a = Positive(j, "semi_axis_a", field);
  const double b = Positive(j, "semi_axis_b", field);
  const double h = GetNumber(j, "apex_z", field);
  const double z_min = GetNumber(j, "z_min", field);
  const double z_max = GetNumber(j, "z_max", field);
  CheckSpan(z_min, z_max, field);
  if (!(z_max < h)) {
    throw InputError(Join(field, "z_max"), "z_max must be less than apex_z");
  }
  if (!(h > 0.0)) throw InputError(Join(field, "apex_z"), "must be positive");
  FaceList faces;
  // (1 - z/h)^2 - x^2/a^2 - y^2/b^2 > 0 inside.
  AddFace(&faces, "side",
          Vec3(-1 / (a * a), -1 / (b * b), 1 / (h * h)).asDiagonal(),
          Vec3(0, 0, -2 / h), 1.0, field);
  AddSpanPlanes(&faces, z_min, z_max, field);
  const double widest = 1.0 - z_min / h;  // semi-axes scale by (1 - z/h)
  return std::make_shared<Solid>(
      "elliptic_cone", std::move(faces),
      BoundingBox{Vec3(-a * widest, -b * widest, z_min),
                  Vec3(a * widest, b * widest, z_max)},
      j);
}

// A span segment of a cambered section: chord along x from -chord/2 to
// chord/2, thickness along y, span along z. The suction side is a convex
// circular arc rising suction_rise above the chord line at mid-chord and
// meeting it at both edges; the pressure side is a concave circular arc,
// pressure_drop below the chord line at the edges and pressure_sag higher at
// mid-chord; planes close the leading and trailing edges and the span.
std::shared_ptr<const Solid> MakeCamberedSegment(
    const nlohmann::json& j, const std::string& field,
    const std::string& /*base_dir*/) {
  CheckKeys(j, field,
            {"type", "chord", "suction_rise", "pressure_drop", "pressure_sag",
             "z_min", "z_max"});
  const double c = Positive(j, "chord", field);
  const double rise = Positive(j, "suction_rise", field);
  const double drop = Positive(j, "pressure_drop", field);
  const double sag = Positive(j, "pressure_sag", field);
  const double z_min = GetNumber(j, "z_min", field);
  const double z_max = GetNumber(j, "z_max", field);
  CheckSpan(z_min, z_max, field);
  if (!(sag < drop + rise)) {
    throw InputError(Join(field, "pressure_sag"),
                     "must be less than pressure_drop + suction_rise");
  }
  const double half = 0.5 * c;
  const double r1 = (half * half + rise * rise) / (2 * rise);
  const double y1 = rise - r1;  // suction circle centre
  const double r2 = (half * half + sag * sag) / (2 * sag);
  const double y2 = -drop + sag - r2;  // pressure circle centre
  FaceList faces;
  // Suction: r1^2 - x^2 - (y - y1)^2 > 0 (inside its circle: convex).
  AddFace(&faces, "suction", Vec3(-1, -1, 0).asDiagonal(), Vec3(0, 2 * y1, 0),
          r1 * r1 - y1 * y1, field);
  // Pressure: x^2 + (y - y2)^2 - r2^2 > 0 (outside its circle: concave).
  AddFace(&faces, "pressure", Vec3(1, 1, 0).asDiagonal(), Vec3(0, -2 * y2, 0),
          y2 * y2 - r2 * r2, field);
  AddFace(&faces, "leading_edge", Mat3::Zero(), Vec3(1, 0, 0), half, field);
  AddFace(&faces, "trailing_edge", Mat3::Zero(), Vec3(-1, 0, 0), half, field);
  AddSpanPlanes(&faces, z_min, z_max, field);
  return std::make_shared<Solid>(
      "cambered_segment", std::move(faces),
      BoundingBox{Vec3(-half, -drop, z_min), Vec3(half, rise, z_max)}, j);
}

// Bounding box of an arbitrary intersection of quadrics, by sampling: grids
// on cubes of growing size about the origin until the inside points stop
// touching the cube, then zoom. The result is padded by one grid cell, so it
// is a slightly conservative box. Throws if no interior point is found or
// the solid looks unbounded.
BoundingBox SampledBox(const FaceList& faces, const std::string& field) {
  constexpr int kGrid = 24;
  auto inside = [&](const Vec3& p) {
    for (const auto& f : faces) {
      if (!(f->Value(p) > 0.0)) return false;
    }
    return true;
  };
  auto scan = [&](const Vec3& lo, const Vec3& hi, BoundingBox* box) {
    bool found = false;
    for (int i = 0; i <= kGrid; ++i)
      for (int j = 0; j <= kGrid; ++j)
        for (int k = 0; k <= kGrid; ++k) {
          const Vec3 p = lo + (Vec3(i, j, k) / kGrid).cwiseProduct(hi - lo);
          if (!inside(p)) continue;
          if (!found) box->min = box->max = p;
          box->min = box->min.cwiseMin(p);
          box->max = box->max.cwiseMax(p);
          found = true;
        }
    return found;
  };
  BoundingBox box;
  int k = -12;
  Vec3 lo, hi;
  for (;; ++k) {
    if (k > 30) {
      throw InputError(Join(field, "faces"),
                       "the faces' intersection is empty (no interior point "
                       "found within 1e9 of the origin)");
    }
    const double s = std::ldexp(1.0, k);
    lo = Vec3::Constant(-s);
    hi = Vec3::Constant(s);
    if (scan(lo, hi, &box)) break;
  }
  // Grow until the interior points stay clear of the cube's faces.
  for (int grow = 0;; ++grow) {
    const double cell = (hi - lo).maxCoeff() / kGrid;
    const bool touches = ((box.min - lo).minCoeff() < 0.5 * cell) ||
                         ((hi - box.max).minCoeff() < 0.5 * cell);
    if (!touches) break;
    if (grow > 40) {
      throw InputError(Join(field, "faces"), "the solid is unbounded");
    }
    lo *= 2.0;
    hi *= 2.0;
    scan(lo, hi, &box);
  }
  // Zoom onto the box to sharpen it.
  for (int zoom = 0; zoom < 3; ++zoom) {
    const Vec3 cell = (hi - lo) / kGrid;
    lo = box.min - cell;
    hi = box.max + cell;
    scan(lo, hi, &box);
  }
  const Vec3 cell = (hi - lo) / kGrid;
  return BoundingBox{box.min - cell, box.max + cell};
}

std::shared_ptr<const Solid> MakeQuadrics(const nlohmann::json& j,
                                          const std::string& field,
                                          const std::string& /*base_dir*/) {
  CheckKeys(j, field, {"type", "faces"});
  const nlohmann::json& list = j.at("faces");
  const std::string ffield = Join(field, "faces");
  if (!list.is_array() || list.empty()) {
    throw InputError(ffield, "expected a non-empty array of faces");
  }
  FaceList faces;
  for (size_t m = 0; m < list.size(); ++m) {
    const std::string f = ffield + "[" + std::to_string(m) + "]";
    const nlohmann::json& face = list[m];
    CheckKeys(face, f, {"name", "A", "b", "c"});
    const std::string name = GetString(face, "name", f);
    const nlohmann::json& a = face.at("A");
    if (!a.is_array() || a.size() != 3) {
      throw InputError(f + ".A", "expected a 3x3 array of numbers");
    }
    QuadricCoefficients q;
    for (int r = 0; r < 3; ++r) {
      q.A.row(r) =
          ToVec3(a[r], f + ".A[" + std::to_string(r) + "]").transpose();
    }
    q.b = GetVec3(face, "b", f);
    q.c = GetNumber(face, "c", f);
    faces.push_back(std::make_unique<QuadricFace>(name, q, f));
  }
  const BoundingBox box = SampledBox(faces, field);
  return std::make_shared<Solid>("quadrics", std::move(faces), box, j);
}

}  // namespace

std::vector<std::pair<std::string, SolidType>> QuadricSolidTypes() {
  return {{"cylinder", {MakeCylinder}},
          {"elliptic_cone", {MakeEllipticCone}},
          {"cambered_segment", {MakeCamberedSegment}},
          {"quadrics", {MakeQuadrics}}};
}

}  // namespace bladepath
