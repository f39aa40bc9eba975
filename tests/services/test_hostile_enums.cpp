// Out-of-range enumeration values from a foreign writer (issue 12; docs/safety.md): the measured
// state intake refuses a sample whose source no enumerator names, whoever wrote it, counts and
// reports it, and the lock and the samples after it are as if it never came; a plant source's
// gate neither selects nor deselects itself on such a plant selection. Over the in-memory
// transport (a Fast DDS reader delivers such values unchecked: what the memory backend does too).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "hdrive/nodes/source_gate.h"
#include "hdrive/service/measured_intake.h"
#include "service_loop_harness.h"

namespace hdrive {
namespace {

using namespace std::chrono_literals;
using signals::PlantSource;

signals::MeasuredState sample(std::uint64_t seq, PlantSource source) {
  signals::MeasuredState m;
  m.seq = seq;
  m.t = static_cast<double>(seq) * 5e-4;
  m.source = source;
  return m;
}

TEST(MeasuredIntake, AnOutOfRangeSourceIsRefusedCountedAndReported) {
  service::DeploymentConfig d;
  d.transport.vendor = transport::Vendor::memory;
  d.transport.domain = 78;
  transport::Participant loop_side(d.transport), foreign(d.transport);
  service::StatusReporter status(loop_side, "intake-test", 0.05);
  transport::Reader<service::Wire<signals::Event>> events(foreign);
  service::Subscriber<signals::MeasuredState> measured(loop_side);
  transport::Writer<service::Wire<signals::MeasuredState>> plant(foreign);
  ASSERT_TRUE(plant.wait_for_match(1, 10s));
  ASSERT_TRUE(events.wait_for_match(1, 10s));
  service::MeasuredIntake intake(1.0, status, signals::EventCode::servo_measured_impostor);

  const std::int32_t bad[] = {3, 7, -1, std::numeric_limits<std::int32_t>::max()};
  std::uint64_t seq = 0;
  std::vector<std::uint64_t> served;
  auto take = [&] {
    ASSERT_TRUE(measured.wait(10s));
    (void)intake.take(measured, 0.0, [&](const signals::MeasuredState& m, const nodes::SenderId& from) {
      served.push_back(m.seq);
      intake.accepted(m, from, 0.0);
    });
  };
  test::send(plant, sample(++seq, PlantSource::sim));
  take();
  for (const std::int32_t v : bad) {
    test::send(plant, sample(++seq, static_cast<PlantSource>(v)));  // from the followed writer itself
    test::send(plant, sample(++seq, PlantSource::sim));
    take();
  }
  EXPECT_EQ(served, (std::vector<std::uint64_t>{1, 3, 5, 7, 9})) << "only the samples of a named source are served";
  EXPECT_EQ(intake.refused_invalid(), 4u);
  EXPECT_EQ(intake.refused(), 0u) << "not counted as a second writer";
  EXPECT_EQ(intake.writers(), 1u) << "the lock stayed on the plant's writer";

  // The first refusal is reported at once, naming the value (later ones at most once per second).
  bool reported = false;
  while (!reported) {
    const auto e = test::next<signals::Event>(events);
    ASSERT_TRUE(e) << "no event for the refused sample";
    const std::string text(e->message.view());
    reported = e->code == signals::code(signals::EventCode::servo_measured_impostor) &&
               text.find("source 3 is no plant source") != std::string::npos;
  }
}

TEST(SourceGate, AnOutOfRangeSelectionNeitherSelectsNorDeselects) {
  nodes::SourceGate gate(PlantSource::sim, 0.2);
  signals::PlantSelection s;
  s.source = PlantSource::sim;
  gate.on_selection(s, 0.0);
  ASSERT_TRUE(gate.active(0.1));
  for (const std::int32_t v : {3, 7, -1}) {
    s.source = static_cast<PlantSource>(v);
    gate.on_selection(s, 0.1);
    EXPECT_TRUE(gate.active(0.1)) << v << " deselected the source";
  }
  EXPECT_EQ(gate.refused(), 3u);
  ASSERT_TRUE(gate.last());
  EXPECT_EQ(gate.last()->source, PlantSource::sim);
  EXPECT_FALSE(gate.active(0.25)) << "a refused selection renewed the timeout";

  nodes::SourceGate idle(PlantSource::hardware, 0.2);
  s.source = static_cast<PlantSource>(7);
  idle.on_selection(s, 0.0);
  EXPECT_FALSE(idle.active(0.0));
  EXPECT_FALSE(idle.last());
}

}  // namespace
}  // namespace hdrive
