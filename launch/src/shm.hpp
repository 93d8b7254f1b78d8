// Shared memory on one host (--transport shm): the lifecycle of iceoryx's
// RouDi for Cyclone DDS and the cleanup of what killed processes leave in
// /dev/shm and /tmp, for both vendors.
//
// iceoryx 2.0 (Debian 12) runs one RouDi per host: its socket (/tmp/roudi), its
// lock (/tmp/iox-unique-roudi.lock) and its segments (/dev/shm/iceoryx_mgmt,
// /dev/shm/<user>) have fixed names. Concurrent runs therefore share one RouDi,
// each on its own iceoryx services (dds::shm_service: per domain). A run holds
// a shared lease (flock on kShmDir/lease) for as long as its processes may use
// shared memory; the first run starts RouDi, the last one stops it and removes
// the segments. A kill -9 of anything loses nothing: the kernel drops a dead
// run's lease, and the next start (or `kairos shm clean`, or the tests' end)
// removes the segments and sockets no live process holds and stops a RouDi
// kairos started that no run holds any more.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "kairos/dds/dds.hpp"
#include "kairos/dds/transport.hpp"

namespace kairos::launch::shm {

// kairos's files for the shared RouDi: lease, start lock, roudi.pid, roudi.toml, roudi.log.
constexpr const char* kShmDir = "/tmp/kairos-shm";

class Lease {
 public:
  // Holds the lease for `vendors`' shared memory; starts RouDi when a Cyclone
  // process needs it and none runs (after clean_stale). nullptr with `error`
  // set (one line) when it cannot: the caller falls back to udp.
  static std::unique_ptr<Lease> acquire(const std::vector<dds::Vendor>& vendors, std::string& error);
  // Releases; the last holder stops the RouDi kairos started and cleans up.
  ~Lease();
  Lease(const Lease&) = delete;
  Lease& operator=(const Lease&) = delete;

 private:
  Lease() = default;
  int lease_fd_ = -1;
};

// When no run holds the lease: stops a RouDi that kairos started, removes
// iceoryx's segments and sockets when no RouDi runs, and Fast DDS's segments
// no live process holds (`fastdds shm clean`). Returns the paths removed (and
// "iox-roudi <pid>" for a stopped RouDi). Does nothing while a run holds it.
std::vector<std::string> clean_stale();

// The transport of a run: `asked` (--transport; "" = `default_transport`).
// shm holds a Lease for the run. An unavailable shm falls back to udp with one
// line on stderr when it was the default, and is an error when asked for.
struct RunTransport {
  dds::Transport transport = dds::Transport::Udp;
  std::unique_ptr<Lease> lease;
  std::string error;  ///< non-empty: --transport shm asked and not available (exit 2)
};
RunTransport run_transport(const std::string& asked, dds::Transport default_transport,
                           const std::vector<dds::Vendor>& vendors);

// `kairos shm clean|status`.
int shm_main(int argc, char** argv);

}  // namespace kairos::launch::shm
