#include "problems/blade/windio_fields.h"

#include <cmath>

#include "problems/blade/windio_text.h"
#include "problems/json_fields.h"
#include "problems/types.h"

namespace bladepath::windio {

// Text from the file, quoted for a one-line message.
std::string Quote(const std::string& text) {
  return "'" + Printable(text.substr(0, 40)) +
         (text.size() > 40 ? "...'" : "'");
}

std::string Kind(const yaml::Node& n) {
  switch (n.kind()) {
    case yaml::Kind::kNull:
      return "null";
    case yaml::Kind::kScalar:
      return "the scalar " + Quote(std::string(n.Scalar()));
    case yaml::Kind::kSequence:
      return "a list";
    case yaml::Kind::kMap:
      return "a map";
    default:
      return "nothing";
  }
}

std::string Index(const std::string& field, size_t i) {
  return field + "[" + std::to_string(i) + "]";
}

void RequireMap(const yaml::Node& n, const std::string& field) {
  if (!n.IsMap()) {
    throw InputError(field.empty() ? "(top level)" : field,
                     "expected a map, got " + Kind(n));
  }
}

bool Has(const yaml::Node& map, const std::string& key) {
  return map.IsMap() && map[key].IsDefined();
}

yaml::Node Child(const yaml::Node& map, const std::string& key,
                 const std::string& field) {
  RequireMap(map, field);
  const yaml::Node child = map[key];
  if (!child.IsDefined()) throw InputError(Join(field, key), "missing key");
  return child;
}

void RequireList(const yaml::Node& n, const std::string& field,
                 const std::string& what) {
  if (!n.IsSequence()) {
    throw InputError(field, "expected a list of " + what + ", got " + Kind(n));
  }
}

double Number(const yaml::Node& n, const std::string& field) {
  double v = 0.0;
  if (!n.IsScalar()) {
    throw InputError(field, "expected a number, got " + Kind(n));
  }
  if (!DecodeNumber(n.Scalar(), v)) {
    throw InputError(
        field, "expected a number, got " + Quote(std::string(n.Scalar())));
  }
  if (!std::isfinite(v)) {
    throw InputError(field,
                     "must be finite, got " + Quote(std::string(n.Scalar())));
  }
  return v;
}

std::string String(const yaml::Node& n, const std::string& field) {
  if (!n.IsScalar()) {
    throw InputError(field, "expected a string, got " + Kind(n));
  }
  return std::string(n.Scalar());
}

std::vector<double> Numbers(const yaml::Node& n, const std::string& field,
                            size_t limit) {
  RequireList(n, field, "numbers");
  if (n.size() > limit) {
    throw InputError(field, std::to_string(n.size()) + " values, more than " +
                                std::to_string(limit));
  }
  std::vector<double> v(n.size());
  for (size_t i = 0; i < v.size(); ++i) {
    const yaml::Node item = n[i];
    // The field's name only for a message: an airfoil has 1e6 items.
    if (!item.IsScalar() || !DecodeNumber(item.Scalar(), v[i]) ||
        !std::isfinite(v[i])) {
      v[i] = Number(item, Index(field, i));
    }
  }
  return v;
}

}  // namespace bladepath::windio
