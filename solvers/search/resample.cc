#include "solvers/search/resample.h"

#include <algorithm>
#include <vector>

namespace bladepath::search {

Path StraightLineAt(const Problem& problem, int num_waypoints) {
  Problem resized = problem;
  resized.num_waypoints = num_waypoints;
  return StraightLinePath(resized);
}

Path ResampleByIndex(const Eigen::Ref<const Path>& path, int n) {
  const int m = static_cast<int>(path.rows());
  Path out(n, 3);
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) * (m - 1) / (n - 1);
    const int j = std::min(static_cast<int>(s), m - 2);
    const double f = s - j;
    out.row(i) = (1.0 - f) * path.row(j) + f * path.row(j + 1);
  }
  out.row(0) = path.row(0);
  out.row(n - 1) = path.row(m - 1);
  return out;
}

Path ResampleByLength(const Eigen::Ref<const Path>& path, int n) {
  const int m = static_cast<int>(path.rows());
  std::vector<double> at(m, 0.0);  // arc length at each waypoint
  for (int i = 1; i < m; ++i) {
    at[i] = at[i - 1] + (path.row(i) - path.row(i - 1)).norm();
  }
  Path out(n, 3);
  out.row(0) = path.row(0);
  out.row(n - 1) = path.row(m - 1);
  int j = 0;
  for (int i = 1; i + 1 < n; ++i) {
    const double s = at[m - 1] * i / (n - 1);
    while (j + 2 < m && at[j + 1] < s) ++j;
    const double span = at[j + 1] - at[j];
    const double f = span > 0.0 ? (s - at[j]) / span : 0.0;
    out.row(i) = (1.0 - f) * path.row(j) + f * path.row(j + 1);
  }
  return out;
}

}  // namespace bladepath::search
