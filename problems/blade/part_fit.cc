#include "problems/blade/part_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "problems/solid.h"

namespace bladepath {
namespace {

struct Circle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
};

// Least-squares circle: the algebraic (Kasa) fit as the start of Gauss-Newton
// on the geometric residuals |p - c| - r.
Circle FitCircle(const std::vector<Eigen::Vector2d>& points,
                 const std::string& field) {
  if (points.size() < 3) throw InputError(field, "fewer than 3 points");
  Eigen::MatrixXd a(points.size(), 3);
  Eigen::VectorXd rhs(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    a.row(i) << points[i].x(), points[i].y(), 1.0;
    rhs[i] = -points[i].squaredNorm();
  }
  const Eigen::Vector3d d = a.colPivHouseholderQr().solve(rhs);
  Circle c;
  c.centre = -0.5 * d.head<2>();
  c.radius = std::sqrt(std::max(c.centre.squaredNorm() - d[2], 0.0));
  for (int it = 0; it < 50; ++it) {
    Eigen::MatrixXd j(points.size(), 3);
    Eigen::VectorXd r(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector2d q = points[i] - c.centre;
      const double n = std::max(q.norm(), 1e-300);
      r[i] = n - c.radius;
      j.row(i) << -q.x() / n, -q.y() / n, -1.0;
    }
    const Eigen::Vector3d step = j.colPivHouseholderQr().solve(-r);
    c.centre += step.head<2>();
    c.radius += step[2];
    if (step.norm() < 1e-13 * (1.0 + c.radius)) break;
  }
  if (!std::isfinite(c.radius) || c.radius <= 0.0) {
    throw InputError(field, "no circle fits the points");
  }
  return c;
}

nlohmann::json QuadricFaceJson(const std::string& name, const Mat3& a,
                               const Vec3& b, double c) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({a(r, 0), a(r, 1), a(r, 2)});
  return {{"name", name}, {"A", rows}, {"b", {b[0], b[1], b[2]}}, {"c", c}};
}

// sign (r^2 - |p_xy - c|^2): inside the circle if sign = 1, outside if -1.
nlohmann::json CircleFace(const std::string& name, const Circle& c,
                          double sign) {
  const Mat3 a = Eigen::Vector3d(-sign, -sign, 0.0).asDiagonal();
  const Vec3 b(2 * sign * c.centre.x(), 2 * sign * c.centre.y(), 0.0);
  return QuadricFaceJson(name, a, b,
                         sign * (c.radius * c.radius - c.centre.squaredNorm()));
}

// n . p - offset >= 0.
nlohmann::json PlaneFace(const std::string& name, const Vec3& n,
                         double offset) {
  return QuadricFaceJson(name, Mat3::Zero(), n, -offset);
}

struct Span {
  double z_lo, z_hi;
};

Span ZRange(const std::vector<Vec3>& points) {
  Span span{points.front().z(), points.front().z()};
  for (const Vec3& p : points) {
    span.z_lo = std::min(span.z_lo, p.z());
    span.z_hi = std::max(span.z_hi, p.z());
  }
  return span;
}

std::vector<Vec3> AllPoints(const std::vector<SurfaceSection>& sections) {
  std::vector<Vec3> all;
  for (const SurfaceSection& s : sections) {
    all.insert(all.end(), s.suction.begin(), s.suction.end());
    all.insert(all.end(), s.pressure.begin(), s.pressure.end());
  }
  if (all.size() < 6) throw InputError("sections", "fewer than 6 points");
  return all;
}

std::vector<Eigen::Vector2d> Xy(const std::vector<Vec3>& points) {
  std::vector<Eigen::Vector2d> xy;
  for (const Vec3& p : points) xy.emplace_back(p.x(), p.y());
  return xy;
}

// The solid in a frame moved by -offset (the samples' box centre), where
// the `quadrics` type finds its bounding box from the origin; then the fit
// error of every sample point.
FittedPart Finish(FittedPart part, nlohmann::json faces,
                  const std::vector<Vec3>& points, const Vec3& offset) {
  part.solid = {{"type", "quadrics"}, {"faces", std::move(faces)}};
  part.fitted["offset"] = {offset[0], offset[1], offset[2]};
  const std::shared_ptr<const Solid> solid = MakeSolid(part.solid);
  double sum = 0.0;
  for (const Vec3& p : points) {
    const double d = solid->BoundaryDistance(p - offset);
    part.max_error = std::max(part.max_error, d);
    sum += d * d;
  }
  part.samples = static_cast<int>(points.size());
  part.rms_error = std::sqrt(sum / points.size());
  return part;
}

