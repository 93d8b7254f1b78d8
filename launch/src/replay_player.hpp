// `kairos replay`: republishes the kairos samples of an MCAP recording onto a
// DDS domain with their recorded timing, so a planner or a monitor can be run
// again on a recorded flight.
//
// Which samples: the channels of kairos topics (dds/topics.hpp: kairos/plan,
// kairos/swarm, kairos/status, kairos/vehicle/<id>/state and .../command)
// whose schema is the topic's type and whose encoding is cdr; each is decoded
// (mcap/kairos_cdr_read.hpp) and written on its topic with the topic's own
// QoS. Every other channel (the Foxglove /kairos/viz/... ones) is skipped.
//
// Timing: messages go out in file order (kairos writes log time ascending);
// the wall time between two is their log-time difference divided by `rate`,
// with a backward step taken as 0 and a gap longer than max_gap_s (after
// scaling) shortened to it.
//
// The file is read twice: a first pass checks all of it (structure, CRCs,
// every payload decodes), so a damaged file is refused before anything is
// published; the second pass publishes.
#pragma once

#include <atomic>
#include <cstddef>
#include <string>

#include "kairos/dds/dds.hpp"

namespace kairos::launch {

struct ReplayOptions {
  std::string file;
  int domain = 0;
  dds::Vendor vendor = dds::Vendor::Cyclone;
  double rate = 1.0;          ///< recorded seconds per wall second
  double max_gap_s = 10.0;    ///< longest pause between two messages, after scaling [s]
  std::string secure_dir;     ///< DDS Security directory ("" = plain DDS)
  std::string identity;       ///< with secure_dir: publish as this identity, only the topics it may publish
  int wait_readers = 0;       ///< before the first sample, wait until every writer has this many readers
  double match_timeout_s = 30.0;  ///< ... for at most this long (then exit 2)
  /// No sample lost to a slow reliable reader: State and Command written
  /// keep-all (QosProfile::Stream), a Plan or Status sample written only once
  /// the previous one of its writer is acknowledged, and a best-effort Swarm
  /// sample only once every reliable sample before it is acknowledged (the
  /// readers have then drained their receive buffers, so it finds room:
  /// nobody resends a best-effort sample).
  bool lossless = false;
  double ack_timeout_s = 10.0;    ///< bound on each acknowledgement wait (lossless: exit 2 when exceeded)
};

/// Replays; returns an exit code (0 done, 2 middleware failure, a reader not
/// matched or not acknowledging in time, 3 unreadable or malformed file or
/// bad security files, 130 interrupted by `stop`). Prints one-line
/// diagnostics to stderr.
int replay(const ReplayOptions& o, const std::atomic<bool>& stop);

/// `kairos replay FILE ...` (argv[0] is "replay"): parses the options and
/// replays; returns the exit code (3 for a bad command line).
int replay_main(int argc, char** argv);

}  // namespace kairos::launch
