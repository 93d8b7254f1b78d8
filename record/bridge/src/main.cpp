// kairos-foxglove: a Foxglove WebSocket server bridging the live kairos DDS
// topics of one domain (see bridge.hpp); in Foxglove: Open connection ->
// Foxglove WebSocket -> ws://<host>:8765.
//
//   kairos-foxglove --domain D [--dds V] [--secure DIR] [--port 8765] [--address 127.0.0.1]
//                   [--vehicles 16] [--viz-rate-hz 50] [--duration-s S] [--ready-file F]
//
// Exit codes: 0 stopped by --duration-s, 2 middleware/OS failure (the port
// in use, DDS not starting), 3 usage (bad flag, bad --secure files), 130
// stopped by SIGINT/SIGTERM.
#include <cstdio>

#include "bridge.hpp"
#include "kairos/node/common.hpp"
#include "kairos/security/security.hpp"

int main(int argc, char** argv) {
  using namespace kairos;
  node::mark_process_start();
  CLI::App app{"kairos-foxglove: the live kairos topics of a DDS domain for Foxglove (WebSocket, foxglove.websocket.v1)",
               "kairos-foxglove"};
  node::DdsFlags dds_flags;
  bridge::BridgeOptions o;
  node::add_dds_flags(app, dds_flags);
  app.add_option("--port", o.server.port, "TCP port to listen on (default 8765; 0: any free port)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--address", o.server.address,
                 "address to listen on (default 127.0.0.1, this host only; 0.0.0.0: every interface)");
  app.add_option("--vehicles", o.vehicles, "vehicle ids 0..N-1 subscribed at start (default 16); higher ids are added "
                 "when the swarm shows them")->check(CLI::Range(1, 100000));
  app.add_option("--viz-rate-hz", o.viz_rate_hz, "Foxglove 3-D/Plot channels per simulated second (default 50; 0: none)")
      ->check(CLI::Range(0.0, 100000.0));
  app.add_option("--duration-s", o.duration_s, "stop after this many seconds (default: until SIGINT/SIGTERM)")
      ->check(node::finite_positive());
  app.add_option("--ready-file", o.ready_file, "write the port listened on into this file once serving (for launchers)");
  if (const int rc = node::parse_cli(app, argc, argv); rc >= 0) return rc;
  const auto& stop = node::install_stop_handlers();
  try {
    o.vendor = dds::resolve_vendor(dds_flags.dds);
    dds::validate_domain_id(dds_flags.domain);
    o.domain = dds_flags.domain;
    o.security = node::security_for(dds_flags, security::monitor_identity());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos-foxglove: %s\n", e.what());
    return node::kExitUsage;
  }
  try {
    return bridge::run(o, stop);
  } catch (const bridge::BadAddress& e) {
    std::fprintf(stderr, "kairos-foxglove: %s\n", e.what());
    return node::kExitUsage;
  } catch (const bridge::ListenError& e) {
    std::fprintf(stderr, "kairos-foxglove: %s\n", e.what());
    return node::kExitMiddleware;
  } catch (const dds::Error& e) {
    std::fprintf(stderr, "kairos-foxglove: middleware error: %s\n", e.what());
    return node::kExitMiddleware;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos-foxglove: error: %s\n", e.what());
    return node::kExitMiddleware;
  }
}
