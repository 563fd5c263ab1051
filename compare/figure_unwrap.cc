#include "compare/figure_unwrap.h"

#include <algorithm>
#include <cmath>

#include "problems/face.h"

namespace bladepath::compare {
namespace {
constexpr double kTwoPi = 2.0 * M_PI;
}  // namespace

BladeUnwrap::Section BladeUnwrap::SectionAt(double s) const {
  const BladeSurface& S = loft_.surface();
  const BladeSurface::Frame f = S.SpanFrame(s);
  Section out;
  out.s = s;
  out.cumulative.resize(kSteps + 1);
  // Trapezoidal rule on |dq/dphi| (exact derivative): the error is below
  // 1e-6 of the perimeter at this step.
  const double h = kTwoPi / kSteps;
  double prev = S.EvalCurve(0.0, f).p_f.norm();
  out.cumulative[0] = 0.0;
  for (int i = 1; i <= kSteps; ++i) {
    const double cur = S.EvalCurve(i * h, f).p_f.norm();
    out.cumulative[i] = out.cumulative[i - 1] + 0.5 * h * (prev + cur);
    prev = cur;
  }
  out.leading_edge = out.cumulative[kSteps / 2];
  out.side_length = out.cumulative[kSteps];
  const double gap = (S.EvalCurve(0.0, f).p - S.EvalCurve(kTwoPi, f).p).norm();
  out.period = out.side_length + gap;
  return out;
}

double BladeUnwrap::ArcAt(const Section& section, double phi) {
  const double x = std::clamp(phi / kTwoPi, 0.0, 1.0) * kSteps;
  const int i = std::min(static_cast<int>(x), kSteps - 1);
  const double t = x - i;
  return (1.0 - t) * section.cumulative[i] + t * section.cumulative[i + 1];
}

Eigen::Vector2d BladeUnwrap::Locate(const Vec3& p) const {
  const BladeSurface& S = loft_.surface();
  const double s = S.SectionSpan(p);
  const BladeSurface::Frame f = S.SpanFrame(s);
  const BladeLoftFace::InPlane hit = loft_.NearestInPlane(S.InPlane(f, p), f);
  const Section sec = SectionAt(s);
  double u = 0.0;
  switch (hit.kind) {
    case BladeLoftFace::Kind::kSide:
      u = ArcAt(sec, hit.t);
      break;
    case BladeLoftFace::Kind::kSegment:  // tau 0 pressure, 1 suction
      u = sec.side_length + hit.t * (sec.period - sec.side_length);
      break;
    case BladeLoftFace::Kind::kCornerSuction:
      u = 0.0;
      break;
    case BladeLoftFace::Kind::kCornerPressure:
      u = sec.side_length;
      break;
  }
  return Eigen::Vector2d(u, s);
}

std::vector<Eigen::Vector2d> BladeUnwrap::LocatePath(
    const Eigen::Ref<const Path>& path) const {
  std::vector<Eigen::Vector2d> out;
  for (Eigen::Index i = 0; i < path.rows(); ++i) {
    const Vec3 p = path.row(i).transpose();
    Eigen::Vector2d us = Locate(p);
    if (!out.empty()) {
      const double period = SectionAt(us.y()).period;
      const double du = us.x() - out.back().x();
      us.x() -= period * std::round(du / period);
    }
    out.push_back(us);
  }
  return out;
}

const BladeLoftFace* BladeLoftOf(const Solid& solid, double* s0, double* s1) {
  if (solid.type() != "windio_blade" || solid.num_faces() < 1) return nullptr;
  const auto* loft = dynamic_cast<const BladeLoftFace*>(&solid.face(0));
  const nlohmann::json& span = solid.parameters()["span"];
  if (loft == nullptr || !span.is_array() || span.size() != 2) return nullptr;
  *s0 = span[0].get<double>();
  *s1 = span[1].get<double>();
  return loft;
}

bool FootForbidden(const Robot& robot, double kappa) {
  return 0.5 * kappa * robot.foot_radius * robot.foot_radius >
         robot.foot_tolerance;
}

std::vector<std::vector<CurvatureSample>> CurvatureGrid(
    const BladeUnwrap& unwrap, double s0, double s1, int spans, int points,
    const std::optional<Robot>& robot) {
  std::vector<std::vector<CurvatureSample>> rows;
  for (int j = 0; j < spans; ++j) {
    const double s = s0 + (s1 - s0) * j / (spans - 1);
    const BladeUnwrap::Section sec = unwrap.SectionAt(s);
    std::vector<CurvatureSample> row;
    for (int i = 0; i < points; ++i) {
      CurvatureSample c;
      c.s = s;
      // Cell centres: phi = 0 and 2 pi are trailing-edge corners.
      c.phi = kTwoPi * (i + 0.5) / points;
      c.u = BladeUnwrap::ArcAt(sec, c.phi);
      const Vec3 p = unwrap.loft().SurfacePoint(c.phi, s);
      const Eigen::Vector2d k = PrincipalCurvatures(unwrap.loft(), p);
      c.kappa = std::max(std::abs(k[0]), std::abs(k[1]));
      c.forbidden = robot && FootForbidden(*robot, c.kappa);
      row.push_back(c);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace bladepath::compare
