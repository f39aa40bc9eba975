#pragma once
#include "hdrive/service/service_main.h"

namespace hdrive::services {
/// Exit code after a storage failure (disk full, I/O error): the file holds every row committed
/// before it, the extent of the loss is on stderr and, if it fitted, in _meta("storage_loss").
inline constexpr int kExitLogIncomplete = 3;
/// The logger's loop (see main.cpp); returns the exit code (0, or kExitLogIncomplete).
int run_logger(service::ServiceContext& ctx);
}  // namespace hdrive::services
