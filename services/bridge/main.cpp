// hdrive-bridge: the rig (or its emulation) as a plant source, on the same topics as hdrive-sim.
//   publishes  hdrive/measured_state (source = hardware, while selected)
//   subscribes hdrive/current_command, hdrive/plant_selection, hdrive/operator_command (reset),
//              hdrive/parameter_update (target bridge: emulated fault inputs)
// Paced by the wall clock at graph.rate (= 1 / bridge.period); real time only. docs/bridge.md.
#include "bridge_service.h"
#include "hdrive/service/service_main.h"

int main(int argc, char** argv) {
  return hdrive::service::run_service(
      "bridge", "The hardware bridge service: the rig (comedi card) or its emulation as the plant source.",
      argc, argv, [](hdrive::service::ServiceContext& ctx) { return hdrive::services::run_bridge(ctx); });
}
