#pragma once

// A solid inscribed in a thin elliptic cone whose lower bound is tighter
// than the cone's own (docs/certify/inscribed.md): paths outside
// the cone, or on its surface, are outside the inscribed solid, so its
// certified optimum bounds the cone's from below.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "problems/certify/inscribed_check.h"
#include "problems/problem.h"

namespace bladepath::certify {

// From an elliptic cone's stored faces (side, bottom, top; semi-axis a > b,
// thin along y): in the section at w = apex - z = 1, two circular arcs
// through (0, +-b') hugging the flat sides, cut off at |v| = b' sin(delta)
// by four chords to the vertices (+-a', 0) (delta = 0: the lens of the two
// arcs), where a', b' are the semi-axes of {alpha u^2 + beta v^2 <= T}
// shrunk by a relative 5e-7. With arcs >= 2 instead (delta unused): that
// many secant arcs per side (SecantArcs in inscribed_cone.cc), no chords.
// Every coefficient is rounded inwards to few
// bits so that the cone form's expansion is exact; then CheckInscribed.
// False, with the reason, where the cone is not of that kind or the check
// fails.
// Whether BuildInscribedCone can apply to these faces (an elliptic cone
// thin along y with its apex above the top); false with the reason.
bool InscribedConeApplies(const std::vector<QuadricCoefficients>& cone,
                          std::string* reason);

bool BuildInscribedCone(const std::vector<QuadricCoefficients>& cone,
                        double delta, int arcs, InscribedSolid* out,
                        std::string* reason);

// Secant arcs as BuildInscribedCone's `arcs`, with every span that holds a
// waypoint of `near` lying near the cone (or just beside one) split into
// `pieces` even spans of eccentric angle: finer where a path runs.
bool BuildRefinedArcs(const std::vector<QuadricCoefficients>& cone, int arcs,
                      const Path& near, int pieces, InscribedSolid* out,
                      std::string* reason);
// The number of faces BuildRefinedArcs would build (caps included), without
// building or checking them; -1 where it would not apply.
int RefinedArcFaces(const std::vector<QuadricCoefficients>& cone, int arcs,
                    const Path& near, int pieces);

// The problem on the inscribed solid: the real start, goal and waypoint
// count, feasibility outside (on_surface paths of the cone are outside the
// inscribed solid too). The cone's bounding box stands for the solid's (it
// contains it); the ends need not lie on the inscribed solid.
Problem InscribedProblem(const Problem& real, const InscribedSolid& s);

// {"apex_z", "level", "faces": [{name, A, b, c}]}, doubles exact through
// JSON; FromJson throws std::runtime_error naming the fault.
nlohmann::json InscribedToJson(const InscribedSolid& s);
InscribedSolid InscribedFromJson(const nlohmann::json& j);

}  // namespace bladepath::certify
