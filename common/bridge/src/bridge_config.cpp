// YAML -> BridgeConfig through the key table (config::Reader: unknown keys, types, presence);
// validate() holds every bound in one place.
#include "hdrive/bridge/bridge_config.h"

#include <yaml-cpp/yaml.h>

#include "hdrive/config/reader.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace hdrive::bridge {

namespace {

constexpr const char* kEncoderKeys[kEncoders] = {"x", "y1", "y2", "link"};
constexpr const char* kAxisKeys[kAmplifiers] = {"x", "y1", "y2"};

std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& what) {
  throw BridgeConfigError(source, key, what, 0, {}, config::KeyForm::quoted);
}

using config::Type;
#define HDRIVE_ENC "{x,y1,y2,link}"
#define HDRIVE_AXIS "{x,y1,y2}"
// The `bridge:` keys, every one required unless marked optional. Bounds are validate()'s (it also
// checks configurations built in code).
constexpr config::Key kBridgeKeys[] = {
    {"device", Type::choice, "", "comedi or emulated", "", "which driver; its section below is required", true},
    {"period", Type::number, "s", "> 0", "", "sample period", true},
    {"velocity_cutoff", Type::number, "Hz", "> 0, < 1/(2 period)", "", "velocity filter corner", true},
    {"encoders", Type::map, "", "", "", "", true},
    {"encoders." HDRIVE_ENC, Type::map, "", "", "", "", true},
    {"encoders." HDRIVE_ENC ".counts_per_unit", Type::number, "counts/m, counts/rad", "> 0", "", "resolution", true},
    {"encoders." HDRIVE_ENC ".sign", Type::integer, "", "1 or -1", "", "counting direction versus the machine axis", true},
    {"encoders." HDRIVE_ENC ".home", Type::number, "m, rad", "finite", "", "position reported at homing", true},
    {"amplifiers", Type::map, "", "", "", "", true},
    {"amplifiers." HDRIVE_AXIS, Type::map, "", "", "", "", true},
    {"amplifiers." HDRIVE_AXIS ".gain", Type::number, "A/V", "> 0", "", "current-mode amplifier gain", true},
    {"amplifiers." HDRIVE_AXIS ".sign", Type::integer, "", "1 or -1", "", "wiring polarity", true},
    {"dac", Type::map, "", "", "", "", true},
    {"dac.bits", Type::integer, "", "1..31", "", "DAC resolution", true},
    {"dac.v_min", Type::number, "V", "v_min < 0 < v_max", "", "DAC range, low end", true},
    {"dac.v_max", Type::number, "V", "v_min < 0 < v_max", "", "DAC range, high end", true},
    {"safety", Type::map, "", "", "", "", true},
    {"safety.current_limit", Type::number, "A", "> 0, needs at most the DAC range", "", "commands clamped to it", true},
    {"safety.trip_current", Type::number, "A", ">= current_limit", "", "a command beyond it trips", true},
    {"safety.command_timeout_periods", Type::integer, "samples", ">= 1", "", "command timeout", true},
    {"safety.max_command_age_periods", Type::integer, "samples", ">= 0", "", "oldest sample a command may answer", true},
    {"safety.position_min", Type::map, "", "", "", "", true},
    {"safety.position_min." HDRIVE_AXIS, Type::number, "m", "finite, < position_max", "", "soft limit, low", true},
    {"safety.position_max", Type::map, "", "", "", "", true},
    {"safety.position_max." HDRIVE_AXIS, Type::number, "m", "finite, > position_min", "", "soft limit, high", true},
    {"safety.max_skew", Type::number, "m", "> 0", "", "largest |Y1 - Y2|", true},
    {"comedi", Type::map, "", "", "", "the card's signals; required when device is comedi", true},
    {"comedi.file", Type::path, "", "non-empty", "", "device file, e.g. `/dev/comedi0`", true},
    {"comedi.encoder_subdevice", Type::integer, "", ">= 0", "", "counter subdevice", true},
    {"comedi.encoder_channels", Type::integers, "", "4 of them, >= 0", "", "counter channels of X, Y1, Y2, link", true},
    {"comedi.counter_bits", Type::integer, "", "1..32", "", "counter width (checked against maxdata)", true},
    {"comedi.dac_subdevice", Type::integer, "", ">= 0", "", "analogue output subdevice", true},
    {"comedi.dac_channels", Type::integers, "", "3 of them, >= 0", "", "analogue outputs X, Y1, Y2", true},
    {"comedi.dac_range", Type::integer, "", ">= 0", "", "range index of dac.v_min..v_max", true},
    {"comedi.input_subdevice", Type::integer, "", ">= 0", "", "digital input (or DIO) subdevice", true},
    {"comedi.limit_channels", Type::integers, "", "6 of them, >= 0", "", "limit switches X-, X+, Y1-, Y1+, Y2-, Y2+", true},
    {"comedi.fault_channels", Type::integers, "", "3 of them, >= 0", "", "amplifier faults X, Y1, Y2", true},
    {"comedi.inputs_active_low", Type::boolean, "", "", "", "tripped reads 0 (normally-closed wiring)", true},
    {"comedi.enable_subdevice", Type::integer, "", ">= 0", "", "digital output (or DIO) subdevice of the amplifier enable", true},
    {"comedi.enable_channel", Type::integer, "", ">= 0", "", "amplifier enable channel", true},
    {"comedi.enable_active_low", Type::boolean, "", "", "", "enable is a low output", true},
    {"emulated", Type::map, "", "", "", "the emulated rig; required when device is emulated", true},
    {"emulated.plant", Type::choice, "", "rigid3 or tilt4", "", "model the service builds", true},
    {"emulated.params", Type::path, "", "", "", "optional plant parameter file (sim/params/*.yaml) for the service"},
    {"emulated.counts_at_zero", Type::map, "", "", "", "", true},
    {"emulated.counts_at_zero." HDRIVE_ENC, Type::integer, "counts", "", "", "counts at machine position 0 (homing removes them)", true},
    {"emulated.amplifier_current_limit", Type::number, "A", "> 0", "", "the emulated amplifiers' own saturation", true},
    {"emulated.substeps", Type::integer, "", ">= 1", "", "RK4 sub-steps per period for the service's plant", true},
};
#undef HDRIVE_ENC
#undef HDRIVE_AXIS

