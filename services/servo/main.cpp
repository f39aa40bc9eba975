// hdrive-servo: the low-level loop of Figure 3.2 as a service.
//   subscribes hdrive/measured_state (fast path), hdrive/servo_setpoint (fast path)
//   publishes  hdrive/current_command (fast path), hdrive/servo_telemetry
// Runs the PI lead/lag loops for X, Y1, Y2 on every measured sample (common/nodes/servo_node.h):
// holds position without a valid set-point, commands zero and reports a fault without samples.
#include "hdrive/service/service_main.h"
#include "servo_service.h"

int main(int argc, char** argv) {
  return hdrive::service::run_service(
      "servo", "The servo service: PI lead/lag current loops for X, Y1 and Y2 on every measured sample.",
      argc, argv, [](hdrive::service::ServiceContext& ctx) { return hdrive::services::run_servo(ctx); });
}
