#pragma once
#include "hdrive/service/service_main.h"

namespace hdrive::services {
/// Exit code after a storage failure (disk full, I/O error): the file holds every row committed
/// before it, the extent of the loss is on stderr and, if it fitted, in _meta("storage_loss").
inline constexpr int kExitLogIncomplete = 3;
/// The logger's loop (see main.cpp); returns the exit code (0, or kExitLogIncomplete).
int run_logger(service::ServiceContext& ctx);
/// Set by `hdrive launch` for a logger it restarts (after RouDi died): HDRIVE_LOG_OUT replaces
/// services.logger.out (never overwritten), HDRIVE_LOG_NOTE goes into _meta("launch_note").
void apply_launcher_environment(service::DeploymentConfig& d);
}  // namespace hdrive::services
