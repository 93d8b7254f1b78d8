// metrics.json as written by write_metrics_json: every field, under its
// contract name, with its value (each input distinct, so a field written from
// the wrong source fails), the derived figures (realtime_factor,
// arrival_ratio), null for unmeasured figures, and the atomic write.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "kairos/record/metrics_json.hpp"

using namespace kairos;

namespace {
std::string temp_path(const std::string& name) { return ::testing::TempDir() + "/kairos_metrics_" + name + ".json"; }

nlohmann::json write_and_read(const record::RunInfo& info, const record::RunMetrics& m, const std::string& name) {
  const std::string path = temp_path(name);
  record::write_metrics_json(path, info, m);
  std::ifstream f(path);
  nlohmann::json j = nlohmann::json::parse(f);
  std::remove(path.c_str());
  return j;
}

record::RunInfo info_sample() {
  record::RunInfo i;
  i.scenario = "catch";
  i.seed = 77;
  i.agents = 2;
  i.mode = "lockstep";
  i.dds = "cyclone";
  i.wall_s = 4.0;
  i.safety_distance_m = 0.3;
  i.ring_radius_m = 0.25;
  i.planned_min_separation_m = 0.41;
  i.t_b_s = 5.0;
  i.success = false;
  i.failure = "vehicle 1: diverged";
  i.exit_reason = record::ExitReason::kCompleted;
  return i;
}

record::VehicleMetrics vehicle_sample(std::uint32_t id) {
  record::VehicleMetrics v;
  const double o = 0.001 * id;  // every vehicle's figures differ
  v.id = id;
  v.initial_error_m = 2.5 + o;
  v.arrival_error_m = 0.005 + o;
  v.arrival_attitude_error_deg = 1.25 + o;
  v.rms_error_after_tb_m = 0.0004 + o;
  v.max_error_after_tb_m = 0.0021 + o;
  v.thrust_min_n = 0.125 + o;
  v.thrust_max_n = 9.5 + o;
  v.max_tilt_deg = 12.5 + o;
  v.full_flips = 4 + static_cast<int>(id);
  v.takeoff_drop_m = 0.031 + o;
  v.diverged = id == 1;
  v.late_commands = 11 + id;
  v.missing_commands = 22 + id;
  v.rejected_commands = 33 + id;
  v.foreign_commands = 44 + id;
  v.states_published = 12001 + id;
  v.lost = id == 1;
  v.lost_reason = id == 1 ? "agent process exited" : "";
  v.lost_at_s = id == 1 ? 6.5 : -1.0;
  v.joined_at_s = id == 1 ? 1.25 : -1.0;
  v.late = id == 1;
  v.meeting_t_s = 5.0 + 0.25 * id;
  return v;
}

record::RunMetrics metrics_sample() {
  record::RunMetrics m;
  m.vehicles = {vehicle_sample(0), vehicle_sample(1)};
  m.min_separation_m = 0.42;
  m.min_separation_t_s = 5.125;
  m.sim_s = 12.0;
  m.steps = 12001;
  return m;
}

// The contract: every key written, run level and per vehicle. A new field
// goes here with its test below; a renamed or dropped one fails.
const std::set<std::string> kRunKeys = {
    "scenario", "seed", "agents", "mode", "dds", "sim_s", "steps", "wall_s", "realtime_factor", "t_b_s",
    "min_separation_m", "min_separation_t_s", "safety_distance_m", "ring_radius_m", "planned_min_separation_m",
    "plan_revisions", "success", "failure", "exit_reason", "vehicles"};
const std::set<std::string> kVehicleKeys = {
    "id", "initial_error_m", "arrival_error_m", "arrival_ratio", "arrival_attitude_error_deg",
    "rms_error_after_tb_m", "max_error_after_tb_m", "thrust_min_n", "thrust_max_n", "max_tilt_deg", "full_flips",
    "takeoff_drop_m", "diverged", "late_commands", "missing_commands", "rejected_commands", "foreign_commands", "lost", "lost_reason",
    "lost_at_s", "plan_revisions", "replan_latency_max_s", "removed", "states_published", "joined_at_s", "late",
    "meeting_t_s"};

std::set<std::string> keys(const nlohmann::json& o) {
  std::set<std::string> k;
  for (auto it = o.begin(); it != o.end(); ++it) k.insert(it.key());
  return k;
}
}  // namespace

