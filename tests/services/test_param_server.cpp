// The parameter protocol's service side (service::ParamServer) over the in-memory transport: the
// test plays both the client (requests, answers, changes) and the loop (at_boundary), so the
// protocol rules that only the loop can decide are checked exactly: a set taken at the boundary
// before the sample it names, too_late past it, busy when a scheduled change replaced the values
// it was validated against, and the answers and change messages of each.
#include <gtest/gtest.h>

#include <chrono>
#include <optional>
#include <string>

#include "hdrive/nodes/servo_node.h"
#include "hdrive/service/param_server.h"
#include "service_loop_harness.h"

namespace hdrive {
namespace {

using namespace std::chrono_literals;
using service::Wire;

struct Rig {
  service::DeploymentConfig d = [] {
    service::DeploymentConfig c;
    c.transport.vendor = transport::Vendor::memory;
    c.transport.domain = 79;
    return c;
  }();
  transport::Participant participant{d.transport};
  nodes::ServoNodeConfig config = [] {
    nodes::ServoNodeConfig c;
    c.loop = default_servo_loop3_config(Rigid3Params{}, 5e-4);
    return c;
  }();
  nodes::ServoNode node{config};
  service::ParamServer<nodes::ServoTuning> server{
      participant, tuning::servo_table(), node.params(),
      [this](const tuning::ParamValues& in_force, std::span<const tuning::NamedValue> request, bool running,
             nodes::ServoTuning& out) {
        tuning::Context c = nodes::servo_context(config, 5.0);
        c.running = running;
        return nodes::prepare_servo_tuning(config, in_force, request, c, out);
      },
      service::schedule_horizon(2000.0)};
  transport::Participant client_side{d.transport};
  transport::Writer<Wire<signals::ParameterRequest>> requests{client_side};
  transport::Reader<Wire<signals::ParameterAnswer>> answers{client_side};
  transport::Reader<Wire<signals::ParameterChange>> changes{client_side};
  std::uint64_t next_id = 1;

