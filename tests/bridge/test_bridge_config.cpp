// Configuration: the shipped files load; every kind of mistake gives a message that names the
// file, the key and the problem.
#include "hdrive/bridge/bridge_config.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace hdrive::bridge {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kEmulatedPath = std::string(HDRIVE_SOURCE_DIR) + "/deploy/bridge-emulated.yaml";
const std::string kComediPath = std::string(HDRIVE_SOURCE_DIR) + "/deploy/bridge-comedi.yaml";

/// The emulated file with one line's text replaced (the text must occur exactly once).
std::string edited(const std::string& from, const std::string& to) {
  std::string text = read_text(kEmulatedPath);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

/// Parsing `yaml` throws a BridgeConfigError whose message contains every fragment.
void expect_error(const std::string& yaml, std::initializer_list<std::string> fragments) {
  try {
    (void)parse_bridge_config(yaml, "test.yaml");
    ADD_FAILURE() << "no error; expected one mentioning " << *fragments.begin();
  } catch (const BridgeConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("test.yaml: ", 0), 0u) << what;
    for (const std::string& f : fragments) EXPECT_NE(what.find(f), std::string::npos) << what << " lacks " << f;
  }
}

TEST(BridgeConfig, ShippedEmulatedFileLoads) {
  const BridgeConfig c = load_bridge_config(kEmulatedPath);
  EXPECT_EQ(c.device, DeviceKind::emulated);
  EXPECT_DOUBLE_EQ(c.period, 0.0005);
  EXPECT_DOUBLE_EQ(c.encoders[enc_x].counts_per_unit, 1.0e6);
  EXPECT_EQ(c.encoders[enc_y2].sign, -1);
  EXPECT_DOUBLE_EQ(c.encoders[enc_y1].home, 0.5);
  EXPECT_EQ(c.amplifiers[amp_y2].sign, -1);
  EXPECT_EQ(c.dac.bits, 16);
  EXPECT_DOUBLE_EQ(c.safety.trip_current, 7.5);
  EXPECT_DOUBLE_EQ(c.safety.position_max[amp_x], 0.58);
  EXPECT_EQ(c.emulated.counts_at_zero[enc_y1], -98765);
  EXPECT_EQ(c.emulated.plant, "rigid3");
}

TEST(BridgeConfig, ShippedComediFileLoads) {
  const BridgeConfig c = load_bridge_config(kComediPath);
  EXPECT_EQ(c.device, DeviceKind::comedi);
  EXPECT_EQ(c.comedi.file, "/dev/comedi0");
  EXPECT_EQ(c.comedi.counter_bits, 24);
  EXPECT_EQ(c.comedi.encoder_channels[enc_link], 3);
  EXPECT_EQ(c.comedi.fault_channels[amp_y2], 8);
  EXPECT_TRUE(c.comedi.inputs_active_low);
}

TEST(BridgeConfig, MissingFileNamesIt) {
  try {
    (void)load_bridge_config("/nonexistent/bridge.yaml");
    FAIL();
  } catch (const BridgeConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/bridge.yaml"), std::string::npos);
  }
}

