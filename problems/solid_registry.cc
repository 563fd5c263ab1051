#include "problems/solid_registry.h"

#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "problems/json_fields.h"
#include "problems/solids.h"

namespace bladepath {
namespace {

struct Registry {
  std::mutex mutex;  // registration may run while another thread looks up
  std::map<std::string, SolidType> types;
};

// Built on first use, so that registrars running at static initialisation in
// other translation units find it; the quadric types are in from the start
// (this file references solids.cc, so no link drops them).
Registry& TheRegistry() {
  static Registry registry;
  static const bool seeded = [] {
    for (const auto& [name, type] : QuadricSolidTypes()) {
      registry.types.emplace(name, type);
    }
    return true;
  }();
  (void)seeded;
  return registry;
}

// "a, b or c".
std::string ListNames(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) s += i + 1 == names.size() ? " or " : ", ";
    s += names[i];
  }
  return s;
}

}  // namespace

void RegisterSolidType(const std::string& name, const SolidType& type) {
  if (name.empty() || type.make == nullptr) {
    throw std::logic_error(
        "RegisterSolidType: a solid type needs a name and "
        "a factory");
  }
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  const auto [it, added] = r.types.emplace(name, type);
  if (!added && (it->second.make != type.make ||
                 it->second.surface_point != type.surface_point)) {
    throw std::logic_error("solid type '" + name + "' registered twice");
  }
}

const SolidType* FindSolidType(const std::string& name) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  const auto it = r.types.find(name);
  // std::map nodes stay put, so the pointer outlives the lock.
  return it == r.types.end() ? nullptr : &it->second;
}

std::vector<std::string> SolidTypeNames() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& entry : r.types) names.push_back(entry.first);
  return names;
}

std::shared_ptr<const Solid> MakeSolid(const nlohmann::json& j,
                                       const std::string& field,
                                       const std::string& base_dir) {
  RequireObject(j, field);
  if (!j.contains("type")) throw InputError(Join(field, "type"), "missing key");
  const std::string type = GetString(j, "type", field);
  const SolidType* entry = FindSolidType(type);
  if (entry == nullptr) {
    throw InputError(Join(field, "type"),
                     "unknown solid type '" + type + "' (expected " +
                         ListNames(SolidTypeNames()) + ")");
  }
  return entry->make(j, field, base_dir);
}

Vec3 SolidSurfacePoint(const Solid& solid, const nlohmann::json& coordinates,
                       const std::string& field) {
  const SolidType* entry = FindSolidType(solid.type());
  if (entry == nullptr || entry->surface_point == nullptr) {
    std::vector<std::string> with;
    for (const std::string& name : SolidTypeNames()) {
      const SolidType* t = FindSolidType(name);
      if (t->surface_point != nullptr) with.push_back(name);
    }
    throw InputError(
        field, "surface coordinates need a solid of type " +
                   (with.empty() ? "(none registered)" : ListNames(with)) +
                   " (this one is " + solid.type() + ")");
  }
  return entry->surface_point(solid, coordinates, field);
}

}  // namespace bladepath
