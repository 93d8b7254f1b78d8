// kairos-record: records every kairos topic of a DDS domain into an MCAP file
// (see recorder_node.hpp).
//
//   kairos-record --domain D [--dds V] [--out FILE.mcap] [--compression none|lz4|zstd]
//                 [--duration-s S] [--idle-timeout-s 10] [--start-timeout-s 60] [--vehicles 16]
//                 [--viz-rate-hz 50]
//
// Exit codes: 0 stopped by --duration-s or the idle timeout, 2 middleware/OS
// failure or nothing received within --start-timeout-s, 3 usage (bad flag,
// unwritable --out), 130 stopped by SIGINT/SIGTERM. The file is complete and
// indexed in each of these cases.
#include <cstdio>

#include "kairos/node/common.hpp"
#include "recorder_node.hpp"

int main(int argc, char** argv) {
  using namespace kairos;
  node::mark_process_start();
  CLI::App app{"kairos-record: every kairos topic of a DDS domain into an MCAP file (opens in Foxglove)", "kairos-record"};
  node::DdsFlags dds_flags;
  record_node::RecorderOptions o;
  std::string compression = "zstd";
  node::add_dds_flags(app, dds_flags);
  app.add_option("--out", o.out, "MCAP file to write (default run.mcap)");
  app.add_option("--compression", compression, "chunk compression: none, lz4 or zstd (default zstd)")
      ->check(CLI::IsMember({"none", "lz4", "zstd"}));
  app.add_option("--duration-s", o.duration_s, "stop after this many seconds (default: no limit)")->check(node::finite_positive());
  app.add_option("--idle-timeout-s", o.idle_timeout_s, "stop when no sample arrived for this long (default 10)")
      ->check(node::finite_positive());
  app.add_option("--start-timeout-s", o.start_timeout_s, "give up when no sample arrives within this (default 60)")
      ->check(node::finite_positive());
  app.add_option("--vehicles", o.vehicles, "vehicle ids 0..N-1 subscribed before the run starts (default 16); higher ids "
                 "are added when the swarm shows them")->check(CLI::Range(1, 100000));
  app.add_option("--viz-rate-hz", o.viz_rate_hz, "Foxglove 3-D/Plot channels per simulated second (default 50; 0: none)")
      ->check(CLI::Range(0.0, 100000.0));
  app.add_option("--ready-file", o.ready_file, "create this file once every reader exists (for launchers)");
  if (const int rc = node::parse_cli(app, argc, argv); rc >= 0) return rc;
  const auto& stop = node::install_stop_handlers();
  try {
    o.vendor = dds::resolve_vendor(dds_flags.dds);
    dds::validate_domain_id(dds_flags.domain);
    o.domain = dds_flags.domain;
    o.compression = mcap::parse_compression(compression);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos-record: %s\n", e.what());
    return node::kExitUsage;
  }
  try {
    return record_node::run(o, stop);
  } catch (const mcap::McapError& e) {
    std::fprintf(stderr, "kairos-record: %s (choose another --out)\n", e.what());
    return node::kExitUsage;
  } catch (const dds::Error& e) {
    std::fprintf(stderr, "kairos-record: middleware error: %s\n", e.what());
    return node::kExitMiddleware;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos-record: error: %s\n", e.what());
    return node::kExitMiddleware;
  }
}
