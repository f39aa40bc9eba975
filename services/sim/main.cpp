// hdrive-sim: the simulator as a service, playing the rig.
//   publishes  hdrive/measured_state (fast path), hdrive/plant_truth
//   subscribes hdrive/current_command
// Owns the sample clock. realtime: paced by the wall clock at graph.rate; lockstep: advances only
// when the command answering the current sample has arrived, and ends after the experiment.
#include "hdrive/service/service_main.h"
#include "sim_service.h"

int main(int argc, char** argv) {
  return hdrive::service::run_service(
      "sim", "The simulator service: runs a plant model from the library and plays the role of the rig.",
      argc, argv, [](hdrive::service::ServiceContext& ctx) { return hdrive::services::run_sim(ctx); });
}
