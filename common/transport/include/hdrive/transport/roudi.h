#pragma once
// Detecting the iceoryx daemon (RouDi) without the iceoryx runtime, which would wait 60 s and
// then abort the process when RouDi is absent.

#include <string>

namespace hdrive::transport {

/// True when a process is bound to RouDi's unix datagram socket `socket_path` (connect succeeds).
/// Never blocks: a missing file or a stale socket left by a dead RouDi both return false.
bool roudi_reachable(const std::string& socket_path) noexcept;

/// The message given when SHM is on and RouDi is absent (how to start it, how to turn SHM off).
std::string roudi_missing_message(const std::string& socket_path, const std::string& roudi_config);

}  // namespace hdrive::transport