template <class T>
T get(const config::Reader& r, const std::string& key) {
  T v{};
  (void)r.read(key, v);  // every key read here is required
  return v;
}

ComediConfig parse_comedi(const config::Reader& r) {
  r.require("comedi");
  ComediConfig c;
  c.file = get<std::string>(r, "comedi.file");
  c.encoder_subdevice = get<int>(r, "comedi.encoder_subdevice");
  c.encoder_channels = r.integers<kEncoders>("comedi.encoder_channels");
  c.counter_bits = get<int>(r, "comedi.counter_bits");
  c.dac_subdevice = get<int>(r, "comedi.dac_subdevice");
  c.dac_channels = r.integers<kAmplifiers>("comedi.dac_channels");
  c.dac_range = get<int>(r, "comedi.dac_range");
  c.input_subdevice = get<int>(r, "comedi.input_subdevice");
  c.limit_channels = r.integers<kLimitSwitches>("comedi.limit_channels");
  c.fault_channels = r.integers<kAmplifiers>("comedi.fault_channels");
  c.inputs_active_low = get<bool>(r, "comedi.inputs_active_low");
  c.enable_subdevice = get<int>(r, "comedi.enable_subdevice");
  c.enable_channel = get<int>(r, "comedi.enable_channel");
  c.enable_active_low = get<bool>(r, "comedi.enable_active_low");
  return c;
}

EmulatedConfig parse_emulated(const config::Reader& r) {
  r.require("emulated");
  EmulatedConfig e;
  e.plant = get<std::string>(r, "emulated.plant");
  (void)r.read("emulated.params", e.params);
  r.require("emulated.counts_at_zero");
  for (int i = 0; i < kEncoders; ++i)
    e.counts_at_zero[i] = get<std::int64_t>(r, std::string("emulated.counts_at_zero.") + kEncoderKeys[i]);
  e.amplifier_current_limit = get<double>(r, "emulated.amplifier_current_limit");
  e.substeps = get<int>(r, "emulated.substeps");
  return e;
}

