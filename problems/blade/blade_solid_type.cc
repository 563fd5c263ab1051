#include "problems/blade/blade_solid_type.h"

#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "problems/blade/blade_solid.h"
#include "problems/blade/windio.h"
#include "problems/json_fields.h"
#include "problems/solid_registry.h"

namespace bladepath {
namespace {

// A windIO blade between two spans; the file is relative to the problem
// file's directory.
std::shared_ptr<const Solid> MakeWindioBlade(const nlohmann::json& j,
                                             const std::string& field,
                                             const std::string& base_dir) {
  CheckKeys(j, field, {"type", "file", "span"});
  const std::string file = GetString(j, "file", field);
  if (file.empty()) throw InputError(Join(field, "file"), "must not be empty");
  const nlohmann::json& span = j.at("span");
  if (!span.is_array() || span.size() != 2 || !span[0].is_number() ||
      !span[1].is_number()) {
    throw InputError(Join(field, "span"), "expected [s0, s1], two numbers");
  }
  const std::string path =
      file[0] == '/' || base_dir.empty() ? file : base_dir + "/" + file;
  // The problem file's field is what the user wrote; the reader names yaml
  // paths inside the file once it is open.
  if (!std::ifstream(path)) {
    throw InputError(Join(field, "file"), "cannot open '" + path + "'");
  }
  return MakeBladeSolid(ReadWindioBlade(path), span[0].get<double>(),
                        span[1].get<double>(), field, j);
}

// Runs at start-up whenever this object file is linked (see the header).
const bool kRegistered = (RegisterBladeSolidTypes(), true);

}  // namespace

void RegisterBladeSolidTypes() {
  RegisterSolidType("windio_blade",
                    SolidType{MakeWindioBlade, BladeSurfacePoint});
}

}  // namespace bladepath
