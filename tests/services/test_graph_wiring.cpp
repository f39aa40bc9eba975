// Who must be matched with whom before a lockstep run starts, and how far the sim may run ahead
// of the logger (common/service graph_wiring.h).
#include <gtest/gtest.h>

#include "hdrive/service/graph_wiring.h"

namespace hdrive::service {
namespace {

DeploymentConfig graph(std::vector<std::string> services) {
  DeploymentConfig d;
  d.services = std::move(services);
  return d;
}

TEST(GraphWiring, ReadersNeedOneWriterWhenTheProducerIsListed) {
  const auto d = graph({"sim", "servo", "supervisor", "logger"});
  EXPECT_EQ(expected_matches(d, "hdrive/measured_state", false), 1);
  EXPECT_EQ(expected_matches(d, "hdrive/servo_setpoint", false), 1);
  EXPECT_EQ(expected_matches(d, "hdrive/telemetry", false), 0);  // no telemetry service listed
  EXPECT_EQ(expected_matches(graph({"sim", "servo", "logger"}), "hdrive/servo_setpoint", false), 0);
  EXPECT_EQ(expected_matches(graph({"bridge", "servo"}), "hdrive/measured_state", false), 1);
}

TEST(GraphWiring, WritersNeedEveryListedReader) {
  const auto full = graph({"sim", "servo", "supervisor", "logger", "telemetry"});
  EXPECT_EQ(expected_matches(full, "hdrive/measured_state", true), 4);
  EXPECT_EQ(expected_matches(full, "hdrive/current_command", true), 2);  // sim, logger
  EXPECT_EQ(expected_matches(full, "hdrive/servo_telemetry", true), 2);  // logger, telemetry
  EXPECT_EQ(expected_matches(full, "hdrive/logger_progress", true), 1);  // sim
  EXPECT_EQ(expected_matches(graph({"sim", "servo"}), "hdrive/measured_state", true), 1);
}

TEST(GraphWiring, TopicsOutsideTheLoopWaitForNothing) {
  const auto full = graph({"sim", "servo", "supervisor", "logger", "telemetry"});
  for (const char* t : {"hdrive/status", "hdrive/event", "hdrive/operator_command", "hdrive/command_ack",
                        "hdrive/plant_selection", "hdrive/parameter_update"}) {
    EXPECT_EQ(expected_matches(full, t, true), 0) << t;
    EXPECT_EQ(expected_matches(full, t, false), 0) << t;
  }
}

TEST(GraphWiring, LockstepPeersAreTheListedReadersOfTheLoop) {
  EXPECT_EQ(lockstep_peers(graph({"sim", "servo", "supervisor", "logger", "telemetry"})),
            (std::vector<std::string>{"servo", "supervisor", "logger", "telemetry"}));
  EXPECT_EQ(lockstep_peers(graph({"sim", "servo"})), (std::vector<std::string>{"servo"}));
}

TEST(GraphWiring, LoggerWindowStaysInsideTheWritersHistory) {
  DeploymentConfig d;
  EXPECT_EQ(lockstep_log_window(d), 6u);  // default fast_path_depth 8
  d.transport.qos.fast_path_depth = 64;
  EXPECT_EQ(lockstep_log_window(d), 62u);
  d.transport.qos.fast_path_depth = 1;
  EXPECT_EQ(lockstep_log_window(d), 1u);
}

TEST(GraphWiring, ReadersOfTheWholeFastPathGetDeepHistories) {
  DeploymentConfig d;
  d.transport.shm = transport::ShmMode::on;
  deepen_histories(d);
  EXPECT_EQ(d.transport.qos.fast_path_depth, 200);  // an iceoryx subscriber holds at most 256 chunks
  d.transport.shm = transport::ShmMode::off;
  deepen_histories(d);
  EXPECT_EQ(d.transport.qos.fast_path_depth, 1024);
}

}  // namespace
}  // namespace hdrive::service
