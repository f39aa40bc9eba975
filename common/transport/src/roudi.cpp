// RouDi detection by connecting to its unix datagram socket (see roudi.h).

#include "hdrive/transport/roudi.h"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>

namespace hdrive::transport {

namespace {

/// A datagram socket connected to `socket_path`, or -1. connect() on a datagram socket only checks
/// that a socket is bound at the path: immediate.
int connect_to(const std::string& socket_path) noexcept {
  sockaddr_un addr{};
  if (socket_path.size() >= sizeof(addr.sun_path)) return -1;
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, socket_path.c_str(), socket_path.size() + 1);
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) return -1;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

}  // namespace

bool roudi_reachable(const std::string& socket_path) noexcept {
  const int fd = connect_to(socket_path);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

bool roudi_stuck(const std::string& socket_path, int wait_ms) noexcept {
  const int fd = connect_to(socket_path);
  if (fd < 0) return false;
  // A connected unix datagram socket polls writable only while the peer's receive queue has room.
  pollfd p{fd, POLLOUT, 0};
  const int n = ::poll(&p, 1, wait_ms);
  ::close(fd);
  return n == 0;
}

std::string roudi_missing_message(const std::string& socket_path, const std::string& roudi_config) {
  return "shared memory is on but the iceoryx daemon RouDi is not running (nothing listens on " + socket_path +
         "). Start it with `iox-roudi -c " + roudi_config +
         "`, or run without shared memory (--shm off, HDRIVE_SHM=off or transport.shm: off|auto).";
}

std::string roudi_stuck_message(const std::string& socket_path, const std::string& roudi_config) {
  return "shared memory is on but the iceoryx daemon RouDi is stuck (it does not read " + socket_path +
         "): iceoryx 2.0 RouDi hangs for good when a process dies while publishing. Stop the services, restart RouDi "
         "(kill it, remove /tmp/roudi /tmp/iox-unique-roudi.lock, `iox-roudi -c " + roudi_config +
         "`), then start the services again; or run without shared memory (--shm off, HDRIVE_SHM=off or transport.shm: off|auto).";
}

}  // namespace hdrive::transport
