// kairos-foxglove: the live DDS topics of one domain on a Foxglove WebSocket
// server (foxglove_server.hpp), so Foxglove connects to a running swarm.
//
// Channels are the ones a recording has (mcap/kairos_recording.hpp and
// mcap/foxglove_view.hpp): one per kairos topic (its DDS name, encoding
// "cdr", schemaEncoding "omgidl", schema name kairos::msg::<Type>, the whole
// kairos IDL as schema), advertised when its first sample arrives; and the
// Foxglove 3-D and Plot channels (/kairos/viz/...) derived from the samples.
// Message time = CLOCK_REALTIME at reception [ns].
//
// Passive, like kairos-record: it writes nothing on DDS and reads each topic
// with its own QoS (keep-last: a live view shows the newest sample, and a
// slow viewer must not hold a backlog). Vehicle ids below --vehicles are
// subscribed at start; higher ids as soon as a Swarm sample or a Plan shows
// them.
//
// Threads: the middleware's (on_data: take the samples into the inbox), the
// main one (run(): every kBatchPeriod, the inbox's samples to CDR and to the
// server; the stop flag and --duration-s) and the server's I/O thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "foxglove_server.hpp"
#include "kairos/dds/dds.hpp"

namespace kairos::bridge {

struct BridgeOptions {
  dds::Vendor vendor = dds::Vendor::Cyclone;
  int domain = 0;
  dds::Security security;     ///< disabled unless --secure
  ServerOptions server;
  std::uint32_t vehicles = 16;  ///< vehicle ids 0..vehicles-1 subscribed at start
  double duration_s = 0.0;      ///< stop after this long (0: until SIGINT/SIGTERM)
  double viz_rate_hz = 50.0;    ///< Foxglove 3-D/Plot channels per sim second; 0: none
  std::string ready_file;       ///< written with the port once listening and subscribed ("" = none)
};

/// Serves until `stop` (SIGINT/SIGTERM) or --duration-s. Returns 0 (duration
/// reached) or 130 (stopped by a signal). Throws ListenError when the port
/// cannot be listened on, dds::Error when DDS fails to start.
int run(const BridgeOptions& o, const std::atomic<bool>& stop);

}  // namespace kairos::bridge
