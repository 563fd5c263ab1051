#pragma once

// The solid types a problem file may name ("solid": {"type": ...}): a table
// from type name to factory. The quadric types (problems/solids.cc) are always
// there; other libraries add theirs (problems/blade/ adds windio_blade), so
// that the generic layer builds every solid without knowing its code.

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "problems/solid.h"

namespace bladepath {

// Builds a solid from its problem-file object; throws InputError naming
// `field` (or a key below it). Files the object names are relative to
// `base_dir` if it is not empty.
using SolidFactory = std::shared_ptr<const Solid> (*)(
    const nlohmann::json& j, const std::string& field,
    const std::string& base_dir);

// The point a problem file gives by surface coordinates (an object in place
// of [x, y, z]) on a solid of the type; throws InputError naming `field`.
using SurfacePointFn = Vec3 (*)(const Solid& solid,
                                const nlohmann::json& coordinates,
                                const std::string& field);

struct SolidType {
  SolidFactory make = nullptr;
  SurfacePointFn surface_point = nullptr;  // nullptr: no surface coordinates
};

// Adds `name`. Registering the same name again with the same functions does
// nothing; with others it throws std::logic_error (two libraries claim it).
void RegisterSolidType(const std::string& name, const SolidType& type);

// The registered type, or nullptr.
const SolidType* FindSolidType(const std::string& name);

// Every registered name, sorted.
std::vector<std::string> SolidTypeNames();

// The point given by surface coordinates on `solid`, through its type's
// SurfacePointFn; throws InputError naming `field` if the type has none.
Vec3 SolidSurfacePoint(const Solid& solid, const nlohmann::json& coordinates,
                       const std::string& field);

}  // namespace bladepath
