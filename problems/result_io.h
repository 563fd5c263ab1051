#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "problems/solver.h"

namespace bladepath {

// The result JSON of `bladepath solve` (doubles in round-trip precision).
nlohmann::json ResultToJson(const Problem& problem, const std::string& solver,
                            const SolveResult& result);
std::string DumpJson(const nlohmann::json& j);  // %.17g doubles, 2-space indent
// Reads a result file's waypoints (for --init); checks N and the end points.
// `field` names the file in errors.
Path LoadInitialPath(const std::string& path, const Problem& problem,
                     const std::string& field = "--init");
// Writes text to path atomically (temporary file, then rename).
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace bladepath
