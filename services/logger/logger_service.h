#pragma once
#include "hdrive/service/service_main.h"

namespace hdrive::services {
/// The logger's loop (see main.cpp); returns the exit code.
int run_logger(service::ServiceContext& ctx);
}  // namespace hdrive::services
