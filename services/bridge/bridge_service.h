#pragma once

#include "hdrive/service/service_main.h"

namespace hdrive::services {

/// The bridge loop (docs/bridge.md "Service"); returns the process exit code.
int run_bridge(service::ServiceContext& ctx);

}  // namespace hdrive::services
