#include "kairos/plan/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace kairos::plan {

std::vector<std::size_t> solve_assignment(const Eigen::MatrixXd& cost) {
  const auto n = static_cast<std::size_t>(cost.rows());
  if (cost.rows() != cost.cols()) throw std::invalid_argument("assignment: cost matrix must be square");
  // An infinite or NaN cost leaves no finite minimum and the augmenting search below would never end.
  if (!cost.allFinite())
    throw std::invalid_argument("assignment: a start-to-slot distance is not finite (coordinates or radii too large)");
  const double inf = std::numeric_limits<double>::infinity();
  // 1-based potentials formulation; p[j] = row assigned to column j.
  std::vector<double> u(n + 1, 0.0), v(n + 1, 0.0), minv(n + 1);
  std::vector<std::size_t> p(n + 1, 0), way(n + 1, 0);
  std::vector<char> used(n + 1);
  for (std::size_t i = 1; i <= n; ++i) {
    p[0] = i;
    std::size_t j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const std::size_t i0 = p[j0];
      double delta = inf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double cur = cost(static_cast<Eigen::Index>(i0 - 1), static_cast<Eigen::Index>(j - 1)) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= n; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<std::size_t> row_to_col(n);
  for (std::size_t j = 1; j <= n; ++j) row_to_col[p[j] - 1] = j - 1;
  return row_to_col;
}

std::vector<std::size_t> assign_min_sum_squared(const std::vector<Eigen::Vector3d>& starts,
                                                const std::vector<Eigen::Vector3d>& goals) {
  if (starts.size() != goals.size()) throw std::invalid_argument("assignment: as many goals as vehicles needed");
  const auto n = static_cast<Eigen::Index>(starts.size());
  Eigen::MatrixXd c(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      c(i, j) = (starts[static_cast<std::size_t>(i)] - goals[static_cast<std::size_t>(j)]).squaredNorm();
  return solve_assignment(c);
}

double synchronized_min_separation(const std::vector<Eigen::Vector3d>& starts,
                                   const std::vector<Eigen::Vector3d>& goals,
                                   const std::vector<std::size_t>& assignment) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < starts.size(); ++i) {
    for (std::size_t k = i + 1; k < starts.size(); ++k) {
      // d(s) = a (1 - s) + b s, a = start difference, b = goal difference.
      const Eigen::Vector3d a = starts[i] - starts[k];
      const Eigen::Vector3d b = goals[assignment[i]] - goals[assignment[k]];
      const Eigen::Vector3d w = b - a;
      const double ww = w.squaredNorm();
      double s = ww > 0.0 ? std::clamp(-a.dot(w) / ww, 0.0, 1.0) : 0.0;
      best = std::min(best, (a + s * w).norm());
    }
  }
  return best;
}

}  // namespace kairos::plan