  Rig() {
    EXPECT_TRUE(requests.wait_for_match(1, 10s));
    EXPECT_TRUE(answers.wait_for_match(1, 10s));
    EXPECT_TRUE(changes.wait_for_match(1, 10s));
  }
  signals::ParameterRequest set(const std::string& names, double v0, double v1 = 0.0, std::uint64_t at_sample = 0) {
    signals::ParameterRequest r;
    r.request_id = next_id++;
    r.client_id = 7;
    r.client.assign("test client");
    r.service.assign("servo");
    r.op = signals::ParameterOp::set;
    r.names.assign(names);
    r.value0 = v0;
    r.value1 = v1;
    r.at_sample = at_sample;
    test::send(requests, r);
    return r;
  }
  signals::ParameterRequest get(const std::string& names, std::uint64_t request_id) {
    signals::ParameterRequest r;
    r.request_id = request_id;
    r.service.assign("servo");
    r.op = signals::ParameterOp::get;
    r.names.assign(names);
    test::send(requests, r);
    return r;
  }
  /// Plays the loop at the boundary before `seq` until an answer arrives.
  std::optional<signals::ParameterAnswer> boundary_until_answer(std::uint64_t seq) {
    for (int i = 0; i < 2000; ++i) {  // bounds a hang: 2000 x 5 ms
      server.at_boundary(seq, 0.5, node.params(), [&](const nodes::ServoTuning& t, std::uint64_t s, double time) {
        return node.apply(t, s, time);
      });
      if (auto a = test::next<signals::ParameterAnswer>(answers, 5ms)) return a;
    }
    return std::nullopt;
  }
};

TEST(ParamServer, SetIsValidatedThenAppliedAtTheBoundaryAndLogged) {
  Rig rig;
  const auto req = rig.set("crossover_hz,current_limit", 35.0, 4.0);
  // First answers: validated, not yet in force (the loop has not reached a boundary).
  for (std::uint32_t i = 0; i < 2; ++i) {
    const auto a = test::next<signals::ParameterAnswer>(rig.answers);
    ASSERT_TRUE(a);
    EXPECT_TRUE(a->accepted);
    EXPECT_FALSE(a->in_force);
    EXPECT_EQ(a->request_id, req.request_id);
  }
  EXPECT_EQ(rig.node.params()[tuning::servo_param::crossover_hz], 30.0) << "applied before a boundary";
  const auto first = rig.boundary_until_answer(40);
  ASSERT_TRUE(first);
  EXPECT_TRUE(first->in_force);
  EXPECT_EQ(first->sample, 40u);
  EXPECT_EQ(std::string(first->name.view()), "crossover_hz");
  EXPECT_EQ(first->value, 35.0);
  const auto second = test::next<signals::ParameterAnswer>(rig.answers);
  ASSERT_TRUE(second);
  EXPECT_EQ(std::string(second->name.view()), "current_limit");
  EXPECT_EQ(second->value, 4.0);
  EXPECT_EQ(rig.node.params()[tuning::servo_param::current_limit], 4.0);
  for (const char* name : {"crossover_hz", "current_limit"}) {
    const auto c = test::next<signals::ParameterChange>(rig.changes);
    ASSERT_TRUE(c);
    EXPECT_EQ(std::string(c->name.view()), name);
    EXPECT_EQ(c->sample, 40u);
    EXPECT_EQ(std::string(c->who.view()), "test client");
  }
}

TEST(ParamServer, AtSampleWaitsForItsSampleAndIsTooLateAfterIt) {
  Rig rig;
  (void)rig.set("current_limit", 3.0, 0.0, 100);
  ASSERT_TRUE(test::next<signals::ParameterAnswer>(rig.answers));  // validated
  for (std::uint64_t seq = 90; seq < 100; ++seq) {
    rig.server.at_boundary(seq, 0.0, rig.node.params(), [&](const nodes::ServoTuning& t, std::uint64_t s, double time) {
      return rig.node.apply(t, s, time);
    });
  }
  EXPECT_EQ(rig.node.params()[tuning::servo_param::current_limit], 5.0) << "applied before sample 100";
  const auto a = rig.boundary_until_answer(100);
  ASSERT_TRUE(a);
  EXPECT_TRUE(a->accepted);
  EXPECT_EQ(a->sample, 100u);
  EXPECT_EQ(rig.node.params()[tuning::servo_param::current_limit], 3.0);

  (void)rig.set("current_limit", 2.0, 0.0, 150);
  ASSERT_TRUE(test::next<signals::ParameterAnswer>(rig.answers));  // validated
  const auto late = rig.boundary_until_answer(151);
  ASSERT_TRUE(late);
  EXPECT_FALSE(late->accepted);
  EXPECT_EQ(std::string(late->rule.view()), "too_late");
  EXPECT_EQ(late->value, 3.0) << "the answer carries the value still in force";
  EXPECT_EQ(rig.node.params()[tuning::servo_param::current_limit], 3.0);
}

TEST(ParamServer, BusyWhenAScheduledChangeReplacedTheValuesItWasValidatedAgainst) {
  Rig rig;
  (void)rig.set("crossover_hz", 35.0);
  ASSERT_TRUE(test::next<signals::ParameterAnswer>(rig.answers));  // validated against 30 Hz, 5 A
  // A scheduled change lands first (graph.set_at), at the boundary before sample 10.
  nodes::ServoTuning scheduled;
  const std::vector<tuning::NamedValue> items{{"current_limit", 4.5}};
  ASSERT_TRUE(nodes::prepare_servo_tuning(rig.config, rig.node.params(), items, nodes::servo_context(rig.config, 5.0),
                                          scheduled)
                  .ok());
  rig.server.scheduled(rig.node.apply(scheduled, 10, 0.005));
  const tuning::ParamValues before = rig.node.params();
  const auto a = rig.boundary_until_answer(10);
  ASSERT_TRUE(a);
  EXPECT_FALSE(a->accepted);
  EXPECT_EQ(std::string(a->rule.view()), "busy");
  EXPECT_EQ(rig.node.params(), before) << "a busy set changes nothing";
  // The scheduled change is published from the server's thread, who = schedule.
  const auto c = test::next<signals::ParameterChange>(rig.changes);
  ASSERT_TRUE(c);
  EXPECT_EQ(std::string(c->name.view()), "current_limit");
  EXPECT_EQ(std::string(c->who.view()), nodes::kScheduleWho);
  EXPECT_EQ(c->sample, 10u);
}

TEST(ParamServer, RefusalsAnswerAtOnceAndGetAnswersTheValuesInForce) {
  Rig rig;
  (void)rig.set("current_limit", 6.0);
  const auto a = test::next<signals::ParameterAnswer>(rig.answers);
  ASSERT_TRUE(a);
  EXPECT_FALSE(a->accepted);
  EXPECT_EQ(std::string(a->rule.view()), "above_hardware_limit");
  signals::ParameterRequest get = rig.get("current_limit,setpoint_timeout", 99);
  const auto g1 = test::next<signals::ParameterAnswer>(rig.answers);
  const auto g2 = test::next<signals::ParameterAnswer>(rig.answers);
  ASSERT_TRUE(g1 && g2);
  EXPECT_TRUE(g1->in_force);
  EXPECT_EQ(g1->value, 5.0);
  EXPECT_EQ(g2->value, 20.0);
  EXPECT_EQ(g2->count, 2u);
  get.names.assign("nope");
  test::send(rig.requests, get);
  const auto bad = test::next<signals::ParameterAnswer>(rig.answers);
  ASSERT_TRUE(bad);
  EXPECT_EQ(std::string(bad->rule.view()), "unknown_name");
}

// An op no IDL enumerator names (a foreign Fast DDS writer's; issue 12): refused, not served as a
// get, and the next request is answered as before.
TEST(ParamServer, AnOutOfRangeOpIsRefused) {
  Rig rig;
  for (const std::int32_t op : {3, 7, -1}) {
    signals::ParameterRequest r;
    r.request_id = 500 + static_cast<std::uint64_t>(op + 1);
    r.service.assign("servo");
    r.op = static_cast<signals::ParameterOp>(op);
    r.names.assign("current_limit");
    test::send(rig.requests, r);
    const auto a = test::next<signals::ParameterAnswer>(rig.answers);
    ASSERT_TRUE(a) << op;
    EXPECT_EQ(a->request_id, r.request_id);
    EXPECT_FALSE(a->accepted) << op;
    EXPECT_EQ(std::string(a->rule.view()), "wrong_type");
    EXPECT_NE(std::string(a->detail.view()).find("unknown parameter operation " + std::to_string(op)), std::string::npos)
        << a->detail.view();
  }
  (void)rig.get("current_limit", 600);  // answered next: no refused request got a second answer
  const auto after = test::next<signals::ParameterAnswer>(rig.answers);
  ASSERT_TRUE(after);
  EXPECT_TRUE(after->accepted);
  EXPECT_EQ(after->request_id, 600u);
  EXPECT_EQ(rig.node.params()[tuning::servo_param::current_limit], 5.0);
}

// Hostile numbering on the parameter topic (issue 12): before, a set for a far-off sample held the
// server's thread until the loop got there, so no get or set of that service was ever answered
// again. Now the thread goes on while a set waits, and a set further ahead than the horizon is
// refused at once.
TEST(ParamServer, ASetForAFarSampleIsRefusedAndAWaitingSetBlocksNothingButSets) {
  Rig rig;
  rig.server.at_boundary(1000, 0.5, rig.node.params(), [&](const nodes::ServoTuning& t, std::uint64_t s, double time) {
    return rig.node.apply(t, s, time);
  });
  const std::uint64_t horizon = service::schedule_horizon(2000.0);
  for (const std::uint64_t at : {std::uint64_t{1000} + horizon + 1, std::uint64_t{1} << 63, ~std::uint64_t{0}}) {
    const auto req = rig.set("current_limit", 3.0, 0.0, at);
    const auto a = test::next<signals::ParameterAnswer>(rig.answers);
    ASSERT_TRUE(a) << at;
    EXPECT_EQ(a->request_id, req.request_id);
    EXPECT_FALSE(a->accepted);
    EXPECT_EQ(std::string(a->rule.view()), "too_far_ahead") << at;
    EXPECT_EQ(a->value, 5.0) << "the answer carries the value in force";
  }
  // At the horizon itself: accepted, and it waits for its sample.
  const auto waiting = rig.set("current_limit", 3.0, 0.0, 1000 + horizon);
  const auto validated = test::next<signals::ParameterAnswer>(rig.answers);
  ASSERT_TRUE(validated);
  EXPECT_TRUE(validated->accepted);
  EXPECT_FALSE(validated->in_force);
  // Meanwhile a get is answered and another set is busy, naming the one it waits behind.
  (void)rig.get("current_limit", 500);
  const auto g = test::next<signals::ParameterAnswer>(rig.answers);
  ASSERT_TRUE(g) << "a get is answered while a set waits";
  EXPECT_EQ(g->request_id, 500u);
  EXPECT_EQ(g->value, 5.0);
  (void)rig.set("current_limit", 4.0);
  const auto busy = test::next<signals::ParameterAnswer>(rig.answers);
  ASSERT_TRUE(busy);
  EXPECT_EQ(std::string(busy->rule.view()), "busy");
  EXPECT_NE(std::string(busy->detail.view()).find("request " + std::to_string(waiting.request_id)), std::string::npos)
      << busy->detail.view();
  // The waiting one is applied when the loop reaches its sample.
  const auto applied = rig.boundary_until_answer(1000 + horizon);
  ASSERT_TRUE(applied);
  EXPECT_TRUE(applied->accepted);
  EXPECT_TRUE(applied->in_force);
  EXPECT_EQ(applied->request_id, waiting.request_id);
  EXPECT_EQ(rig.node.params()[tuning::servo_param::current_limit], 3.0);
}

}  // namespace
}  // namespace hdrive
