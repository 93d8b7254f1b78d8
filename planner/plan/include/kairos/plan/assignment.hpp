// Optimal assignment of vehicles to goals (CAPT-style, Turpin, Michael & Kumar,
// "CAPT: Concurrent assignment and planning of trajectories for multiple
// robots", IJRR 2014): minimise the sum of squared start-goal distances. With
// every vehicle moving along its straight start-goal line on one shared time
// scale (which is what the position TBG does to the error: xi_e(t) =
// xi_e(t0) h(t) with the same scalar h for everyone), the paths of such an
// assignment do not cross, and the minimum distance between two vehicles is
// bounded below by the start and goal separations (CAPT Thm. 2).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace kairos::plan {

/// Hungarian algorithm (Kuhn-Munkres with potentials, O(n^3)) on a square
/// cost matrix. Returns goal index per row. Deterministic: ties are broken by
/// the lowest index. Throws std::invalid_argument for a non-square matrix or
/// a non-finite cost.
std::vector<std::size_t> solve_assignment(const Eigen::MatrixXd& cost);

/// The assignment of starts to goals minimising the sum of squared distances.
std::vector<std::size_t> assign_min_sum_squared(const std::vector<Eigen::Vector3d>& starts,
                                                const std::vector<Eigen::Vector3d>& goals);

/// Minimum distance between any two vehicles when each moves from its start to
/// its assigned goal along a straight line with one shared progress parameter
/// s in [0, 1] (closed form per pair).
double synchronized_min_separation(const std::vector<Eigen::Vector3d>& starts,
                                   const std::vector<Eigen::Vector3d>& goals,
                                   const std::vector<std::size_t>& assignment);

}  // namespace kairos::plan
