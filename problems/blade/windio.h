#pragma once

#include <string>

#include "problems/blade/blade_shape.h"

namespace bladepath {

// Reads the blade outer shape of a windIO turbine file, 1.x or 2.x (see
// docs/blades.md, "windIO input"). The version is taken from the top-level
// `windIO_version` when present, else from the structure (1.x has
// components.blade.outer_shape_bem, 2.x components.blade.outer_shape).
// Every fault, YAML syntax included, throws InputError whose message is one
// line starting with the yaml path of the field (syntax errors: file:line).
BladeOuterShape ReadWindioBlade(const std::string& path);

// The same from YAML text in memory; `source` names it in syntax errors.
BladeOuterShape ParseWindioBlade(const std::string& text,
                                 const std::string& source);

}  // namespace bladepath