TEST(MetricsJson, WritesExactlyTheContractsKeys) {
  const auto j = write_and_read(info_sample(), metrics_sample(), "keys");
  EXPECT_EQ(keys(j), kRunKeys);
  ASSERT_EQ(j["vehicles"].size(), 2u);
  for (const auto& v : j["vehicles"]) EXPECT_EQ(keys(v), kVehicleKeys);
}

TEST(MetricsJson, RunFieldsCarryTheirSourceValues) {
  const auto j = write_and_read(info_sample(), metrics_sample(), "run");
  EXPECT_EQ(j["scenario"], "catch");
  EXPECT_EQ(j["seed"], 77);
  EXPECT_EQ(j["agents"], 2);
  EXPECT_EQ(j["mode"], "lockstep");
  EXPECT_EQ(j["dds"], "cyclone");
  EXPECT_EQ(j["sim_s"].get<double>(), 12.0);
  EXPECT_EQ(j["steps"], 12001);
  EXPECT_EQ(j["wall_s"].get<double>(), 4.0);
  EXPECT_EQ(j["realtime_factor"].get<double>(), 3.0);  // sim_s / wall_s
  EXPECT_EQ(j["t_b_s"].get<double>(), 5.0);
  EXPECT_EQ(j["min_separation_m"].get<double>(), 0.42);
  EXPECT_EQ(j["min_separation_t_s"].get<double>(), 5.125);
  EXPECT_EQ(j["safety_distance_m"].get<double>(), 0.3);
  EXPECT_EQ(j["ring_radius_m"].get<double>(), 0.25);
  EXPECT_EQ(j["planned_min_separation_m"].get<double>(), 0.41);
  EXPECT_EQ(j["success"], false);
  EXPECT_EQ(j["failure"], "vehicle 1: diverged");
  EXPECT_EQ(j["exit_reason"], "completed");

  record::RunInfo ok = info_sample();
  ok.success = true;
  ok.failure.clear();
  ok.exit_reason = record::ExitReason::kInterrupted;
  const auto k = write_and_read(ok, metrics_sample(), "run-ok");
  EXPECT_EQ(k["success"], true);
  EXPECT_EQ(k["failure"], "");
  EXPECT_EQ(k["exit_reason"], "interrupted");
}

TEST(MetricsJson, VehicleFieldsCarryTheirSourceValuesInOrder) {
  const auto j = write_and_read(info_sample(), metrics_sample(), "vehicles");
  ASSERT_EQ(j["vehicles"].size(), 2u);
  for (std::uint32_t id = 0; id < 2; ++id) {
    const auto& v = j["vehicles"][id];
    const record::VehicleMetrics e = vehicle_sample(id);
    EXPECT_EQ(v["id"], id);
    EXPECT_EQ(v["initial_error_m"].get<double>(), e.initial_error_m);
    EXPECT_EQ(v["arrival_error_m"].get<double>(), e.arrival_error_m);
    EXPECT_EQ(v["arrival_ratio"].get<double>(), e.arrival_error_m / e.initial_error_m);
    EXPECT_EQ(v["arrival_attitude_error_deg"].get<double>(), e.arrival_attitude_error_deg);
    EXPECT_EQ(v["rms_error_after_tb_m"].get<double>(), e.rms_error_after_tb_m);
    EXPECT_EQ(v["max_error_after_tb_m"].get<double>(), e.max_error_after_tb_m);
    EXPECT_EQ(v["thrust_min_n"].get<double>(), e.thrust_min_n);
    EXPECT_EQ(v["thrust_max_n"].get<double>(), e.thrust_max_n);
    EXPECT_EQ(v["max_tilt_deg"].get<double>(), e.max_tilt_deg);
    EXPECT_EQ(v["full_flips"], e.full_flips);
    EXPECT_EQ(v["takeoff_drop_m"].get<double>(), e.takeoff_drop_m);
    EXPECT_EQ(v["diverged"], e.diverged);
    EXPECT_EQ(v["late_commands"], e.late_commands);
    EXPECT_EQ(v["missing_commands"], e.missing_commands);
    EXPECT_EQ(v["rejected_commands"], e.rejected_commands);
    EXPECT_EQ(v["foreign_commands"], e.foreign_commands);
    EXPECT_EQ(v["states_published"], e.states_published);
    EXPECT_EQ(v["lost"], e.lost);
    EXPECT_EQ(v["lost_reason"], e.lost_reason);
  }
  EXPECT_TRUE(j["vehicles"][0]["lost_at_s"].is_null());  // not lost: no time
  EXPECT_EQ(j["vehicles"][1]["lost_at_s"].get<double>(), 6.5);
}

