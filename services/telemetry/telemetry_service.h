#pragma once
#include "hdrive/service/service_main.h"

namespace hdrive::services {
/// The telemetry service's loop (see main.cpp); returns the exit code.
int run_telemetry(service::ServiceContext& ctx);
}  // namespace hdrive::services
