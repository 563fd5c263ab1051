#pragma once

#include "problems/certify/dual_bound.h"

namespace bladepath::certify {

// A bound in polar coordinates about the z axis for paths whose free
// waypoints all lie outside a circular cylinder x^2 + y^2 >= R^2. With
// r_i, phi_i, z_i the waypoints' cylindrical coordinates and
// delta_i in (-pi, pi] the angle of segment i,
//   |p_i - p_{i-1}|^2 = (r_i - r_{i-1})^2 + 2 r_i r_{i-1} (1 - cos delta_i)
//                       + (z_i - z_{i-1})^2,
// and the deltas sum to the goal's angle less the start's plus some
// multiple of 2 pi: which way round the path goes, and how often. So
// E >= min sum c_i (1 - cos delta_i) + (z_goal - z_start)^2 / n with
// c_i = 2 R_i R_{i-1} (R the cylinder's radius at free waypoints, the
// ends' own radii), bounded by its Lagrangian dual in the angle sum: one
// multiplier for the windings of either sign. The dual of the face rows
// has a duality gap where the path wraps about pi or more round the face;
// this bound has none on a cylinder: it meets the discrete optimum of a
// wrap of any angle, pi included.

// A circular cylinder about the z axis as stored: A = diag(-k, -k, 0) with
// k > 0, b = 0, c > 0 (inside, F > 0, is x^2 + y^2 < c / k).
bool IsCircularCylinder(const QuadricCoefficients& q);

// The index of the first face that IsCircularCylinder, or -1.
int CircularCylinderFace(const QuadricPath& qp);

// A lower bound on the energy of every path whose free waypoints satisfy
// x^2 + y^2 >= c / k of face `face` (IsCircularCylinder), sound in
// floating point; -inf where the face is not such a cylinder.
double PolarBound(const QuadricPath& qp, int face);

// The path the bound describes for windings of one sign (positive: the
// smallest angle >= 0 from start to goal; else the next one below 0): the
// free waypoints on the cylinder at even angles and heights. Not moved
// onto the solid; on a cylinder, it is the optimum of its way round.
Path PolarPath(const QuadricPath& qp, int face, bool positive);

// True if every path of assignment sigma with E <= energy has every free
// waypoint outside (on_surface: on) face `face`: each is assigned to it,
// or unassigned with its Cauchy-Schwarz ball missing every other face
// (ball.h). Then its paths have E >= min(energy, PolarBound).
bool PolarCovers(const QuadricPath& qp, const Assignment& sigma, int face,
                 double energy);

// What keeps PolarCovers false: -1 if nothing (it is true), -2 if some
// waypoint is assigned to another face, else the first unassigned waypoint
// whose ball reaches another face (branching it over the faces may help).
int UncoveredWaypoint(const QuadricPath& qp, const Assignment& sigma, int face,
                      double energy);

}  // namespace bladepath::certify
