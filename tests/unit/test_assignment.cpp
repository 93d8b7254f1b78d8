#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "kairos/plan/assignment.hpp"

using namespace kairos::plan;

namespace {
double total(const std::vector<Eigen::Vector3d>& s, const std::vector<Eigen::Vector3d>& g,
             const std::vector<std::size_t>& a) {
  double c = 0;
  for (std::size_t i = 0; i < s.size(); ++i) c += (s[i] - g[a[i]]).squaredNorm();
  return c;
}
}  // namespace

TEST(Assignment, HungarianMatchesBruteForceOnRandomSevenByFiveThousandPermutations) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-3, 3);
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t n = 7;
    std::vector<Eigen::Vector3d> s(n), g(n);
    for (auto& v : s) v = {U(rng), U(rng), U(rng)};
    for (auto& v : g) v = {U(rng), U(rng), U(rng)};
    const auto a = assign_min_sum_squared(s, g);
    std::vector<std::size_t> p(n);
    std::iota(p.begin(), p.end(), 0);
    double best = 1e300;
    do best = std::min(best, total(s, g, p));
    while (std::next_permutation(p.begin(), p.end()));
    EXPECT_NEAR(total(s, g, a), best, 1e-9);
    std::vector<std::size_t> sorted = a;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(sorted[i], i) << "not a permutation";
  }
}

TEST(Assignment, CrossingPairIsUncrossed) {
  // Two vehicles whose naive assignment would swap sides.
  const std::vector<Eigen::Vector3d> s{{0, 0, 0}, {4, 0, 0}};
  const std::vector<Eigen::Vector3d> g{{3.5, 1, 0}, {0.5, 1, 0}};
  const auto a = assign_min_sum_squared(s, g);
  EXPECT_EQ(a[0], 1u);
  EXPECT_EQ(a[1], 0u);
}

TEST(Assignment, SynchronizedSeparationIsTheClosedFormMinimum) {
  // Head-on along x, offset 1 m in y: closest at s = 0.5, distance 1 m.
  const std::vector<Eigen::Vector3d> s{{0, 0, 0}, {4, 1, 0}};
  const std::vector<Eigen::Vector3d> g{{4, 0, 0}, {0, 1, 0}};
  EXPECT_NEAR(synchronized_min_separation(s, g, {0, 1}), 1.0, 1e-12);
}

TEST(Assignment, OptimalAssignmentKeepsCaptSeparationBound) {
  // CAPT Thm. 2: with starts and goals at least D apart, the min-sum-squared
  // assignment's synchronised paths stay >= D / sqrt(2) apart.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-4, 4);
  const double D = 0.6;
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<Eigen::Vector3d> s, g;
    auto place = [&](std::vector<Eigen::Vector3d>& v) {
      while (v.size() < 12) {
        const Eigen::Vector3d p(U(rng), U(rng), 0.5 * U(rng));
        if (std::all_of(v.begin(), v.end(), [&](const Eigen::Vector3d& q) { return (p - q).norm() >= D; })) v.push_back(p);
      }
    };
    place(s);
    place(g);
    const auto a = assign_min_sum_squared(s, g);
    EXPECT_GE(synchronized_min_separation(s, g, a), D / std::sqrt(2.0) - 1e-12);
  }
}
