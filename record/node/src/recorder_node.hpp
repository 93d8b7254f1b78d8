// kairos-record: records every kairos topic of one DDS domain into an MCAP
// file, passively (it writes nothing on DDS), needing no knowledge of the run.
//
// Topics: kairos/plan, kairos/swarm, kairos/status and, for every vehicle id
// below the subscribed count, kairos/vehicle/<id>/state and .../command (the
// names and types of dds/topics.hpp). Vehicle topics are subscribed before
// the run starts (--vehicles, default 16), because the state and command
// topics are volatile: a reader created after the sim's first write misses
// it. Ids at or above that count are subscribed as soon as a Swarm sample
// (n_total) or a Plan (n_vehicles) shows them, with a warning that their
// first samples may be missing.
//
// QoS: the topic's own profile, except that state and command are read
// keep-all (reliable, volatile, as their writers): a reader that holds only
// the newest sample would lose one whenever two arrive before the recorder
// takes them. Their writers keep dds::kRepairDepth samples, so what the
// recorder's socket drops while it is starved of CPU is repaired, and the
// sim waits (bounded) for every state to be acknowledged before it exits.
//
// Timestamps: log time = CLOCK_REALTIME at reception [ns since the epoch];
// publish time = the sample's own sim time where it has one (VehicleState
// and SwarmState t_s; Command: step * dt, dt learned from the states), else
// the log time (Plan, AgentStatus).
//
// Beside the raw topics it writes the Foxglove channels of
// mcap/foxglove_view.hpp (transforms, scene, per-vehicle plot values) from
// the samples it records, as the in-process run does.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "kairos/dds/dds.hpp"
#include "kairos/mcap/writer.hpp"

namespace kairos::record_node {

struct RecorderOptions {
  dds::Vendor vendor = dds::Vendor::Cyclone;
  int domain = 0;
  std::string out = "run.mcap";
  mcap::Compression compression = mcap::Compression::kZstd;
  std::uint32_t vehicles = 16;   ///< vehicle ids 0..vehicles-1 subscribed at start
  double duration_s = 0.0;       ///< stop after this long (0: no limit)
  double idle_timeout_s = 10.0;  ///< stop when no sample arrived for this long (after the first)
  double start_timeout_s = 60.0; ///< give up when no sample arrives within this
  std::string ready_file;        ///< created once every reader exists ("" = none)
  double viz_rate_hz = 50.0;     ///< Foxglove channels (mcap/foxglove_view.hpp) per sim second; 0: none
};

/// Records until SIGINT/SIGTERM (`stop`), --duration-s or the idle timeout,
/// then closes the file (complete and indexed in every case). Returns an
/// exit code of node/common exit_codes.hpp: 0 stopped by duration or idle
/// timeout, 130 stopped by a signal, 2 middleware/OS failure or no sample
/// within the start timeout. Throws mcap::McapError when `out` cannot be
/// created, dds::Error when DDS fails to start.
int run(const RecorderOptions& o, const std::atomic<bool>& stop);

}  // namespace kairos::record_node
