// Usage: sector_branch_bound PROBLEM.json RESULT.json MAX_NODES
// A prototype branch and bound over per-waypoint sectors of a thin elliptic
// cone's eccentric angle (every free waypoint on the lateral face), each
// sector adding its wedge half-spaces and secant plane as cuts (as in
// secant_cuts.cc: an estimate, not a proof); RESULT's energy is the
// incumbent. Prints the bound reached and the nodes.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <queue>

#include "problems/certify/dual_bound.h"
#include "problems/metrics.h"
#include "problems/problem.h"
using namespace bladepath;
using namespace bladepath::certify;
struct Node {
  std::vector<int> depth, index;
  double bound;
  Eigen::VectorXd warm;
};
bool operator<(const Node& a, const Node& b) { return a.bound > b.bound; }
int main(int argc, char** argv) {
  const Problem p = LoadProblem(argv[1]);
  std::ifstream in(argv[2]);
  nlohmann::json r = nlohmann::json::parse(in);
  const long max_nodes = argc > 3 ? std::atol(argv[3]) : 2000;
  std::ifstream pin(argv[1]);
  nlohmann::json pj = nlohmann::json::parse(pin);
  const double a0 = pj["solid"]["semi_axis_a"], b0 = pj["solid"]["semi_axis_b"],
               apex = pj["solid"]["apex_z"];
  Path x(p.num_waypoints, 3);
  for (int i = 0; i < p.num_waypoints; ++i)
    for (int c = 0; c < 3; ++c) x(i, c) = r["waypoints"][i][c];
  const double E = PathEnergy(x);
  QuadricPath qp;
  std::string why;
  if (!ToQuadricPath(p, &qp, &why)) return 1;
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
  const bool on = qp.on_surface;
  Assignment all(m, cone), none(m, -1);
  auto cuts_of = [&](const Node& n) {
    std::vector<Cut> cuts;
    for (int i = 0; i < m; ++i) {
      if (n.depth[i] == 0) continue;
      const double w = 2 * M_PI / (1 << n.depth[i]);
      const double t0 = -M_PI + n.index[i] * w, t1 = t0 + w;
      cuts.push_back(Cut{i, Vec3(-std::sin(t0) / a0, std::cos(t0) / b0, 0),
                         -1.0, 0.0, +1});
      if (n.depth[i] >= 2)
        cuts.push_back(Cut{i, Vec3(std::sin(t1) / a0, -std::cos(t1) / b0, 0),
                           -1.0, 0.0, +1});
      if (n.depth[i] >= 2) {
        const double tm = 0.5 * (t0 + t1), cw = std::cos(w / 2);
        cuts.push_back(
            Cut{i, Vec3(std::cos(tm) / a0, std::sin(tm) / b0, cw / apex), -1.0,
                cw, +1});
      }
    }
    return cuts;
  };
  const double thr = E * (1 - 1e-6);
  auto bound = [&](Node& n, Path* mini) {
    const std::vector<Cut> cuts = cuts_of(n);
    DualOptions o;
    o.stop_above = thr;
    const DualResult a = MaximiseDual(qp, all, cuts, Eigen::VectorXd(), o);
    double b = a.sound.valid ? a.sound.bound : -1e300;
    *mini = a.minimiser;
    if (b < thr) {
      const DualResult c = MaximiseDual(qp, none, cuts, Eigen::VectorXd(), o);
      if (c.sound.valid && c.sound.bound > b) {
        b = c.sound.bound;
        *mini = c.minimiser;
      }
    }
    return b;
  };
  const auto t0c = std::chrono::steady_clock::now();
  std::priority_queue<Node> q;
  Node root{std::vector<int>(m, 0), std::vector<int>(m, 0), 0, {}};
  Path mini;
  root.bound = bound(root, &mini);
  q.push(root);
  long nodes = 1;
  double lb = root.bound;
  std::printf("E %.10g root %.10g\n", E, root.bound);
  while (!q.empty() && nodes < max_nodes) {
    Node cur = q.top();
    q.pop();
    lb = cur.bound;
    if (cur.bound >= thr) break;
    Path mm;
    bound(cur, &mm);
    // refine the waypoint deepest inside the cone at the minimiser, else the
    // widest sector
    int br = -1;
    double worst = 0;
    for (int i = 0; i < m; ++i) {
      const Vec3 v = mm.row(i + 1).transpose();
      const double k = 1 - v.z() / apex;
      const double d =
          k * k - (v.x() / a0) * (v.x() / a0) - (v.y() / b0) * (v.y() / b0);
      const double score =
          (on ? std::abs(d) : d) * std::pow(2.0, -0.5 * cur.depth[i]);
      if (cur.depth[i] < 12 && score > worst) {
        worst = score;
        br = i;
      }
    }
    if (br < 0) {
      for (int i = 0; i < m; ++i)
        if (cur.depth[i] < 12 && (br < 0 || cur.depth[i] < cur.depth[br]))
          br = i;
    }
    if (br < 0) break;
    for (int s = 0; s < 2; ++s) {
      Node c = cur;
      c.depth[br] += 1;
      c.index[br] = 2 * cur.index[br] + s;
      Path mc;
      c.bound = std::max(cur.bound, bound(c, &mc));
      ++nodes;
      if (c.bound < thr) q.push(c);
    }
  }
  if (q.empty()) lb = thr;
  const double ms = std::chrono::duration<double, std::milli>(
                        std::chrono::steady_clock::now() - t0c)
                        .count();
  std::printf("nodes %ld lower %.10g gap %.3g open %zu  %.0f ms\n", nodes, lb,
              (E - lb) / E, q.size(), ms);
}
