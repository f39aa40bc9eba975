// hdrive-logger: records every topic of the graph into one SQLite file (docs/log-format.md),
// in the same schema as `hdrive simulate`, plus the configuration, parameters, version and
// events. Sequence gaps of the per-cycle topics are counted and recorded (_gaps); rows go through
// lock-free rings to a background writer committing in batches; SIGINT/SIGTERM leave a complete file.
// On a full disk or an I/O error it keeps taking every topic (no publisher waits for it), counts
// the rows it loses, reports a fault and an error event, and exits 3 (docs/log-format.md).
//   subscribes every hdrive/* topic
#include "hdrive/service/graph_wiring.h"
#include "hdrive/service/service_main.h"
#include "logger_service.h"

int main(int argc, char** argv) {
  return hdrive::service::run_service(
      "logger", "The logger service: records every topic of the graph into one SQLite run log.", argc, argv,
      [](hdrive::service::ServiceContext& ctx) { return hdrive::services::run_logger(ctx); },
      [](hdrive::service::DeploymentConfig& d) {
        hdrive::service::deepen_histories(d);
        hdrive::services::apply_launcher_environment(d);
      });
}
