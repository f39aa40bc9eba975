// hdrive-telemetry: the decimated stream for remote viewers.
//   subscribes hdrive/measured_state, hdrive/supervisor_telemetry, hdrive/servo_telemetry
//   publishes  hdrive/telemetry (telemetry profile: best-effort) at services.telemetry.rate,
//              hdrive/logger_progress (how far it has taken: a lockstep sim waits for it too)
// A separate process, so a slow or misconfigured viewer never reaches the control loop's
// processes: it reads the fast path like the logger does and writes best-effort.
#include "hdrive/service/graph_wiring.h"
#include "hdrive/service/service_main.h"
#include "telemetry_service.h"

int main(int argc, char** argv) {
  return hdrive::service::run_service(
      "telemetry", "The telemetry service: one combined hdrive/telemetry sample per 1/rate s for remote viewers.",
      argc, argv, [](hdrive::service::ServiceContext& ctx) { return hdrive::services::run_telemetry(ctx); },
      hdrive::service::deepen_histories);
}