Vec3 BoxCentre(const std::vector<Vec3>& points) {
  Vec3 lo = points.front(), hi = points.front();
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return 0.5 * (lo + hi);
}

void AddEnds(nlohmann::json* faces, const Span& span) {
  faces->push_back(PlaneFace("bottom", Vec3::UnitZ(), span.z_lo));
  faces->push_back(PlaneFace("top", -Vec3::UnitZ(), -span.z_hi));
}

Circle Shifted(Circle c, const Vec3& offset) {
  c.centre -= offset.head<2>();
  return c;
}

}  // namespace

FittedPart FitRootCylinder(const std::vector<SurfaceSection>& sections) {
  const std::vector<Vec3> all = AllPoints(sections);
  const Vec3 offset = BoxCentre(all);
  const Circle c = FitCircle(Xy(all), "sections");
  FittedPart part{"root", "cylinder"};
  part.fitted = {{"centre", {c.centre.x(), c.centre.y()}},
                 {"radius", c.radius}};
  // A one-element braced list would copy the object under clang: say array.
  nlohmann::json faces =
      nlohmann::json::array({CircleFace("side", Shifted(c, offset), 1.0)});
  Span span = ZRange(all);
  span = {span.z_lo - offset.z(), span.z_hi - offset.z()};
  AddEnds(&faces, span);
  return Finish(std::move(part), std::move(faces), all, offset);
}

FittedPart FitMiddleBand(const std::vector<SurfaceSection>& sections) {
  const std::vector<Vec3> all = AllPoints(sections);
  const Vec3 offset = BoxCentre(all);
  std::vector<Vec3> suction, pressure;
  Eigen::Vector2d le = Eigen::Vector2d::Zero(), te = Eigen::Vector2d::Zero();
  for (const SurfaceSection& s : sections) {
    suction.insert(suction.end(), s.suction.begin(), s.suction.end());
    pressure.insert(pressure.end(), s.pressure.begin(), s.pressure.end());
    if (s.suction.empty() || s.pressure.empty()) {
      throw InputError("sections", "a section without both sides");
    }
    le += 0.5 * (s.suction.front() + s.pressure.front()).head<2>();
    te += 0.5 * (s.suction.back() + s.pressure.back()).head<2>();
  }
  const Circle cs = FitCircle(Xy(suction), "sections.suction");
  const Circle cp = FitCircle(Xy(pressure), "sections.pressure");
  // A concave pressure side curves about a centre on the same side as the
  // convex suction side's centre: away from the suction side.
  Eigen::Vector2d mid = Eigen::Vector2d::Zero();
  for (const Vec3& p : all) mid += p.head<2>() / all.size();
  const bool concave = (cp.centre - mid).dot(cs.centre - mid) > 0.0;
  Eigen::Vector2d chord = (te - le).normalized();
  double lo = 1e300, hi = -1e300;
  for (const Vec3& p : all) {
    lo = std::min(lo, chord.dot(p.head<2>()));
    hi = std::max(hi, chord.dot(p.head<2>()));
  }
  const Vec3 n(chord.x(), chord.y(), 0.0);
  const double shift = n.dot(offset);
  nlohmann::json faces = {
      CircleFace("suction", Shifted(cs, offset), 1.0),
      CircleFace("pressure", Shifted(cp, offset), concave ? -1.0 : 1.0),
      PlaneFace("leading_edge", n, lo - shift),
      PlaneFace("trailing_edge", -n, -(hi - shift))};
  Span span = ZRange(all);
  span = {span.z_lo - offset.z(), span.z_hi - offset.z()};
  AddEnds(&faces, span);
  FittedPart part{"middle", "cambered band"};
  part.fitted = {
      {"suction",
       {{"centre", {cs.centre.x(), cs.centre.y()}}, {"radius", cs.radius}}},
      {"pressure",
       {{"centre", {cp.centre.x(), cp.centre.y()}}, {"radius", cp.radius}}},
      {"pressure_form", concave ? "concave" : "convex"},
      {"chord_direction", {chord.x(), chord.y()}}};
  return Finish(std::move(part), std::move(faces), all, offset);
}

