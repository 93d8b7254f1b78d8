// How a process's DDS participants move user data to peers on the same host.
//
//   udp : every sample goes through UDP sockets on loopback (the default).
//   shm : shared memory between processes of one host where the vendor allows:
//         Cyclone DDS over iceoryx (needs a running RouDi, launch/src/shm.hpp),
//         Fast DDS over its shared-memory transport. Discovery stays on UDP, and
//         so does traffic to other hosts and to a peer of the other vendor.
//
// The choice is process-wide: `--transport` (node::add_dds_flags) stores it in
// the environment variable KAIROS_TRANSPORT before any participant exists,
// because the vendor plugins (dlopened) each hold their own copy of this
// library and the environment is the one state they share with the executable.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace kairos::dds {

enum class Transport { Udp, Shm };

const char* to_string(Transport t);  // "udp" / "shm"
std::optional<Transport> parse_transport(std::string_view name);

// The environment variable that carries the choice to the backends.
constexpr const char* kTransportEnv = "KAIROS_TRANSPORT";

// KAIROS_TRANSPORT if set to a known name, else udp. Throws Error for an
// unknown name ("KAIROS_TRANSPORT 'x' is not a transport: use udp or shm").
Transport transport();
// Sets KAIROS_TRANSPORT for this process and the processes it starts.
void set_transport(Transport t);

// iceoryx 2.0 allows one RouDi per host: it holds an exclusive lock on
// kRoudiLock while it runs. True when some process holds it.
constexpr const char* kRoudiLock = "/tmp/iox-unique-roudi.lock";
bool roudi_running();

// The iceoryx service name of Cyclone's shared memory on a domain: runs on
// different domains that share the host's one RouDi never exchange samples.
std::string shm_service(int domain_id);

}  // namespace kairos::dds
