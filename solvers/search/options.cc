#include "solvers/search/options.h"

namespace bladepath::search {

bool LocalSolverAlone(const nlohmann::json& options) {
  return options.at("search.strategy").get<std::string>() == "none";
}

bool SearchOptionOn(const nlohmann::json& options, const std::string& key) {
  return !LocalSolverAlone(options) && options.at(key).get<bool>();
}

SharedOptions ReadSharedOptions(const nlohmann::json& options) {
  SharedOptions s;
  s.reuse_settled = SearchOptionOn(options, "search.reuse_settled");
  s.surface_path = SearchOptionOn(options, "search.surface_path");
  return s;
}

FirstStage ReadFirstStage(const nlohmann::json& options, FirstStage fallback) {
  const std::string value = options.at("search.first_stage").get<std::string>();
  if (value == "auto") return fallback;
  if (value == "levels") return FirstStage::kLevels;
  if (value == "multistart") return FirstStage::kMultistart;
  if (value == "projected") return FirstStage::kProjected;
  throw InputError(
      "search.first_stage",
      "must be auto, levels, multistart or projected, got '" + value + "'");
}

SearchPhaseSettings ReadSearchPhaseSettings(const nlohmann::json& options) {
  SearchPhaseSettings s = DefaultSearchPhaseSettings();
  s.cut_search = SearchOptionOn(options, "search.cut_search");
  s.discrete_start = SearchOptionOn(options, "search.discrete_start");
  s.proof_search = SearchOptionOn(options, "search.proof");
  s.proof_gap = SearchGap(options, kProofSearchGap);
  return s;
}

double SearchGap(const nlohmann::json& options, double automatic) {
  const double gap = options.value("search.gap", 0.0);
  if (gap == 0.0) return automatic;
  if (!(gap > 0 && gap < 1)) {
    throw InputError("search.gap", "must be 0 (automatic) or lie in (0, 1)");
  }
  return gap;
}

void RejectRemovedSearchOption(const std::string& key,
                               const std::string& field) {
  if (key == "search.detour_start") {
    throw InputError(field,
                     "removed; the branch and bound (search.proof) finds "
                     "the way round it searched for (docs/cut_search.md)");
  }
}

}  // namespace bladepath::search
