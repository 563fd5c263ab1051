#include "solvers/constraints/face.h"

#include <stdexcept>
#include <utility>

namespace bladepath::constraints {

FaceSet::FaceSet(const Solid& solid, Feasibility feasibility,
                 std::vector<FaceRow> rows)
    : solid_(&solid), feasibility_(feasibility), rows_(std::move(rows)) {
  for (const FaceRow& row : rows_) {
    if (row.waypoint < 1 || row.face < 0 || row.face >= solid.num_faces()) {
      throw std::invalid_argument("FaceSet: bad face row");
    }
  }
}

std::string FaceSet::metric() const {
  return feasibility_ == Feasibility::kOnSurface ? "max_surface_gap"
                                                 : "max_penetration";
}

double FaceSet::lower(int row) const {
  return rows_[row].kind == FaceRow::Kind::kAtMost ? -kInfinity : 0.0;
}

double FaceSet::upper(int row) const {
  return rows_[row].kind == FaceRow::Kind::kAtLeast ? kInfinity : 0.0;
}

RowEval FaceSet::Evaluate(int row, const Vec3* points, bool derivatives) const {
  const Face& face = solid_->face(rows_[row].face);
  RowEval e;
  e.value = face.Value(points[0]);
  if (!derivatives) return e;
  e.gradient.head<3>() = face.Gradient(points[0]);
  e.hessian.topLeftCorner<3, 3>() = face.Hessian(points[0]);
  return e;
}

}  // namespace bladepath::constraints
