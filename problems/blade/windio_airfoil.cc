#include "problems/blade/windio_airfoil.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <set>
#include <sstream>
#include <vector>

#include "problems/blade/airfoil_closing_segment.h"
#include "problems/blade/airfoil_nose.h"
#include "problems/blade/segments_meet.h"
#include "problems/types.h"

namespace bladepath {
namespace {

// Chord fractions within which an end point counts as being at the trailing
// edge (x = 1) or the outline as reaching the leading edge (x = 0).
constexpr double kEdgeTolerance = 1e-3;
// Smallest enclosed area, in chord^2, of an outline (the thinnest reference
// airfoils enclose about 0.1).
constexpr double kMinArea = 1e-6;

struct Pt {
  double x, y;
  int index;  // in the file
};

using segments::Meet;
using segments::Orient;

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string Edge(const std::vector<Pt>& p, size_t i) {
  return std::to_string(p[i].index) + "-" +
         std::to_string(p[(i + 1) % p.size()].index);
}

bool LexLess(const Pt& a, const Pt& b) {
  return a.x < b.x || (a.x == b.x && a.y < b.y);
}

// An edge of the closed outline from its lexicographically smaller end l:
// pointers into the outline, a sixth of two copies' memory.
struct Edge2 {
  const Pt* l;
  const Pt* r;
};

// Whether b lies above a along the sweep line, for edges active together of
// which a started first (a.l <= b.l in (x, y) order). The sweep runs in
// (x, y) order, so "left of a's direction" is "above" even for a vertical a.
// Collinear edges overlap (or share an end), which the neighbour checks
// report; any fixed order does for them.
bool AboveOf(const Edge2& a, const Edge2& b, int ia, int ib) {
  double o = Orient(*a.l, *a.r, *b.l);
  if (o == 0) o = Orient(*a.l, *a.r, *b.r);
  if (o == 0) return ib > ia;
  return o > 0;
}

// The indices of p in (x, y) order. The outline splits into runs monotone in
// that order (an airfoil's two sides, give or take a few), each already
// sorted, so a k-way merge sorts it in O(n log k): an airfoil's k is small,
// and a sort's median-of-3 pivots are at their worst on its V-shaped x.
std::vector<size_t> LexOrder(const std::vector<Pt>& p) {
  const size_t m = p.size();
  auto up = [&](size_t i) { return LexLess(p[i], p[(i + 1) % m]); };
  // A vertex where the direction turns; a closed outline has one.
  size_t s = 0;
  while (s < m && up((s + m - 1) % m) == up(s)) ++s;
  struct Run {
    size_t next, left;  // next vertex in (x, y) order, vertices left
    bool up;
  };
  // Each run holds its vertices from a turn up to the next turn, that one
  // excluded, so each vertex is in one run.
  std::vector<Run> runs;
  for (size_t k = 0; k < m;) {
    const size_t a = (s + k) % m;
    const bool dir = up(a);
    size_t len = 1;
    while (k + len < m && up((s + k + len) % m) == dir) ++len;
    runs.push_back({dir ? a : (a + len - 1) % m, len, dir});
    k += len;
  }
  auto later = [&](size_t a, size_t b) {  // heap order: smallest head first
    return LexLess(p[runs[b].next], p[runs[a].next]);
  };
  std::vector<size_t> heap(runs.size());
  for (size_t r = 0; r < runs.size(); ++r) heap[r] = r;
  std::make_heap(heap.begin(), heap.end(), later);
  std::vector<size_t> order;
  order.reserve(m);
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), later);
    Run& r = runs[heap.back()];
    order.push_back(r.next);
    if (--r.left == 0) {
      heap.pop_back();
    } else {
      r.next = r.up ? (r.next + 1) % m : (r.next + m - 1) % m;
      std::push_heap(heap.begin(), heap.end(), later);
    }
  }
  return order;
}

