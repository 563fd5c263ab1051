#include "solvers/constraints/face.h"

#include <stdexcept>
#include <utility>

namespace bladepath::constraints {

namespace {

// The rows of FaceSet(solid, feasibility, faces).
std::vector<FaceRow> AssignedRows(const Solid& solid, Feasibility feasibility,
                                  const search::FaceAssignment& faces) {
  using Kind = FaceRow::Kind;
  std::vector<FaceRow> rows;
  for (size_t i = 1; i + 1 < faces.size(); ++i) {
    const int w = static_cast<int>(i), assigned = faces[i].face;
    if (assigned < 0 || assigned >= solid.num_faces()) {
      throw std::invalid_argument("FaceSet: bad assigned face");
    }
    if (feasibility == Feasibility::kOutside) {
      rows.push_back(
          {w, assigned, faces[i].held ? Kind::kEqual : Kind::kAtMost});
      continue;
    }
    for (int m = 0; m < solid.num_faces(); ++m) {
      rows.push_back({w, m, m == assigned ? Kind::kEqual : Kind::kAtLeast});
    }
  }
  return rows;
}

}  // namespace

FaceSet::FaceSet(const Solid& solid, Feasibility feasibility,
                 std::vector<FaceRow> rows)
    : solid_(&solid), feasibility_(feasibility), rows_(std::move(rows)) {
  for (const FaceRow& row : rows_) {
    if (row.waypoint < 1 || row.face < 0 || row.face >= solid.num_faces()) {
      throw std::invalid_argument("FaceSet: bad face row");
    }
  }
}

FaceSet::FaceSet(const Solid& solid, Feasibility feasibility,
                 const search::FaceAssignment& faces)
    : FaceSet(solid, feasibility, AssignedRows(solid, feasibility, faces)) {}

void FaceSet::Assign(const search::FaceAssignment& faces) {
  std::vector<FaceRow> rows = AssignedRows(*solid_, feasibility_, faces);
  if (rows.size() != rows_.size()) {
    throw std::invalid_argument("FaceSet::Assign: another number of rows");
  }
  rows_ = std::move(rows);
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