TEST(MetricsJson, AJoinersTimeLateFlagAndMeetingAreWrittenAndTheTeamsJoinTimeIsNull) {
  const auto j = write_and_read(info_sample(), metrics_sample(), "join");
  EXPECT_TRUE(j["vehicles"][0]["joined_at_s"].is_null());  // in the team from the start
  EXPECT_EQ(j["vehicles"][1]["joined_at_s"].get<double>(), 1.25);
  EXPECT_EQ(j["vehicles"][0]["late"], false);
  EXPECT_EQ(j["vehicles"][1]["late"], true);
  EXPECT_EQ(j["vehicles"][0]["meeting_t_s"].get<double>(), 5.0);
  EXPECT_EQ(j["vehicles"][1]["meeting_t_s"].get<double>(), 5.25);
}

TEST(MetricsJson, UnmeasuredFiguresAreNullAndDerivedOnesGuardTheirDivisor) {
  // What a run that ended at once leaves: no t_b reached, no step recorded,
  // one vehicle (no separation), no wall time, e0 = 0.
  record::RunInfo info = info_sample();
  info.wall_s = 0.0;
  info.planned_min_separation_m = record::kUnlimited;
  record::RunMetrics m;
  m.vehicles.resize(1);
  const auto j = write_and_read(info, m, "null");
  EXPECT_TRUE(j["min_separation_m"].is_null());
  EXPECT_TRUE(j["planned_min_separation_m"].is_null());
  EXPECT_EQ(j["realtime_factor"].get<double>(), 0.0);
  const auto& v = j["vehicles"][0];
  EXPECT_TRUE(v["arrival_error_m"].is_null());
  EXPECT_TRUE(v["arrival_ratio"].is_null());  // e0 = 0
  EXPECT_TRUE(v["arrival_attitude_error_deg"].is_null());
  EXPECT_TRUE(v["thrust_min_n"].is_null());
  EXPECT_TRUE(v["thrust_max_n"].is_null());
  EXPECT_EQ(v["initial_error_m"].get<double>(), 0.0);
  EXPECT_EQ(v["full_flips"], 0);
  EXPECT_EQ(v["diverged"], false);

  // e0 > 0 but t_b never reached: the ratio is unmeasured too, not infinite.
  m.vehicles[0].initial_error_m = 2.0;
  const auto k = write_and_read(info, m, "null-ratio");
  EXPECT_TRUE(k["vehicles"][0]["arrival_ratio"].is_null());
  // An empty run (interrupted before the start) has an empty vehicle list.
  const auto e = write_and_read(info, record::RunMetrics{}, "empty");
  EXPECT_TRUE(e["vehicles"].is_array());
  EXPECT_TRUE(e["vehicles"].empty());
}

