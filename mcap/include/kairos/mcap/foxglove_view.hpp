// Foxglove-ready channels of a kairos run, beside the raw kairos topics:
//   /kairos/viz/tf            foxglove::FrameTransforms  world -> vehicle_<i>
//   /kairos/viz/scene         foxglove::SceneUpdate      per vehicle: body (cube in
//                             vehicle_<i>) and thrust axis (arrow along body +z, length
//                             proportional to the newest thrust); the balloon (sphere at
//                             the plan's contact point), the contact points (each plan's
//                             target_w) and their ring; each vehicle's path so far
//   /kairos/viz/vehicle/<i>   kairos::viz::VehiclePlot   distance to target, speed, thrust
// emitted at `rate_hz` of sim time, into a MessageSink (an MCAP file, or the
// live connection of kairos-foxglove). Fed with the samples the recording sees,
// so the in-process run and kairos-record produce the same channels. The
// leading slash lets Foxglove message paths name the topics unquoted
// (/kairos/viz/vehicle/0.thrust_n).
// Memory is bounded: a path keeps at most `path_points` points (when full,
// every other point is dropped and the spacing doubles).
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "kairos/dds/messages.hpp"
#include "kairos/mcap/foxglove.hpp"
#include "kairos/mcap/writer.hpp"

namespace kairos::mcap {

struct FoxgloveViewOptions {
  double rate_hz = 50.0;
  std::size_t path_points = 2000;
};

class FoxgloveView {
 public:
  explicit FoxgloveView(MessageSink& w, FoxgloveViewOptions o = {});

  void plan(const dds::msg::Plan& m);
  void state(const dds::msg::VehicleState& m);
  void command(const dds::msg::Command& m);
  // Writes one frame (log time log_ns) when the newest state's sim time has
  // reached the next 1/rate_hz tick; otherwise nothing.
  void tick(std::uint64_t log_ns);

 private:
  struct Vehicle {
    bool has_state = false;
    dds::msg::VehicleState s;
    double thrust_n = 0;
    bool has_target = false;
    foxglove::Vector3 target;
    std::vector<foxglove::Vector3> path;
    std::uint64_t path_every = 1;  // keep one frame in this many
    std::uint64_t frames = 0;
    ChannelId plot_channel = 0;
    std::uint32_t plot_seq = 0;
  };
  void emit(std::uint64_t log_ns, std::uint64_t pub_ns);

  MessageSink& w_;
  FoxgloveViewOptions o_;
  SchemaId s_tf_, s_scene_, s_plot_;
  ChannelId c_tf_, c_scene_;
  std::uint32_t seq_tf_ = 0, seq_scene_ = 0;
  std::map<std::uint32_t, Vehicle> v_;
  bool has_contact_ = false;
  foxglove::Vector3 contact_;
  double newest_t_s_ = 0;
  double next_tick_s_ = 0;
  std::vector<std::uint8_t> buf_;
  std::vector<foxglove::FrameTransform> tf_;
  std::vector<foxglove::SceneEntity> scene_;
};

}  // namespace kairos::mcap