SafetyConfig parse_safety(const config::Reader& r) {
  r.require("safety");
  SafetyConfig c;
  c.current_limit = get<double>(r, "safety.current_limit");
  c.trip_current = get<double>(r, "safety.trip_current");
  c.command_timeout_periods = get<int>(r, "safety.command_timeout_periods");
  c.max_command_age_periods = get<int>(r, "safety.max_command_age_periods");
  r.require("safety.position_min");
  r.require("safety.position_max");
  for (int i = 0; i < kAmplifiers; ++i) {
    c.position_min[i] = get<double>(r, std::string("safety.position_min.") + kAxisKeys[i]);
    c.position_max[i] = get<double>(r, std::string("safety.position_max.") + kAxisKeys[i]);
  }
  c.max_skew = get<double>(r, "safety.max_skew");
  return c;
}

void check_positive(double v, const std::string& source, const std::string& key) {
  if (!std::isfinite(v) || !(v > 0.0)) fail(source, key, "must be a finite number > 0, got " + number(v));
}

void check_finite(double v, const std::string& source, const std::string& key) {
  if (!std::isfinite(v)) fail(source, key, "must be finite, got " + number(v));
}

void check_sign(int s, const std::string& source, const std::string& key) {
  if (s != 1 && s != -1) fail(source, key, "must be 1 or -1, got " + std::to_string(s));
}

void check_at_least(int v, int lo, const std::string& source, const std::string& key) {
  if (v < lo) fail(source, key, "must be >= " + std::to_string(lo) + ", got " + std::to_string(v));
}

}  // namespace

void validate(const BridgeConfig& c, const std::string& source) {
  const std::string b = "bridge.";
  check_positive(c.period, source, b + "period");
  check_positive(c.velocity_cutoff, source, b + "velocity_cutoff");
  if (c.velocity_cutoff >= 0.5 / c.period) {
    fail(source, b + "velocity_cutoff",
         "must be below the Nyquist frequency 1/(2 period) = " + number(0.5 / c.period) + " Hz, got " +
             number(c.velocity_cutoff));
  }
  for (int i = 0; i < kEncoders; ++i) {
    const std::string k = b + "encoders." + kEncoderKeys[i] + ".";
    check_positive(c.encoders[i].counts_per_unit, source, k + "counts_per_unit");
    check_sign(c.encoders[i].sign, source, k + "sign");
    check_finite(c.encoders[i].home, source, k + "home");
  }
  for (int i = 0; i < kAmplifiers; ++i) {
    const std::string k = b + "amplifiers." + kAxisKeys[i] + ".";
    check_positive(c.amplifiers[i].gain, source, k + "gain");
    check_sign(c.amplifiers[i].sign, source, k + "sign");
  }
  if (c.dac.bits < 1 || c.dac.bits > 31) {
    fail(source, b + "dac.bits", "must be in 1..31, got " + std::to_string(c.dac.bits));
  }
  check_finite(c.dac.v_min, source, b + "dac.v_min");
  check_finite(c.dac.v_max, source, b + "dac.v_max");
  if (!(c.dac.v_min < 0.0 && c.dac.v_max > 0.0)) {
    fail(source, b + "dac", "range must contain 0 V strictly inside (v_min < 0 < v_max), got " +
                                number(c.dac.v_min) + " .. " + number(c.dac.v_max));
  }
  const SafetyConfig& s = c.safety;
  const std::string k = b + "safety.";
  check_positive(s.current_limit, source, k + "current_limit");
  check_positive(s.trip_current, source, k + "trip_current");
  if (s.trip_current < s.current_limit) {
    fail(source, k + "trip_current", "must be >= current_limit (" + number(s.current_limit) + "), got " +
                                         number(s.trip_current));
  }
  for (int i = 0; i < kAmplifiers; ++i) {
    const double v_needed = s.current_limit / c.amplifiers[i].gain;
    if (v_needed > c.dac.v_max || -v_needed < c.dac.v_min) {
      fail(source, k + "current_limit", "needs +-" + number(v_needed) + " V on amplifier " + kAxisKeys[i] +
                                             ", outside the DAC range " + number(c.dac.v_min) + " .. " +
                                             number(c.dac.v_max) + " V");
    }
    check_finite(s.position_min[i], source, k + "position_min." + kAxisKeys[i]);
    check_finite(s.position_max[i], source, k + "position_max." + kAxisKeys[i]);
    if (!(s.position_min[i] < s.position_max[i])) {
      fail(source, k + "position_max." + kAxisKeys[i], "must be above position_min");
    }
  }
  check_at_least(s.command_timeout_periods, 1, source, k + "command_timeout_periods");
  check_at_least(s.max_command_age_periods, 0, source, k + "max_command_age_periods");
  check_positive(s.max_skew, source, k + "max_skew");

  if (c.device == DeviceKind::comedi) {
    const ComediConfig& m = c.comedi;
    const std::string kc = b + "comedi.";
    if (m.file.empty()) fail(source, kc + "file", "must name a device file, e.g. /dev/comedi0");
    if (m.counter_bits < 1 || m.counter_bits > 32) {
      fail(source, kc + "counter_bits", "must be in 1..32, got " + std::to_string(m.counter_bits));
    }
    for (int v : {m.encoder_subdevice, m.dac_subdevice, m.dac_range, m.input_subdevice, m.enable_subdevice,
                  m.enable_channel}) {
      if (v < 0) fail(source, kc.substr(0, kc.size() - 1), "subdevice, channel and range numbers must be >= 0");
    }
    for (int v : m.encoder_channels) check_at_least(v, 0, source, kc + "encoder_channels");
    for (int v : m.dac_channels) check_at_least(v, 0, source, kc + "dac_channels");
    for (int v : m.limit_channels) check_at_least(v, 0, source, kc + "limit_channels");
    for (int v : m.fault_channels) check_at_least(v, 0, source, kc + "fault_channels");
  } else {
    const EmulatedConfig& e = c.emulated;
    const std::string ke = b + "emulated.";
    if (e.plant != "rigid3" && e.plant != "tilt4") {
      fail(source, ke + "plant", "must be rigid3 or tilt4, got '" + e.plant + "'");
    }
    check_positive(e.amplifier_current_limit, source, ke + "amplifier_current_limit");
    check_at_least(e.substeps, 1, source, ke + "substeps");
  }
}

