#include "kairos/dds/transport.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

#include "kairos/dds/dds.hpp"

namespace kairos::dds {

const char* to_string(Transport t) { return t == Transport::Shm ? "shm" : "udp"; }

std::optional<Transport> parse_transport(std::string_view name) {
  if (name == "udp") return Transport::Udp;
  if (name == "shm") return Transport::Shm;
  return std::nullopt;
}

Transport transport() {
  const char* v = std::getenv(kTransportEnv);
  if (v == nullptr || *v == '\0') return Transport::Udp;
  if (auto t = parse_transport(v)) return *t;
  throw Error(std::string(kTransportEnv) + " '" + v + "' is not a transport: use udp or shm");
}

void set_transport(Transport t) { ::setenv(kTransportEnv, to_string(t), 1); }

bool roudi_running() {
  const int fd = ::open(kRoudiLock, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  // A shared lock is refused while RouDi holds its exclusive one.
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);  // releases the probe's lock, if it got one
  return held;
}

std::string shm_service(int domain_id) { return "kairos_d" + std::to_string(domain_id); }

}  // namespace kairos::dds