namespace {

// An elliptic cone along z: centre (cx, cy) and semi-axes a0 (along the
// direction at angle 2 atan(t)) and b0 at z0, tapering linearly to the apex
// at z0 + h. The direction comes from t rationally, and the fit below uses
// no libm function: those pick FMA or other code paths by CPU, and their
// last-bit differences would move the fit's result from machine to
// machine.
struct ConeParameters {
  double cx, cy, t, a0, b0, h;
};

Eigen::Vector2d Direction(double t) {
  return Eigen::Vector2d(1.0 - t * t, 2.0 * t) / (1.0 + t * t);
}

// Each point's first-order distance to the cone's section at its z: for
// rho = |(u / A, v / B)| (1 on the ellipse), (rho - 1) / |grad rho|.
Eigen::VectorXd ConeResiduals(const std::vector<Vec3>& points, double z0,
                              const ConeParameters& c) {
  Eigen::VectorXd r(points.size());
  const Eigen::Vector2d d = Direction(c.t);
  const double cs = d.x(), sn = d.y();
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    const double t = std::max(1.0 - (p.z() - z0) / c.h, 1e-9);
    const double A = c.a0 * t, B = c.b0 * t;
    const double dx = p.x() - c.cx, dy = p.y() - c.cy;
    const double u = cs * dx + sn * dy, v = -sn * dx + cs * dy;
    const double rho = std::sqrt((u / A) * (u / A) + (v / B) * (v / B));
    const double g = std::sqrt((u / (A * A)) * (u / (A * A)) +
                               (v / (B * B)) * (v / (B * B))) /
                     std::max(rho, 1e-300);
    r[i] = (rho - 1.0) / std::max(g, 1e-300);
  }
  return r;
}

// Levenberg-Marquardt on those distances from the extents' cone: the cone
// nearest the blade's surface in the least-squares sense, so that it is a
// fair stand-in where the tip paths run. Central-difference Jacobian.
ConeParameters RefineCone(const std::vector<Vec3>& points, double z0,
                          ConeParameters c) {
  auto pack = [](const ConeParameters& k) {
    Eigen::Matrix<double, 6, 1> x;
    x << k.cx, k.cy, k.t, k.a0, k.b0, k.h;
    return x;
  };
  auto unpack = [](const Eigen::Matrix<double, 6, 1>& x) {
    return ConeParameters{x[0], x[1], x[2], x[3], x[4], x[5]};
  };
  Eigen::Matrix<double, 6, 1> x = pack(c);
  double cost = ConeResiduals(points, z0, c).squaredNorm();
  double mu = 1e-3;
  for (int it = 0; it < 100; ++it) {
    const Eigen::VectorXd r = ConeResiduals(points, z0, unpack(x));
    Eigen::MatrixXd j(points.size(), 6);
    for (int k = 0; k < 6; ++k) {
      const double step = 1e-7 * (1.0 + std::abs(x[k]));
      Eigen::Matrix<double, 6, 1> hi = x, lo = x;
      hi[k] += step;
      lo[k] -= step;
      j.col(k) = (ConeResiduals(points, z0, unpack(hi)) -
                  ConeResiduals(points, z0, unpack(lo))) /
                 (2.0 * step);
    }
    const Eigen::Matrix<double, 6, 6> jtj = j.transpose() * j;
    const Eigen::Matrix<double, 6, 1> jtr = j.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      Eigen::Matrix<double, 6, 6> lhs = jtj;
      lhs.diagonal() += mu * jtj.diagonal().cwiseMax(1e-12);
      const Eigen::Matrix<double, 6, 1> dx = lhs.ldlt().solve(-jtr);
      const Eigen::Matrix<double, 6, 1> next = x + dx;
      if (next[3] > 0.0 && next[4] > 0.0 && next[5] > 0.0) {
        const double trial =
            ConeResiduals(points, z0, unpack(next)).squaredNorm();
        if (trial < cost) {
          const bool small = dx.norm() < 1e-12 * (1.0 + x.norm());
          x = next;
          improved = true;
          mu = std::max(mu / 3.0, 1e-12);
          if (cost - trial < 1e-14 * cost || small) it = 100;
          cost = trial;
          continue;
        }
      }
      mu *= 4.0;
    }
    if (!improved) break;
  }
  return unpack(x);
}

}  // namespace

