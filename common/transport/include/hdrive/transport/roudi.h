#pragma once
// Detecting the iceoryx daemon (RouDi) without the iceoryx runtime, which would wait 60 s and
// then abort the process when RouDi is absent.

#include <string>

namespace hdrive::transport {

/// True when a process is bound to RouDi's unix datagram socket `socket_path` (connect succeeds).
/// Never blocks: a missing file or a stale socket left by a dead RouDi both return false.
bool roudi_reachable(const std::string& socket_path) noexcept;

/// True when RouDi's socket is bound but its receive queue stays full for `wait_ms`: RouDi is
/// alive and not reading. iceoryx 2.0.3's RouDi ends up so when a client dies holding a publisher
/// port's lock (iceoryx#325); a new client would then wait 60 s and abort. A live RouDi drains
/// its queue (net.unix.max_dgram_qlen datagrams) in microseconds, so a short wait tells them apart.
bool roudi_stuck(const std::string& socket_path, int wait_ms = 1000) noexcept;

/// The message given when SHM is on and RouDi is absent (how to start it, how to turn SHM off).
std::string roudi_missing_message(const std::string& socket_path, const std::string& roudi_config);

/// The message given when RouDi is stuck (what happened, how to recover, how to turn SHM off).
std::string roudi_stuck_message(const std::string& socket_path, const std::string& roudi_config);

}  // namespace hdrive::transport
