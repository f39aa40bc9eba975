// hdrive-supervisor: the high-level IO-linearizing controller and the experiment state machine.
//   subscribes hdrive/measured_state (fast path), hdrive/operator_command
//   publishes  hdrive/servo_setpoint (fast path), hdrive/supervisor_telemetry, hdrive/command_ack
// Logic: common/nodes/supervisor_node.h. In lockstep it starts the configured experiment by
// itself before the first sample, so a run is deterministic.
#include "hdrive/service/service_main.h"
#include "supervisor_service.h"

int main(int argc, char** argv) {
  return hdrive::service::run_service(
      "supervisor",
      "The supervisor service: IO-linearizing control with the virtual internal model, and the\n"
      "experiment state machine (idle, hold, running, fault) driven by hdrive cmd.",
      argc, argv, [](hdrive::service::ServiceContext& ctx) { return hdrive::services::run_supervisor(ctx); });
}
