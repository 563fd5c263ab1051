#pragma once

#include <optional>
#include <string>
#include <vector>

#include "problems/problem.h"

namespace bladepath::nn_sa {

// Eq. 14, reconstructed (its form is lost; docs/nn_sa.md): with the mean
// curvature variation of the M faces made dimensionless by a length l,
//   D = l * (1/M) sum_m (k_m,max - k_m,min),   alpha = D / (1 + D).
// alpha is 0 for an all-flat part, lies in [0, 1) and grows strictly with
// every face's variation k_m,max - k_m,min.
// How eq. 14 aggregates the faces (docs/nn_sa.md): kMean, (1/M) sum_m as
// above; kSum, sum_m without 1/M, so a flat face adds nothing instead of
// diluting the curved ones.
enum class AlphaForm { kMean, kSum };
double CurvatureAlpha(const std::vector<CurvatureRange>& ranges, double length,
                      AlphaForm form = AlphaForm::kMean);
// l = |goal - start| / 2: the half-span over which the part bends the path.
double CurvatureAlpha(const Problem& problem,
                      AlphaForm form = AlphaForm::kMean);

// The paper's alpha for its parts (Section 3.2): root 0.36, middle 0.57,
// tip 0.59. Throws InputError(field) for another name.
double AlphaPreset(const std::string& name,
                   const std::string& field = "nn_sa.alpha_preset");

}  // namespace bladepath::nn_sa