FittedPart FitTipCone(const std::vector<SurfaceSection>& sections) {
  const std::vector<Vec3> all = AllPoints(sections);
  const Vec3 offset = BoxCentre(all);
  // Each section's centre, principal axes and half-extents along them.
  std::vector<double> z, a, b;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero(),
                  axis = Eigen::Vector2d::Zero();
  for (const SurfaceSection& s : sections) {
    std::vector<Vec3> pts = s.suction;
    pts.insert(pts.end(), s.pressure.begin(), s.pressure.end());
    if (pts.size() < 4)
      throw InputError("sections", "a section with < 4 points");
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    double zm = 0.0;
    for (const Vec3& p : pts) {
      m += p.head<2>() / pts.size();
      zm += p.z() / pts.size();
    }
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const Vec3& p : pts) {
      const Eigen::Vector2d q = p.head<2>() - m;
      cov += q * q.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    Eigen::Vector2d u = eig.eigenvectors().col(1);
    if (axis.dot(u) < 0.0) u = -u;  // one orientation for the average
    axis += u;
    double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
    const Eigen::Vector2d v(-u.y(), u.x());
    for (const Vec3& p : pts) {
      const Eigen::Vector2d q = p.head<2>() - m;
      u_lo = std::min(u_lo, u.dot(q));
      u_hi = std::max(u_hi, u.dot(q));
      v_lo = std::min(v_lo, v.dot(q));
      v_hi = std::max(v_hi, v.dot(q));
    }
    centre += (m + 0.5 * (u_lo + u_hi) * u + 0.5 * (v_lo + v_hi) * v) /
              sections.size();
    z.push_back(zm);
    a.push_back(0.5 * (u_hi - u_lo));
    b.push_back(0.5 * (v_hi - v_lo));
  }
  axis.normalize();
  // The start: a(z) = p + q z by least squares; the apex where a = 0; then
  // b(z) = r (apex - z) with that apex. Refined below on the distances.
  const int n = static_cast<int>(z.size());
  Eigen::MatrixXd m(n, 2);
  Eigen::VectorXd av(n);
  for (int i = 0; i < n; ++i) {
    m.row(i) << 1.0, z[i];
    av[i] = a[i];
  }
  const Eigen::Vector2d line = m.colPivHouseholderQr().solve(av);
  if (n < 2 || !(line[1] < 0.0)) {
    throw InputError("sections", "the tip sections do not taper: no cone");
  }
  const double apex = -line[0] / line[1];
  double num = 0.0, den = 0.0;
  for (int i = 0; i < n; ++i) {
    num += b[i] * (apex - z[i]);
    den += (apex - z[i]) * (apex - z[i]);
  }
  const double rb = num / den;
  const Span span = ZRange(all);
  const double z0 = span.z_lo;
  ConeParameters cone{centre.x(), centre.y(),
                      // tan of half the angle; u and -u are one axis
                      axis.x() >= 0.0 ? axis.y() / (1.0 + axis.x())
                                      : -axis.y() / (1.0 - axis.x()),
                      line[0] + line[1] * z0, rb * (apex - z0), apex - z0};
  cone = RefineCone(all, z0, cone);
  centre = Eigen::Vector2d(cone.cx, cone.cy);
  axis = Direction(cone.t);
  const double h = cone.h, a0 = cone.a0, b0 = cone.b0;
  const double apex_z = z0 + h;
  // F = (1 - (z - z0)/h)^2 - (u/a0)^2 - (v/b0)^2 with q = p - (centre, z0):
  // F = q^T M q + g^T q + 1.
  const Vec3 eu(axis.x(), axis.y(), 0.0), ev(-axis.y(), axis.x(), 0.0);
  const Mat3 mq = Vec3::UnitZ() * Vec3::UnitZ().transpose() / (h * h) -
                  eu * eu.transpose() / (a0 * a0) -
                  ev * ev.transpose() / (b0 * b0);
  const Vec3 g = -2.0 / h * Vec3::UnitZ();
  const Vec3 p0 = Vec3(centre.x(), centre.y(), z0) - offset;
  const Vec3 bq = g - 2.0 * mq * p0;
  const double cq = p0.dot(mq * p0) - g.dot(p0) + 1.0;
  // A one-element braced list would copy the object under clang: say array.
  nlohmann::json faces =
      nlohmann::json::array({QuadricFaceJson("side", mq, bq, cq)});
  AddEnds(&faces, {span.z_lo - offset.z(), span.z_hi - offset.z()});
  FittedPart part{"tip", "elliptic cone"};
  part.fitted = {{"centre", {centre.x(), centre.y()}},
                 {"chord_direction", {axis.x(), axis.y()}},
                 {"semi_axis_a", a0},
                 {"semi_axis_b", b0},
                 {"z0", z0},
                 {"apex_z", apex_z}};
  return Finish(std::move(part), std::move(faces), all, offset);
}

}  // namespace bladepath
