#pragma once
#include "hdrive/service/service_main.h"

namespace hdrive::services {
/// The supervisor's loop (see main.cpp); returns the exit code.
int run_supervisor(service::ServiceContext& ctx);
}  // namespace hdrive::services
