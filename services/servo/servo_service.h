#pragma once
#include "hdrive/service/service_main.h"

namespace hdrive::services {
/// The servo's loop (see main.cpp); returns the exit code.
int run_servo(service::ServiceContext& ctx);
}  // namespace hdrive::services
