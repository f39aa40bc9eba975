#pragma once
#include "hdrive/service/service_main.h"

namespace hdrive::services {
/// The logger's loop (see main.cpp); returns the exit code.
int run_logger(service::ServiceContext& ctx);
/// The logger's reader histories (applied before its participant is created).
void deepen_histories(service::DeploymentConfig& d);
}  // namespace hdrive::services
