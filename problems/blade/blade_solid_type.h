#pragma once

// The windio_blade solid type of problem files: {"type": "windio_blade",
// "file": <windIO yaml, relative to the problem file>, "span": [s0, s1]}, and
// its surface coordinates {s, side, x_c} for start and goal.

namespace bladepath {

// Adds windio_blade to the solid-type registry (problems/solid_registry.h).
// Idempotent. Linking bladepath::blade as a whole archive (as
// bladepath::compare does) runs it at start-up; a program that links the
// library plainly calls it before reading problem files.
void RegisterBladeSolidTypes();

}  // namespace bladepath
