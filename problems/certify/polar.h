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

// The first unassigned waypoint whose Cauchy-Schwarz ball at `energy`
// (ball.h) reaches a face other than `face`, or -1: where it may lie off
// the cylinder (inside its radius, beyond a cap), so branching it over the
// faces may help the bound of polar_cases.h.
int UncoveredWaypoint(const QuadricPath& qp, const Assignment& sigma, int face,
                      double energy);

// The parts of PolarBound, for polar_cases.h.
// Steps of the angular part: count[g] steps of coefficient c[g] each.
struct AngularSteps {
  std::vector<double> c;
  std::vector<double> count;
};

// A lower bound, sound in floating point, on min sum c_i (1 - cos delta_i)
// over steps' angles delta_i in (-pi, pi] whose sum is the turn from start
// to goal about the z axis plus any multiple of 2 pi.
double AngularBound(const QuadricPath& qp, const AngularSteps& steps);

// (z_goal - z_start)^2 / n, rounded down: the least sum of dz_i^2.
double AxialBound(const QuadricPath& qp);

// Lower bounds on the distances from the z axis of the start, the goal and
// the cylinder `face` (IsCircularCylinder).
struct PolarRadii {
  double start = 0.0;
  double goal = 0.0;
  double cylinder = 0.0;
};
PolarRadii RadiiBelow(const QuadricPath& qp, int face);

// The goal's angle about the z axis less the start's, in [0, 2 pi).
double TurnToGoal(const QuadricPath& qp);

}  // namespace bladepath::certify