config::Table bridge_keys() noexcept { return kBridgeKeys; }

BridgeConfig parse_bridge_config(const std::string& yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw BridgeConfigError(source + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap() || !root["bridge"]) fail(source, "bridge", "missing (the file needs a bridge: section)");
  const config::Reader r(root["bridge"], kBridgeKeys, source, "bridge", config::KeyForm::quoted);

  BridgeConfig c;
  const std::string device = get<std::string>(r, "device");
  if (device == "comedi") {
    c.device = DeviceKind::comedi;
  } else if (device == "emulated") {
    c.device = DeviceKind::emulated;
  } else {
    fail(source, "bridge.device", "must be comedi or emulated, got '" + device + "'");
  }
  c.period = get<double>(r, "period");
  c.velocity_cutoff = get<double>(r, "velocity_cutoff");

  r.require("encoders");
  for (int i = 0; i < kEncoders; ++i) {
    const std::string e = std::string("encoders.") + kEncoderKeys[i];
    r.require(e);
    c.encoders[i] = {get<double>(r, e + ".counts_per_unit"), get<int>(r, e + ".sign"), get<double>(r, e + ".home")};
  }
  r.require("amplifiers");
  for (int i = 0; i < kAmplifiers; ++i) {
    const std::string a = std::string("amplifiers.") + kAxisKeys[i];
    r.require(a);
    c.amplifiers[i] = {get<double>(r, a + ".gain"), get<int>(r, a + ".sign")};
  }
  r.require("dac");
  c.dac = {get<int>(r, "dac.bits"), get<double>(r, "dac.v_min"), get<double>(r, "dac.v_max")};
  c.safety = parse_safety(r);

  if (c.device == DeviceKind::comedi) {
    c.comedi = parse_comedi(r);
  } else {
    c.emulated = parse_emulated(r);
  }
  validate(c, source);
  return c;
}

BridgeConfig load_bridge_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw BridgeConfigError(path + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_bridge_config(text.str(), path);
}

}  // namespace hdrive::bridge