TEST(BridgeConfig, ErrorsNameFileKeyAndProblem) {
  expect_error("other: 1\n", {"'bridge'", "missing"});
  expect_error("bridge: [1, 2\n", {"not valid YAML"});
  expect_error(edited("device: emulated", "device: serial"), {"'bridge.device'", "comedi or emulated", "serial"});
  expect_error(edited("period: 0.0005", "period: -1"), {"'bridge.period'", "> 0", "-1"});
  expect_error(edited("period: 0.0005", "period: fast"), {"'bridge.period'", "expected a number", "fast"});
  expect_error(edited("period: 0.0005", "perod: 0.0005"), {"'bridge.perod'", "unknown key", "did you mean 'period'?"});
  expect_error(edited("max_skew: 0.005", "max_skwe: 0.005"),
               {"key 'bridge.safety.max_skwe': unknown key (line ", "did you mean 'max_skew'?"});
  expect_error(edited("velocity_cutoff: 200.0", "velocity_cutoff: 1500.0"), {"'bridge.velocity_cutoff'", "Nyquist"});
  expect_error(edited("x:    {counts_per_unit: 1.0e6, sign: 1, home: 0.3}", "x:    {counts_per_unit: 0, sign: 1, home: 0.3}"),
               {"'bridge.encoders.x.counts_per_unit'", "> 0"});
  expect_error(edited("y2:   {counts_per_unit: 1.0e6, sign: -1, home: 0.5}", "y2:   {counts_per_unit: 1.0e6, sign: 2, home: 0.5}"),
               {"'bridge.encoders.y2.sign'", "1 or -1", "2"});
  expect_error(edited("link: {counts_per_unit: 1273.2395447351628, sign: 1, home: 0.0}", "link: {counts_per_unit: 1273.2395447351628, sign: 1}"),
               {"'bridge.encoders.link.home'", "missing"});
  expect_error(edited("y1: {gain: 1.0, sign: 1}", "y1: {gain: -0.5, sign: 1}"), {"'bridge.amplifiers.y1.gain'", "> 0"});
  expect_error(edited("dac: {bits: 16,", "dac: {bits: 40,"), {"'bridge.dac.bits'", "1..31", "40"});
  expect_error(edited("v_min: -10.0", "v_min: 1.0"), {"'bridge.dac'", "0 V"});
  expect_error(edited("trip_current: 7.5", "trip_current: 4.0"), {"'bridge.safety.trip_current'", ">= current_limit"});
  expect_error(edited("x:  {gain: 1.0, sign: 1}", "x:  {gain: 0.4, sign: 1}"),
               {"'bridge.safety.current_limit'", "12.5 V", "DAC range"});
  expect_error(edited("command_timeout_periods: 10", "command_timeout_periods: 0"),
               {"'bridge.safety.command_timeout_periods'", ">= 1", "0"});
  expect_error(edited("max_command_age_periods: 4", "max_command_age_periods: 2.5"),
               {"'bridge.safety.max_command_age_periods'", "expected an integer", "2.5"});
  expect_error(edited("position_max: {x: 0.58,", "position_max: {x: 0.01,"),
               {"'bridge.safety.position_max.x'", "above position_min"});
  expect_error(edited("max_skew: 0.005", "max_skew: .nan"), {"'bridge.safety.max_skew'", "finite"});
  expect_error(edited("plant: rigid3", "plant: rigid4"), {"'bridge.emulated.plant'", "rigid4"});
  expect_error(edited("amplifier_current_limit: 10.0", "amplifier_current_limit: 0"),
               {"'bridge.emulated.amplifier_current_limit'", "> 0"});
  expect_error(edited("substeps: 1", "substeps: 0"), {"'bridge.emulated.substeps'", ">= 1"});
  expect_error(edited("counts_at_zero: {x: 123456,", "counts_at_zero: {z: 1, x: 123456,"),
               {"'bridge.emulated.counts_at_zero.z'", "unknown key"});
  expect_error(edited("dac: {bits: 16, v_min: -10.0, v_max: 10.0}", "dac: 16"), {"'bridge.dac'", "expected a map"});
}

TEST(BridgeConfig, DeviceSectionMustMatchTheDevice) {
  expect_error(edited("device: emulated", "device: comedi"), {"'bridge.comedi'", "missing"});
}

TEST(BridgeConfig, ComediErrors) {
  std::string text = read_text(kComediPath);
  const auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  expect_error(replace("counter_bits: 24", "counter_bits: 33"), {"'bridge.comedi.counter_bits'", "1..32"});
  expect_error(replace("encoder_channels: [0, 1, 2, 3]", "encoder_channels: [0, 1, 2]"),
               {"'bridge.comedi.encoder_channels'", "list of 4 integers"});
  expect_error(replace("limit_channels: [0, 1, 2, 3, 4, 5]", "limit_channels: [0, 1, 2, 3, 4, -5]"),
               {"'bridge.comedi.limit_channels'", ">= 0"});
  expect_error(replace("inputs_active_low: true", "inputs_active_low: maybe"),
               {"'bridge.comedi.inputs_active_low'", "true or false", "maybe"});
  expect_error(replace("file: /dev/comedi0", "file: \"\""), {"'bridge.comedi.file'", "device file"});
}

}  // namespace
}  // namespace hdrive::bridge
