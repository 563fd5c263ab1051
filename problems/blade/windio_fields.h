#pragma once

// Typed reads of a windIO file's YAML nodes. Each names the field it reads
// in its message (an InputError, one printable line), so that every error
// of the reader (windio.cc) says where in the file it lies.

#include <cstddef>
#include <string>
#include <vector>

#include "problems/blade/yaml_tree.h"

namespace bladepath::windio {

// Text from the file, quoted for a one-line message (at most 40 bytes).
std::string Quote(const std::string& text);
// What a node is, for a message: "a list", "the scalar '...'", ...
std::string Kind(const yaml::Node& n);
// field[i].
std::string Index(const std::string& field, size_t i);

void RequireMap(const yaml::Node& n, const std::string& field);
void RequireList(const yaml::Node& n, const std::string& field,
                 const std::string& what);
// `map` is a map holding `key`.
bool Has(const yaml::Node& map, const std::string& key);
// map[key], which must exist.
yaml::Node Child(const yaml::Node& map, const std::string& key,
                 const std::string& field);
// A finite number, a string, and a list of at most `limit` finite numbers.
double Number(const yaml::Node& n, const std::string& field);
std::string String(const yaml::Node& n, const std::string& field);
std::vector<double> Numbers(const yaml::Node& n, const std::string& field,
                            size_t limit);

}  // namespace bladepath::windio
