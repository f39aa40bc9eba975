// RouDi detection by connecting to its unix datagram socket (see roudi.h).

#include "hdrive/transport/roudi.h"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>

namespace hdrive::transport {

bool roudi_reachable(const std::string& socket_path) noexcept {
  sockaddr_un addr{};
  if (socket_path.size() >= sizeof(addr.sun_path)) return false;
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, socket_path.c_str(), socket_path.size() + 1);
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) return false;
  // connect() on a datagram socket only checks that a socket is bound at the path: immediate.
  const bool ok = ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0;
  ::close(fd);
  return ok;
}

std::string roudi_missing_message(const std::string& socket_path, const std::string& roudi_config) {
  return "shared memory is on but the iceoryx daemon RouDi is not running (nothing listens on " + socket_path +
         "). Start it with `iox-roudi -c " + roudi_config +
         "`, or run without shared memory (--shm off, HDRIVE_SHM=off or transport.shm: off|auto).";
}

}  // namespace hdrive::transport
