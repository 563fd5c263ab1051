#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "problems/blade/blade_shape.h"
#include "problems/solid.h"

namespace bladepath {

// The blade between spans s0 < s1 (windIO's non-dimensional span, within
// [0, 1]): the lofted surface (face "loft") cut by the section planes at s0
// (face "root") and s1 (face "tip"). `parameters` is kept as the solid's
// problem-file object. Throws InputError naming `field`.
std::shared_ptr<const Solid> MakeBladeSolid(const BladeOuterShape& shape,
                                            double s0, double s1,
                                            const std::string& field,
                                            nlohmann::json parameters = {});

// A point given by surface coordinates {"s": .., "side": "suction" |
// "pressure", "x_c": ..}: the point of the section at span s on that side
// whose coordinate along the twisted chord line is x_c (0 leading edge,
// 1 trailing edge). Throws InputError naming `field` (e.g. "start.side") on
// bad coordinates or if the solid is not a blade.
Vec3 BladeSurfacePoint(const Solid& solid, const nlohmann::json& coordinates,
                       const std::string& field);

}  // namespace bladepath
