// The transport's writer id as the nodes' opaque SenderId (nodes/writer_lock.h).
#pragma once

#include <cstdint>

#include "hdrive/nodes/writer_lock.h"
#include "hdrive/transport/status.h"

namespace hdrive::service {

[[nodiscard]] inline nodes::SenderId sender_of(const transport::WriterId& id) noexcept {
  return {static_cast<std::uint64_t>(id.path), id.hi, id.lo};
}

}  // namespace hdrive::service
