// Usage: secant_cuts PROBLEM.json RESULT.json K
// The dual bound of a thin elliptic cone's assignment with every free
// waypoint on the lateral face: plain, and with the wedge half-spaces and
// the secant plane of each waypoint's sector (K even sectors of the
// eccentric angle, each waypoint's taken from RESULT's path), with and
// without the face rows. The cuts are computed in floating point without
// rounding allowances: an estimate of what such a relaxation reaches, not
// a proof.
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "problems/certify/dual_bound.h"
#include "problems/metrics.h"
#include "problems/problem.h"
using namespace bladepath;
using namespace bladepath::certify;
int main(int argc, char** argv) {
  const Problem p = LoadProblem(argv[1]);
  std::ifstream in(argv[2]);
  nlohmann::json r = nlohmann::json::parse(in);
  const int sectors = argc > 3 ? std::atoi(argv[3]) : 4;
  std::ifstream pin(argv[1]);
  nlohmann::json pj = nlohmann::json::parse(pin);
  const double a0 = pj["solid"]["semi_axis_a"], b0 = pj["solid"]["semi_axis_b"],
               apex = pj["solid"]["apex_z"];
  Path x(p.num_waypoints, 3);
  for (int i = 0; i < p.num_waypoints; ++i)
    for (int c = 0; c < 3; ++c) x(i, c) = r["waypoints"][i][c];
  QuadricPath qp;
  std::string why;
  if (!ToQuadricPath(p, &qp, &why)) {
    std::printf("%s\n", why.c_str());
    return 1;
  }
  int cone = 0;
  double best = 0;
  for (int f = 0; f < (int)qp.faces.size(); ++f) {
    double n = qp.faces[f].A.norm();
    if (n > best) {
      best = n;
      cone = f;
    }
  }
  const int m = qp.num_free;
  Assignment all(m, cone), none(m, -1);
  std::vector<Cut> cuts;
  for (int i = 0; i < m; ++i) {
    const Vec3 q = x.row(i + 1).transpose();
    // eccentric angle of the waypoint in the scaled section
    const double th = std::atan2(q.y() / b0, q.x() / a0);
    const double w = 2 * M_PI / sectors;
    const double t0 = std::floor(th / w) * w, t1 = t0 + w;
    // wedge half-spaces through the axis: cross-section points (a0 k cos t, b0
    // k sin t) sector boundary rays u0 = (a0 cos t0, b0 sin t0), u1; region
    // between: n0.p>=0, n1.p>=0
    Vec3 n0(-b0 * std::sin(t0), a0 * std::cos(t0), 0),
        n1(b0 * std::sin(t1), -a0 * std::cos(t1), 0);
    cuts.push_back(Cut{i, n0, -1.0, 0.0, +1});
    cuts.push_back(Cut{i, n1, -1.0, 0.0, +1});
    // secant through (a0 k cos t0, b0 k sin t0) and (.. t1): in scaled coords
    // (X/a0, Y/b0) the chord of the unit circle between angles t0, t1:
    // cos((t0+t1)/2) X + sin(..) Y >= k cos(w/2)
    const double tm = 0.5 * (t0 + t1), cw = std::cos(w / 2);
    Vec3 s(std::cos(tm) / a0, std::sin(tm) / b0, cw / apex);
    cuts.push_back(Cut{i, s, -1.0, cw, +1});
  }
  const DualResult plain = MaximiseDual(qp, all, Eigen::VectorXd());
  const DualResult with = MaximiseDual(qp, all, cuts, Eigen::VectorXd());
  const DualResult only = MaximiseDual(qp, none, cuts, Eigen::VectorXd());
  std::printf(
      "E %.10g plain %.10g (%d steps) rows+cuts %.10g (%d) cuts-only %.10g "
      "(%d)\n",
      PathEnergy(x), plain.sound.bound, plain.newton_steps, with.sound.bound,
      with.newton_steps, only.sound.bound, only.newton_steps);
}