TEST(MetricsJson, ReplacesAnOldFileAtomicallyAndNamesAnUnwritablePath) {
  const std::string path = temp_path("atomic");
  {
    std::ofstream f(path);
    f << "old content that is not JSON";
  }
  record::write_metrics_json(path, info_sample(), metrics_sample());
  {
    std::ifstream f(path);
    const nlohmann::json j = nlohmann::json::parse(f);
    EXPECT_EQ(j["seed"], 77);
  }
  std::FILE* tmp = std::fopen((path + ".tmp").c_str(), "r");
  EXPECT_EQ(tmp, nullptr) << "the temporary file is left behind";
  if (tmp) std::fclose(tmp);
  std::remove(path.c_str());

  const std::string bad = ::testing::TempDir() + "/kairos_no_such_dir/metrics.json";
  try {
    record::write_metrics_json(bad, info_sample(), metrics_sample());
    ADD_FAILURE() << "no error for an unwritable path";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

// The distributed sim's transport figures: absent in process, the lockstep
// set for a lockstep run, and the real-time set (run and per vehicle) only
// for a real-time run; each from its own source value.
TEST(MetricsJson, TransportFiguresAppearOnlyForTheirModeWithTheirValues) {
  const std::set<std::string> lockstep_keys = {"time_to_start_s", "command_rtt_p50_us", "command_rtt_p99_us",
                                               "command_rtt_max_us"};
  const std::set<std::string> realtime_keys = {"rate", "realtime_overruns", "realtime_slip_s",
                                               "command_age_p50_steps", "command_age_p99_steps",
                                               "command_age_max_steps", "command_age_histogram"};
  const std::set<std::string> vehicle_age_keys = {"command_age_p50_steps", "command_age_p99_steps",
                                                  "command_age_max_steps"};
  record::RunMetrics m = metrics_sample();
  record::TransportMetrics t;
  t.time_to_start_s = 1.5;
  t.command_rtt_p50_us = 41.0;
  t.command_rtt_p99_us = 97.0;
  t.command_rtt_max_us = 812.0;
  m.transport = t;
  const auto lock = write_and_read(info_sample(), m, "transport-lockstep");
  std::set<std::string> want = kRunKeys;
  want.insert(lockstep_keys.begin(), lockstep_keys.end());
  EXPECT_EQ(keys(lock), want);
  for (const auto& v : lock["vehicles"]) EXPECT_EQ(keys(v), kVehicleKeys);
  EXPECT_EQ(lock["time_to_start_s"].get<double>(), 1.5);
  EXPECT_EQ(lock["command_rtt_p50_us"].get<double>(), 41.0);
  EXPECT_EQ(lock["command_rtt_p99_us"].get<double>(), 97.0);
  EXPECT_EQ(lock["command_rtt_max_us"].get<double>(), 812.0);

  record::TransportMetrics::Realtime r;
  r.rate = 0.5;
  r.overruns = 7;
  r.slip_s = 0.25;
  r.age = {1.0, 3.0, 9.0};
  r.vehicle_age = {{0.0, 2.0, 4.0}, {1.0, 5.0, 8.0}};
  r.age_histogram = {{0, 900}, {1, 80}, {63, 2}};
  m.transport->realtime = r;
  const auto rt = write_and_read(info_sample(), m, "transport-realtime");
  want.insert(realtime_keys.begin(), realtime_keys.end());
  EXPECT_EQ(keys(rt), want);
  std::set<std::string> vwant = kVehicleKeys;
  vwant.insert(vehicle_age_keys.begin(), vehicle_age_keys.end());
  for (const auto& v : rt["vehicles"]) EXPECT_EQ(keys(v), vwant);
  EXPECT_EQ(rt["rate"].get<double>(), 0.5);
  EXPECT_EQ(rt["realtime_overruns"], 7);
  EXPECT_EQ(rt["realtime_slip_s"].get<double>(), 0.25);
  EXPECT_EQ(rt["command_age_p50_steps"].get<double>(), 1.0);
  EXPECT_EQ(rt["command_age_p99_steps"].get<double>(), 3.0);
  EXPECT_EQ(rt["command_age_max_steps"].get<double>(), 9.0);
  EXPECT_EQ(rt["vehicles"][0]["command_age_p99_steps"].get<double>(), 2.0);
  EXPECT_EQ(rt["vehicles"][1]["command_age_max_steps"].get<double>(), 8.0);
  EXPECT_EQ(rt["command_age_histogram"], (nlohmann::json{{"0", 900}, {"1", 80}, {"63", 2}}));
}

// A running catch (issue #16): its figures, and the true-contact ones only
// when a moving target was tracked.
TEST(MetricsJson, RunningCatchFiguresAppearWithTheirValues) {
  record::RunMetrics m = metrics_sample();
  m.plan_revisions = 24;
  m.vehicles[0].plan_revisions = 24;
  m.vehicles[0].replan_latency_max_s = 0.004;
  m.vehicles[1].removed = true;
  const auto still = write_and_read(info_sample(), m, "replan-still");
  EXPECT_EQ(keys(still["vehicles"][0]), kVehicleKeys);
  EXPECT_EQ(still["plan_revisions"], 24);
  EXPECT_EQ(still["vehicles"][0]["plan_revisions"], 24);
  EXPECT_EQ(still["vehicles"][0]["replan_latency_max_s"].get<double>(), 0.004);
  EXPECT_EQ(still["vehicles"][1]["removed"], true);
  EXPECT_EQ(still["vehicles"][0]["removed"], false);
  m.target_moving = true;
  m.target_estimate_error_m = 5.3e-4;
  m.vehicles[0].arrival_error_true_m = 1.6e-3;
  const auto moving = write_and_read(info_sample(), m, "replan-moving");
  EXPECT_EQ(moving["target_estimate_error_m"].get<double>(), 5.3e-4);
  EXPECT_EQ(moving["vehicles"][0]["arrival_error_true_m"].get<double>(), 1.6e-3);
  EXPECT_TRUE(moving["vehicles"][1]["arrival_error_true_m"].is_null());  // never reached t_b: unlimited
}
