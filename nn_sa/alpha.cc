#include "nn_sa/alpha.h"

#include <cmath>

namespace bladepath::nn_sa {

double CurvatureAlpha(const std::vector<CurvatureRange>& ranges, double length,
                      AlphaForm form) {
  if (ranges.empty()) return 0.0;
  double variation = 0.0;
  for (const CurvatureRange& r : ranges) {
    variation += std::abs(r.k_max - r.k_min);
  }
  // (l * sum) / M, in this order, as before the sum form existed: alpha
  // feeds a chaotic flow, and its last bit shows in capped runs.
  const double faces =
      form == AlphaForm::kMean ? static_cast<double>(ranges.size()) : 1.0;
  const double d = length * variation / faces;
  return d / (1.0 + d);
}

double CurvatureAlpha(const Problem& problem, AlphaForm form) {
  std::vector<CurvatureRange> ranges;
  for (int m = 0; m < problem.solid->num_faces(); ++m) {
    ranges.push_back(problem.solid->FaceCurvatureRange(m));
  }
  return CurvatureAlpha(ranges, 0.5 * (problem.goal - problem.start).norm(),
                        form);
}

double AlphaPreset(const std::string& name, const std::string& field) {
  if (name == "root") return 0.36;
  if (name == "middle") return 0.57;
  if (name == "tip") return 0.59;
  throw InputError(
      field, "unknown value '" + name + "'; expected one of root, middle, tip");
}

}  // namespace bladepath::nn_sa