// The outline closed by its trailing-edge segment must be a simple polygon:
// no two edges meet except neighbours at their shared vertex, and no edge
// doubles back on its neighbour. Shamos-Hoey sweep: O(n log n) in time and
// O(n) in memory; it reports some meeting pair, not necessarily the first.
void CheckSimple(const std::vector<Pt>& p, const std::string& field) {
  const size_t m = p.size();
  for (size_t i = 0; i < m; ++i) {
    const Pt& a = p[i];
    const Pt& b = p[(i + 1) % m];
    const Pt& c = p[(i + 2) % m];
    const double dot = (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y);
    if (Orient(a, b, c) == 0 && dot < 0) {
      throw InputError(field, "the outline doubles back on itself at point " +
                                  std::to_string(b.index));
    }
  }
  // A vertex visited twice is a touch the sweep would see only as shared
  // ends.
  const std::vector<size_t> order = LexOrder(p);
  for (size_t k = 0; k + 1 < m; ++k) {
    const Pt& a = p[order[k]];
    const Pt& b = p[order[k + 1]];
    if (a.x == b.x && a.y == b.y) {
      throw InputError(
          field, "the outline touches itself (point " +
                     std::to_string(std::min(a.index, b.index)) + " is point " +
                     std::to_string(std::max(a.index, b.index)) + ")");
    }
  }
  std::vector<Edge2> edges(m);
  for (size_t i = 0; i < m; ++i) {
    const Pt& a = p[i];
    const Pt& b = p[(i + 1) % m];
    edges[i] = LexLess(a, b) ? Edge2{&a, &b} : Edge2{&b, &a};
  }
  auto neighbours = [&](size_t i, size_t j) {
    return (i + 1) % m == j || (j + 1) % m == i;
  };
  auto check = [&](size_t i, size_t j) {
    if (neighbours(i, j)) return;
    const Edge2& a = edges[i];
    const Edge2& b = edges[j];
    if (Meet(*a.l, *a.r, *b.l, *b.r)) {
      const size_t lo = std::min(i, j), hi = std::max(i, j);
      throw InputError(field, "the outline crosses itself (segment " +
                                  Edge(p, lo) + " meets segment " +
                                  Edge(p, hi) + ")");
    }
  };
  auto below = [&](int a, int b) {
    if (a == b) return false;
    const Edge2& ea = edges[a];
    const Edge2& eb = edges[b];
    if (!LexLess(*eb.l, *ea.l)) return AboveOf(ea, eb, a, b);
    return !AboveOf(eb, ea, b, a);
  };
  std::set<int, decltype(below)> status(below);
  std::vector<std::set<int, decltype(below)>::iterator> where(m);
  auto insert = [&](int edge) {
    const auto [it, inserted] = status.insert(edge);
    if (!inserted) check(*it, edge);  // order lost: only a crossing does
    where[edge] = it;
    if (it != status.begin()) check(*std::prev(it), edge);
    if (std::next(it) != status.end()) check(*std::next(it), edge);
  };
  auto remove = [&](int edge) {
    const auto it = where[edge];
    if (it != status.begin() && std::next(it) != status.end()) {
      check(*std::prev(it), *std::next(it));
    }
    status.erase(it);
  };
  // Events: each edge's left end (insert) and right end (remove), in the
  // vertices' (x, y) order; the vertices are distinct (checked above), so
  // a vertex's events are those of its two edges. At one point inserts
  // come first, so closed edges touching there are both active; then edge
  // order.
  for (const size_t v : order) {
    const int before = static_cast<int>((v + m - 1) % m),
              after = static_cast<int>(v);
    const int lo = std::min(before, after), hi = std::max(before, after);
    const bool lo_starts = edges[lo].l == &p[v];
    const bool hi_starts = edges[hi].l == &p[v];
    if (lo_starts) insert(lo);
    if (hi_starts) insert(hi);
    if (!lo_starts) remove(lo);
    if (!hi_starts) remove(hi);
  }
}

}  // namespace

void CheckAndOrientAirfoil(AirfoilShape& airfoil, const std::string& field) {
  std::vector<double>& x = airfoil.x;
  std::vector<double>& y = airfoil.y;
  const size_t n = x.size();
  if (y.size() != n) {
    throw InputError(field + ".y", std::to_string(y.size()) + " values for " +
                                       std::to_string(n) + " x values");
  }
  // Trailing edge, one point per side, leading edge, trailing edge.
  if (n < 5) {
    throw InputError(field + ".x", std::to_string(n) +
                                       " points, an outline needs at least 5");
  }
  for (size_t i = 0; i < n; ++i) {
    if (!(x[i] >= 0.0 && x[i] <= 1.0)) {
      throw InputError(field + ".x[" + std::to_string(i) + "]",
                       Num(x[i]) + " outside [0, 1] (chord-normalised)");
    }
    if (!(std::abs(y[i]) <= 1.0)) {
      throw InputError(field + ".y[" + std::to_string(i) + "]",
                       Num(y[i]) + " outside [-1, 1] (chord-normalised)");
    }
  }
  if (x[0] < 1.0 - kEdgeTolerance || x[n - 1] < 1.0 - kEdgeTolerance) {
    throw InputError(field + ".x",
                     "must start and end at the trailing edge x = 1 (starts "
                     "at " +
                         Num(x[0]) + ", ends at " + Num(x[n - 1]) + ")");
  }
  if (*std::min_element(x.begin(), x.end()) > kEdgeTolerance) {
    throw InputError(field + ".x", "does not reach the leading edge x = 0");
  }

  (void)RefitSpikyNose(airfoil);

  // Exact repeats of a point add nothing to the outline; a closed trailing
  // edge (last point = first) is closed by the polygon itself.
  std::vector<Pt> p;
  for (size_t i = 0; i < n; ++i) {
    if (!p.empty() && p.back().x == x[i] && p.back().y == y[i]) continue;
    p.push_back({x[i], y[i], static_cast<int>(i)});
  }
  if (p.size() > 1 && p.front().x == p.back().x && p.front().y == p.back().y) {
    p.pop_back();
  }
  if (p.size() < 3) {
    throw InputError(field, "fewer than 3 distinct points");
  }
  double area = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Pt& a = p[i];
    const Pt& b = p[(i + 1) % p.size()];
    area += 0.5 * (a.x * b.y - b.x * a.y);
  }
  if (std::abs(area) < kMinArea) {
    throw InputError(field, "the outline encloses no area");
  }
  CheckSimple(p, field);
  // Trailing edge, suction side (y > 0), leading edge, pressure side is
  // counter-clockwise in (x, y).
  if (area < 0) {
    std::reverse(x.begin(), x.end());
    std::reverse(y.begin(), y.end());
  }
  (void)OpenDrawnTrailingEdge(airfoil);
}

}  // namespace bladepath
