#include "problems/certify/check.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>

#include "problems/certify/ball.h"
#include "problems/certify/certificate.h"
#include "problems/certify/dual_bound.h"
#include "problems/certify/inscribed_cone.h"
#include "problems/certify/polar.h"
#include "problems/certify/polar_cases.h"
#include "problems/problem.h"

namespace bladepath::certify {
namespace {

struct Reject {
  std::string reason;
};

const nlohmann::json& Field(const nlohmann::json& j, const char* key,
                            const std::string& where) {
  if (!j.is_object() || !j.contains(key)) {
    throw Reject{where + ": missing '" + key + "'"};
  }
  return j.at(key);
}

long long Int(const nlohmann::json& j, const char* key,
              const std::string& where) {
  const nlohmann::json& v = Field(j, key, where);
  if (!v.is_number_integer()) {
    throw Reject{where + "." + key + ": expected an integer"};
  }
  return v.get<long long>();
}

double Real(const nlohmann::json& v, const std::string& where) {
  if (!v.is_number()) throw Reject{where + ": expected a number"};
  return v.get<double>();
}

// A split's or a range's plane normal and bounds.
void ReadSlab(const nlohmann::json& j, const std::string& where,
              SpatialSplit* s) {
  const nlohmann::json& dir = Field(j, "direction", where);
  if (!dir.is_array() || dir.size() != 3) {
    throw Reject{where + ".direction: expected 3 numbers"};
  }
  for (int k = 0; k < 3; ++k) s->a[k] = Real(dir[k], where + ".direction");
  s->lo = Real(Field(j, "lo", where), where + ".lo");
  s->hi = Real(Field(j, "hi", where), where + ".hi");
}

double CheckProof(const QuadricPath& qp, const nlohmann::json& c,
                  int* leaf_count);

double Check(const nlohmann::json& c, int* leaf_count) {
  // Version 4 added the polar leaves, version 5 their cases (polar_cases.h):
  // a version-3 certificate has none, a version-4 one only covered nodes.
  if (Field(c, "format", "certificate") != kCertificateFormat ||
      Int(c, "version", "certificate") < 3 ||
      Int(c, "version", "certificate") > kCertificateVersion) {
    throw Reject{"not a bladepath certificate of version 3 to " +
                 std::to_string(kCertificateVersion)};
  }
  Problem problem;
  try {
    problem = ParseProblem(Field(c, "problem", "certificate"));
  } catch (const InputError& e) {
    throw Reject{std::string("problem: ") + e.what()};
  }
  QuadricPath qp;
  std::string why;
  if (!ToQuadricPath(problem, &qp, &why)) throw Reject{why};
  const nlohmann::json& method = Field(c, "method", "certificate");
  if (method == "dual_branch_and_bound") return CheckProof(qp, c, leaf_count);
  if (method != "inscribed_solid") throw Reject{"unknown method"};
  // The inscribed solid lies in the cone (inscribed_check.h), so every
  // path of the cone is outside it: its proof bounds the cone's optimum.
  const nlohmann::json& in = Field(c, "inscribed", "certificate");
  InscribedSolid s;
  try {
    s = InscribedFromJson(in);
  } catch (const std::exception& e) {
    throw Reject{std::string("inscribed: ") + e.what()};
  }
  if (!CheckInscribed(qp.faces, s, &why)) throw Reject{why};
  QuadricPath inner = qp;
  inner.faces = s.faces;
  inner.on_surface = false;
  const double lower = CheckProof(inner, in, leaf_count);
  const double claimed =
      Real(Field(c, "claimed_lower_bound", "certificate"), "claimed");
  if (!(lower >= claimed)) {
    throw Reject{"the inscribed proof proves less than claimed_lower_bound"};
  }
  return lower;
}

// The proof tree and leaves of `c` for the problem `qp`; the verified bound.
double CheckProof(const QuadricPath& qp, const nlohmann::json& c,
                  int* leaf_count) {
  const int m = qp.num_free;
  const int faces = static_cast<int>(qp.faces.size());

  // Tree: parents precede children; assignments and cuts follow from the
  // root. Each node keeps only what it adds (a face at a waypoint, or a
  // cut), and a node's assignment and cuts are gathered up its ancestors
  // where needed: a chain of N nodes would otherwise hold N assignments.
  const nlohmann::json& tree = Field(c, "tree", "certificate");
  if (!tree.is_array() || tree.empty()) throw Reject{"tree: empty"};
  const int count = static_cast<int>(tree.size());
  std::vector<int> parent_of(count, -1), fix_w(count, -1), fix_f(count, -1);
  std::vector<bool> has_cut(count, false);
  std::vector<Cut> cut_of(count);
  const auto face_at = [&](int k, int w) {
    for (; k > 0; k = parent_of[k]) {
      if (fix_f[k] >= 0 && fix_w[k] == w) return fix_f[k];
    }
    return -1;
  };
  const auto assignment_of = [&](int k) {
    Assignment sigma(m, -1);
    for (; k > 0; k = parent_of[k]) {
      if (fix_f[k] >= 0) sigma[fix_w[k]] = fix_f[k];
    }
    return sigma;
  };
  const auto cuts_of = [&](int k) {
    std::vector<Cut> cuts;
    for (; k > 0; k = parent_of[k]) {
      if (has_cut[k]) cuts.push_back(cut_of[k]);
    }
    std::reverse(cuts.begin(), cuts.end());  // in the order of ancestors
    return cuts;
  };
  std::vector<int> branch(count, -1);
  std::vector<std::vector<int>> children(count);
  std::vector<bool> spatial(count, false);
  std::vector<bool> range(count, false);
  std::vector<SpatialSplit> split(count);
  double lower = std::numeric_limits<double>::infinity();
  for (int k = 0; k < count; ++k) {
    const std::string where = "tree[" + std::to_string(k) + "]";
    const nlohmann::json& n = tree[k];
    if (Int(n, "id", where) != k) throw Reject{where + ": id out of order"};
    const long long parent = Int(n, "parent", where);
    branch[k] = static_cast<int>(Int(n, "branch", where));
    if (branch[k] >= m || branch[k] < -1) throw Reject{where + ": bad branch"};
    const nlohmann::json& ch = Field(n, "children", where);
    if (!ch.is_array()) throw Reject{where + ".children: expected an array"};
    for (const nlohmann::json& x : ch) {
      if (!x.is_number_integer()) throw Reject{where + ".children: integers"};
      children[k].push_back(x.get<int>());
    }
    if (n.contains("range")) {
      if (branch[k] < 0 || n.contains("split")) {
        throw Reject{where + ": a range needs a branch and no split"};
      }
      SpatialSplit& s = split[k];
      range[k] = true;
      s.waypoint = branch[k];
      ReadSlab(n.at("range"), where + ".range", &s);
    }
    if (n.contains("split")) {
      if (branch[k] < 0) throw Reject{where + ": a split without a branch"};
      const nlohmann::json& sp = n.at("split");
      const std::string ws = where + ".split";
      SpatialSplit& s = split[k];
      spatial[k] = true;
      s.waypoint = branch[k];
      ReadSlab(sp, ws, &s);
      s.at = Real(Field(sp, "at", ws), ws + ".at");
      const nlohmann::json& re = Field(sp, "range_energy", ws);
      s.from_ball = !re.is_null();
      if (s.from_ball) s.range_energy = Real(re, ws + ".range_energy");
    }
    if (k == 0) {
      if (parent != -1) throw Reject{"tree[0]: the root has no parent"};
      continue;
    }
    if (parent < 0 || parent >= k) throw Reject{where + ": bad parent"};
    const long long w = Int(n, "waypoint", where);
    const long long f = Int(n, "face", where);
    if (branch[parent] != w) {
      throw Reject{where + ": fixes a waypoint its parent does not branch"};
    }
    parent_of[k] = static_cast<int>(parent);
    if (range[parent]) {
      // Children: a.p <= lo, the slab [lo, hi], a.p >= hi.
      const std::vector<int>& sib = children[parent];
      int side = -2;
      for (int j = 0; j < 3 && sib.size() == 3; ++j) {
        if (sib[j] == k) side = j - 1;
      }
      if (f != -1 || side == -2) {
        throw Reject{where + ": not one of its range parent's three parts"};
      }
      const SpatialSplit& s = split[parent];
      has_cut[k] = true;
      cut_of[k] = Cut{s.waypoint, s.a, s.lo, s.hi, side};
      continue;
    }
    if (spatial[parent]) {
      // The first child takes [lo, at], the second [at, hi].
      const std::vector<int>& sib = children[parent];
      const int side = sib.size() == 2 && sib[0] == k   ? 0
                       : sib.size() == 2 && sib[1] == k ? 1
                                                        : -1;
      if (f != -1 || side < 0) {
        throw Reject{where + ": not one of its split parent's two slabs"};
      }
      const SpatialSplit& s = split[parent];
      has_cut[k] = true;
      cut_of[k] = Cut{s.waypoint, s.a, side == 0 ? s.lo : s.at,
                      side == 0 ? s.at : s.hi};
      continue;
    }
    if (w < 0 || w >= m || f < 0 || f >= faces) {
      throw Reject{where + ": waypoint or face out of range"};
    }
    if (face_at(static_cast<int>(parent), static_cast<int>(w)) != -1) {
      throw Reject{where + ": waypoint fixed twice"};
    }
    fix_w[k] = static_cast<int>(w);
    fix_f[k] = static_cast<int>(f);
  }
  // Coverage: a branched node's children are exactly one per face; a split
  // node's two slabs cover the range its cuts or its ball give.
  std::vector<int> leaf_of(count, -1);
  for (int k = 0; k < count; ++k) {
    const std::string where = "tree[" + std::to_string(k) + "]";
    if (branch[k] < 0) {
      if (!children[k].empty()) throw Reject{where + ": a leaf with children"};
      continue;
    }
    for (size_t j = 0; j < children[k].size(); ++j) {
      const int ch = children[k][j];
      if (ch <= k || ch >= count || Int(tree[ch], "parent", where) != k) {
        throw Reject{where + ": child " + std::to_string(ch) + " is not its"};
      }
      // A child listed twice would stand for two parts and leave one out.
      for (size_t i = 0; i < j; ++i) {
        if (children[k][i] == ch) throw Reject{where + ": a child twice"};
      }
    }
    if (range[k]) {
      // Every a.p lies in one of the three parts: coverage needs exact
      // quadrics only.
      const SpatialSplit& s = split[k];
      QuadricCoefficients q;
      if (children[k].size() != 3 ||
          !CutQuadric(Cut{s.waypoint, s.a, s.lo, s.hi, 0}, &q) ||
          !CutQuadric(Cut{s.waypoint, s.a, s.lo, s.hi, -1}, &q) ||
          !CutQuadric(Cut{s.waypoint, s.a, s.lo, s.hi, 1}, &q)) {
        throw Reject{where + ": a range needs three parts and exact cuts"};
      }
      continue;
    }
    if (spatial[k]) {
      const SpatialSplit& s = split[k];
      QuadricCoefficients q;
      if (children[k].size() != 2 || !(s.lo < s.at && s.at < s.hi) ||
          !CutQuadric(Cut{s.waypoint, s.a, s.lo, s.at}, &q) ||
          !CutQuadric(Cut{s.waypoint, s.a, s.at, s.hi}, &q)) {
        throw Reject{where + ": a split needs two exact slabs lo < at < hi"};
      }
      double lo, hi;
      const bool range =
          s.from_ball ? BallRange(qp, s.waypoint, s.a, s.range_energy, &lo, &hi)
                      : CutRange(cuts_of(k), s.waypoint, s.a, &lo, &hi);
      if (!range || !(s.lo <= lo && hi <= s.hi)) {
        throw Reject{where + ": the split's slabs do not cover its range"};
      }
      // Paths above the ball's energy are not covered: they are above it.
      if (s.from_ball) lower = std::min(lower, s.range_energy);
      continue;
    }
    if (static_cast<int>(children[k].size()) != faces) {
      throw Reject{where + ": branched into " +
                   std::to_string(children[k].size()) + " children, not one " +
                   "per face (" + std::to_string(faces) + ")"};
    }
    std::vector<bool> seen(faces, false);
    for (int ch : children[k]) {
      // A face child fixes its parent's branch (checked above).
      const int f = fix_f[ch];
      if (seen[f]) throw Reject{where + ": a face twice among its children"};
      seen[f] = true;
    }
  }
  // Leaves: one proof per unbranched node, each verified.
  const nlohmann::json& leaves = Field(c, "leaves", "certificate");
  if (!leaves.is_array()) throw Reject{"leaves: expected an array"};
  std::map<long long, PolarCases> polar;  // by face
  for (size_t l = 0; l < leaves.size(); ++l) {
    const std::string where = "leaves[" + std::to_string(l) + "]";
    const nlohmann::json& leaf = leaves[l];
    const long long node = Int(leaf, "node", where);
    if (node < 0 || node >= count || branch[node] >= 0) {
      throw Reject{where + ": not a leaf of the tree"};
    }
    if (leaf_of[node] >= 0) throw Reject{where + ": a second proof of a node"};
    leaf_of[node] = static_cast<int>(l);
    if (leaf.contains("kind") && leaf.at("kind") == "polar") {
      const long long f = Int(leaf, "face", where);
      const double energy = Real(Field(leaf, "bound", where), where + ".bound");
      if (f < 0 || f >= static_cast<long long>(qp.faces.size()) ||
          !IsCircularCylinder(qp.faces[f])) {
        throw Reject{where + ": its face is not a circular cylinder"};
      }
      PolarCases& cases =
          polar.try_emplace(f, qp, static_cast<int>(f)).first->second;
      if (!(cases.Bound(assignment_of(static_cast<int>(node)), energy,
                        energy) >= energy)) {
        throw Reject{where + ": the polar bound is below the recorded bound"};
      }
      lower = std::min(lower, energy);
      continue;
    }
    if (leaf.contains("kind")) {
      if (leaf.at("kind") != "ball") throw Reject{where + ": unknown kind"};
      const long long w = Int(leaf, "waypoint", where);
      const double energy = Real(Field(leaf, "bound", where), where + ".bound");
      const int face = w < 0 || w >= m ? -1
                                       : face_at(static_cast<int>(node),
                                                 static_cast<int>(w));
      if (face < 0 || !BallExcludes(qp, static_cast<int>(w), face, energy)) {
        throw Reject{where + ": the ball does not exclude its face"};
      }
      lower = std::min(lower, energy);
      continue;
    }
    const nlohmann::json& f = Field(leaf, "faces", where);
    const nlohmann::json& mult = Field(leaf, "multipliers", where);
    if (!f.is_array() || static_cast<int>(f.size()) != m || !mult.is_array() ||
        static_cast<int>(mult.size()) != m) {
      throw Reject{where + ": faces and multipliers need one per waypoint"};
    }
    const std::vector<Cut> node_cuts = cuts_of(static_cast<int>(node));
    const Assignment sigma = assignment_of(static_cast<int>(node));
    const int k_cuts = static_cast<int>(node_cuts.size());
    const nlohmann::json& cut_mult = Field(leaf, "cut_multipliers", where);
    if (!cut_mult.is_array() || static_cast<int>(cut_mult.size()) != k_cuts) {
      throw Reject{where + ": cut_multipliers need one per cut of its node"};
    }
    Eigen::VectorXd lambda(m + k_cuts);
    for (int i = 0; i < m; ++i) {
      if (!f[i].is_number_integer() || f[i].get<int>() != sigma[i]) {
        throw Reject{where + ": faces differ from the tree's assignment"};
      }
      lambda[i] = Real(mult[i], where + ".multipliers");
    }
    for (int j = 0; j < k_cuts; ++j) {
      lambda[m + j] = Real(cut_mult[j], where + ".cut_multipliers");
    }
    const double shift = Real(Field(leaf, "shift", where), where + ".shift");
    const double claimed = Real(Field(leaf, "bound", where), where + ".bound");
    const SoundBound s = VerifyBound(qp, sigma, node_cuts, lambda, shift);
    if (!s.valid) throw Reject{where + ": " + s.reason};
    // The recorded bound is what these multipliers prove: a changed
    // multiplier shows (a proof that happens to be stronger is not the
    // one recorded either).
    if (!(s.bound >= claimed) ||
        s.bound > claimed + 1e-12 * std::abs(claimed)) {
      char msg[200];
      std::snprintf(msg, sizeof msg,
                    ": verified bound %.17g differs from the recorded %.17g",
                    s.bound, claimed);
      throw Reject{where + msg};
    }
    lower = std::min(lower, s.bound);
  }
  for (int k = 0; k < count; ++k) {
    if (branch[k] < 0 && leaf_of[k] < 0) {
      throw Reject{"tree[" + std::to_string(k) + "]: a leaf without a proof"};
    }
  }
  const double claimed =
      Real(Field(c, "claimed_lower_bound", "certificate"), "claimed");
  if (!(lower >= claimed)) {
    throw Reject{"the leaves prove less than claimed_lower_bound"};
  }
  *leaf_count = static_cast<int>(leaves.size());
  return lower;
}

}  // namespace

CheckResult CheckCertificate(const nlohmann::json& certificate) {
  const auto t0 = std::chrono::steady_clock::now();
  CheckResult r;
  try {
    r.lower_bound = Check(certificate, &r.leaves);
    r.valid = true;
  } catch (const Reject& e) {
    r.reason = e.reason;
  } catch (const std::exception& e) {
    r.reason = std::string("malformed certificate: ") + e.what();
  }
  r.wall_time_ms =
      1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
                .count();
  return r;
}

CheckResult CheckCertificateFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("--check", "cannot open '" + path + "'");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception&) {
    throw InputError("--check", "'" + path + "' is not valid JSON");
  }
  return CheckCertificate(j);
}

}  // namespace bladepath::certify
