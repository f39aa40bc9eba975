// ComediDevice without a DAQ card: open fails with a message naming the device file, and a
// closed device refuses per-sample calls with a status instead of touching anything.
#include "hdrive/bridge/comedi_device.h"

#include <gtest/gtest.h>

#include <string>

#include "hdrive/bridge/bridge_node.h"

namespace hdrive::bridge {
namespace {

BridgeConfig comedi_config(const std::string& file) {
  BridgeConfig c = load_bridge_config(std::string(HDRIVE_SOURCE_DIR) + "/deploy/bridge-comedi.yaml");
  c.comedi.file = file;
  return c;
}

void expect_open_fails_naming(const std::string& file) {
  ComediDevice d(comedi_config(file));
  try {
    d.open();
    FAIL() << "opened " << file;
  } catch (const DeviceError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find("cannot open"), std::string::npos) << what;
  }
  EXPECT_FALSE(d.is_open());
}

TEST(ComediDevice, MissingDeviceFileIsNamed) { expect_open_fails_naming("/dev/comedi_hdrive_test_absent"); }

TEST(ComediDevice, NonComediFileIsNamed) { expect_open_fails_naming("/dev/null"); }

TEST(ComediDevice, ShippedConfigurationFailsClearlyWithoutACard) {
  // The default device file; this machine has no DAQ card.
  expect_open_fails_naming("/dev/comedi0");
}

TEST(ComediDevice, ClosedDeviceReturnsNotOpen) {
  ComediDevice d(comedi_config("/dev/comedi_hdrive_test_absent"));
  EncoderCounts counts{};
  DeviceInputs inputs{};
  EXPECT_EQ(d.read_encoders(counts), DeviceStatus::not_open);
  EXPECT_EQ(d.read_inputs(inputs), DeviceStatus::not_open);
  EXPECT_EQ(d.write_dac({0, 0, 0}), DeviceStatus::not_open);
  EXPECT_EQ(d.write_enable(true), DeviceStatus::not_open);
  EXPECT_EQ(d.hold(5e-4), DeviceStatus::not_open);
  d.close();  // harmless when not open
}

TEST(ComediDevice, BridgeConfigureFailsNamingTheFileAndStaysUnconfigured) {
  const BridgeConfig c = comedi_config("/dev/comedi_hdrive_test_absent");
  ComediDevice d(c);
  BridgeNode node(d, c);
  EXPECT_THROW(
      {
        try {
          (void)node.on_configure();
        } catch (const DeviceError& e) {
          EXPECT_NE(std::string(e.what()).find("/dev/comedi_hdrive_test_absent"), std::string::npos);
          throw;
        }
      },
      DeviceError);
  EXPECT_EQ(node.lifecycle(), signals::Lifecycle::unconfigured);
}

}  // namespace
}  // namespace hdrive::bridge
