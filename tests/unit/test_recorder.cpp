#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "kairos/core/quaternion.hpp"
#include "kairos/record/recorder.hpp"

using namespace kairos;

namespace {
constexpr double kPi = 3.14159265358979323846;
plan::VehiclePlan hold_plan(std::uint32_t id, const Eigen::Vector3d& p, double t_b) {
  plan::VehiclePlan vp;
  vp.vehicle_id = id;
  vp.contact_w = p;
  vp.phases.push_back({0.0, t_b, plan::hold_at(p)});
  return vp;
}
}  // namespace

TEST(Recorder, ArrivalErrorIsTakenAtTheStepOfTb) {
  record::RecorderOptions o;
  o.dt_s = 0.01;
  record::Recorder r({hold_plan(0, {0, 0, 1}, 0.5)}, o);
  std::vector<core::VehicleState> x(1);
  std::vector<core::Command> c(1);
  for (std::uint64_t k = 0; k <= 100; ++k) {
    x[0].p_w = {0.0, 0.0, 1.0 + (k == 50 ? 0.003 : 0.1)};  // 3 mm off exactly at t_b
    r.record(k, x, x, c);
  }
  const auto m = r.finish();
  EXPECT_NEAR(m.vehicles[0].arrival_error_m, 0.003, 1e-12);
  EXPECT_NEAR(m.vehicles[0].rms_error_after_tb_m, 0.1, 1e-12);
  EXPECT_NEAR(m.vehicles[0].initial_error_m, 0.1, 1e-12);
}

TEST(Recorder, CountsFullFlipsOfTheThrustAxisAndIgnoresWobble) {
  record::RecorderOptions o;
  o.dt_s = 0.001;
  record::Recorder r({hold_plan(0, {0, 0, 0}, 0.1), hold_plan(1, {5, 0, 0}, 0.1)}, o);
  std::vector<core::VehicleState> x(2);
  std::vector<core::Command> c(2);
  x[1].p_w = {5, 0, 0};
  const int steps = 10000;
  for (int k = 0; k <= steps; ++k) {
    const double angle = 2 * kPi * 3.5 * k / steps;  // 3.5 turns about x
    x[0].q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()));
    x[1].q_wb = core::quat_from_rpy(0.3 * std::sin(k * 0.01), 0.3 * std::cos(k * 0.013), 0.0);  // wobble
    r.record(static_cast<std::uint64_t>(k), x, x, c);
  }
  const auto m = r.finish();
  EXPECT_EQ(m.vehicles[0].full_flips, 3);
  EXPECT_EQ(m.vehicles[1].full_flips, 0);
  EXPECT_NEAR(m.vehicles[0].max_tilt_deg, 180.0, 0.1);
  EXPECT_NEAR(m.min_separation_m, 5.0, 1e-12);
}

TEST(Recorder, MeetsNamesTheFirstFailedCriterion) {
  record::RunMetrics m;
  m.vehicles.resize(2);
  m.vehicles[1].id = 1;
  m.vehicles[0].arrival_error_m = 0.001;
  m.vehicles[1].arrival_error_m = 0.009;
  m.min_separation_m = 1.0;
  record::SuccessCriteria c;
  c.arrival_error_max_m = 0.005;
  std::string why;
  EXPECT_FALSE(record::meets(m, c, &why));
  EXPECT_NE(why.find("vehicle 1: arrival error"), std::string::npos) << why;
  m.vehicles[1].arrival_error_m = 0.002;
  EXPECT_TRUE(record::meets(m, c, &why));
  m.vehicles[0].lost = true;
  m.vehicles[0].lost_reason = "agent process exited";
  EXPECT_FALSE(record::meets(m, c, &why));
  EXPECT_NE(why.find("lost (agent process exited)"), std::string::npos);
}

TEST(Recorder, CsvHasOneRowPerLoggedStepAndVehicle) {
  const std::string path = ::testing::TempDir() + "/kairos_rec.csv";
  {
    record::RecorderOptions o;
    o.csv_path = path;
    o.log_every = 10;
    record::Recorder r({hold_plan(0, {0, 0, 0}, 0.1), hold_plan(1, {1, 0, 0}, 0.1)}, o);
    std::vector<core::VehicleState> x(2);
    std::vector<core::Command> c(2);
    for (std::uint64_t k = 0; k < 100; ++k) r.record(k, x, x, c);
    r.finish();
  }
  std::ifstream f(path);
  std::string line;
  int lines = 0;
  while (std::getline(f, line)) ++lines;
  EXPECT_EQ(lines, 1 + 10 * 2);
  std::remove(path.c_str());
}
