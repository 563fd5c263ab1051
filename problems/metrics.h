#pragma once

#include <nlohmann/json.hpp>

#include "problems/problem.h"

namespace bladepath {

// The shared judge of every solver, computed from waypoints alone.
struct Metrics {
  double energy = 0.0;           // sum |P_{i+1} - P_i|^2 (the seed's E_l)
  double length = 0.0;           // sum |P_{i+1} - P_i|
  double max_penetration = 0.0;  // largest depth inside the solid
  double max_surface_gap = 0.0;  // largest distance from the boundary
};

double PathEnergy(const Eigen::Ref<const Path>& path);
double PathLength(const Eigen::Ref<const Path>& path);
// max_i |a_i - b_i| over the waypoints of two paths of the same size.
double LargestWaypointDistance(const Eigen::Ref<const Path>& a,
                               const Eigen::Ref<const Path>& b);
Metrics ComputeMetrics(const Solid& solid, const Eigen::Ref<const Path>& path);

// E* = n (4 R^2 sin^2(|dtheta| / 2n) + (dz / n)^2), n = N - 1: the discrete
// optimum between two points on a cylinder of radius R (|dtheta| <= pi).
double CylinderOptimalEnergy(double radius, double dtheta, double dz,
                             int n_waypoints);

// The closed-form optimum of a problem where there is one: feasibility
// `outside` on a cylinder with start and goal on its side. Returns false
// otherwise.
bool ClosedFormOptimalEnergy(const Problem& problem, double* energy);

}  // namespace bladepath
