#pragma once
#include "hdrive/service/service_main.h"

namespace hdrive::services {
/// The simulator's loop (see main.cpp); returns the exit code.
int run_sim(service::ServiceContext& ctx);
}  // namespace hdrive::services
