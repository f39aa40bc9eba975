// YAML -> BridgeConfig. A Section is one YAML map with its dotted key path, so every error can
// say where it is; validate() holds every bound in one place.
#include "hdrive/bridge/bridge_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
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
  throw BridgeConfigError(source + ": key '" + key + "': " + what);
}

class Section {
 public:
  Section(YAML::Node node, std::string path, const std::string& source)
      : node_(std::move(node)), path_(std::move(path)), source_(source) {
    if (!node_.IsMap()) fail(source_, path_, "expected a map");
  }

  /// Throws for a key not in `known`.
  void only(std::initializer_list<const char*> known) const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      bool found = false;
      for (const char* k : known) found = found || key == k;
      if (!found) fail(source_, key_path(key.c_str()), "unknown key");
    }
  }

  [[nodiscard]] bool has(const char* key) const { return static_cast<bool>(node_[key]); }

  [[nodiscard]] Section child(const char* key) const { return Section(required(key), key_path(key), source_); }

  [[nodiscard]] double real(const char* key) const { return value<double>(key, "a number"); }
  [[nodiscard]] int integer(const char* key) const { return value<int>(key, "an integer"); }
  [[nodiscard]] std::int64_t integer64(const char* key) const { return value<std::int64_t>(key, "an integer"); }
  [[nodiscard]] bool boolean(const char* key) const { return value<bool>(key, "true or false"); }

  [[nodiscard]] std::string text(const char* key) const { return scalar(key).Scalar(); }

  /// A list of exactly N integers.
  template <std::size_t N>
  [[nodiscard]] std::array<int, N> integers(const char* key) const {
    const YAML::Node n = required(key);
    if (!n.IsSequence() || n.size() != N) {
      fail(source_, key_path(key), "expected a list of " + std::to_string(N) + " integers");
    }
    std::array<int, N> out{};
    for (std::size_t i = 0; i < N; ++i) {
      try {
        out[i] = n[i].as<int>();
      } catch (const YAML::Exception&) {
        fail(source_, key_path(key), "expected a list of " + std::to_string(N) + " integers");
      }
    }
    return out;
  }

  [[nodiscard]] std::string key_path(const char* key) const { return path_ + "." + key; }

 private:
  [[nodiscard]] YAML::Node required(const char* key) const {
    const YAML::Node n = node_[key];
    if (!n) fail(source_, key_path(key), "missing");
    return n;
  }
  template <typename T>
  [[nodiscard]] T value(const char* key, const char* expected) const {
    const YAML::Node n = scalar(key);
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(source_, key_path(key), std::string("expected ") + expected + ", got '" + n.Scalar() + "'");
    }
  }
  [[nodiscard]] YAML::Node scalar(const char* key) const {
    const YAML::Node n = required(key);
    if (!n.IsScalar()) fail(source_, key_path(key), "expected a single value");
    return n;
  }

  YAML::Node node_;
  std::string path_;
  const std::string& source_;
};

ComediConfig parse_comedi(const Section& s) {
  s.only({"file", "encoder_subdevice", "encoder_channels", "counter_bits", "dac_subdevice", "dac_channels",
          "dac_range", "input_subdevice", "limit_channels", "fault_channels", "inputs_active_low",
          "enable_subdevice", "enable_channel", "enable_active_low"});
  ComediConfig c;
  c.file = s.text("file");
  c.encoder_subdevice = s.integer("encoder_subdevice");
  c.encoder_channels = s.integers<kEncoders>("encoder_channels");
  c.counter_bits = s.integer("counter_bits");
  c.dac_subdevice = s.integer("dac_subdevice");
  c.dac_channels = s.integers<kAmplifiers>("dac_channels");
  c.dac_range = s.integer("dac_range");
  c.input_subdevice = s.integer("input_subdevice");
  c.limit_channels = s.integers<kLimitSwitches>("limit_channels");
  c.fault_channels = s.integers<kAmplifiers>("fault_channels");
  c.inputs_active_low = s.boolean("inputs_active_low");
  c.enable_subdevice = s.integer("enable_subdevice");
  c.enable_channel = s.integer("enable_channel");
  c.enable_active_low = s.boolean("enable_active_low");
  return c;
}

EmulatedConfig parse_emulated(const Section& s) {
  s.only({"plant", "params", "counts_at_zero", "amplifier_current_limit", "substeps"});
  EmulatedConfig e;
  e.plant = s.text("plant");
  if (s.has("params")) e.params = s.text("params");
  const Section z = s.child("counts_at_zero");
  z.only({"x", "y1", "y2", "link"});
  for (int i = 0; i < kEncoders; ++i) e.counts_at_zero[i] = z.integer64(kEncoderKeys[i]);
  e.amplifier_current_limit = s.real("amplifier_current_limit");
  e.substeps = s.integer("substeps");
  return e;
}

SafetyConfig parse_safety(const Section& s) {
  s.only({"current_limit", "trip_current", "command_timeout_periods", "max_command_age_periods", "position_min",
          "position_max", "max_skew"});
  SafetyConfig c;
  c.current_limit = s.real("current_limit");
  c.trip_current = s.real("trip_current");
  c.command_timeout_periods = s.integer("command_timeout_periods");
  c.max_command_age_periods = s.integer("max_command_age_periods");
  const Section lo = s.child("position_min");
  const Section hi = s.child("position_max");
  lo.only({"x", "y1", "y2"});
  hi.only({"x", "y1", "y2"});
  for (int i = 0; i < kAmplifiers; ++i) {
    c.position_min[i] = lo.real(kAxisKeys[i]);
    c.position_max[i] = hi.real(kAxisKeys[i]);
  }
  c.max_skew = s.real("max_skew");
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

BridgeConfig parse_bridge_config(const std::string& yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw BridgeConfigError(source + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap() || !root["bridge"]) fail(source, "bridge", "missing (the file needs a bridge: section)");
  const Section s(root["bridge"], "bridge", source);
  s.only({"device", "period", "velocity_cutoff", "encoders", "amplifiers", "dac", "safety", "comedi", "emulated"});

  BridgeConfig c;
  const std::string device = s.text("device");
  if (device == "comedi") {
    c.device = DeviceKind::comedi;
  } else if (device == "emulated") {
    c.device = DeviceKind::emulated;
  } else {
    fail(source, "bridge.device", "must be comedi or emulated, got '" + device + "'");
  }
  c.period = s.real("period");
  c.velocity_cutoff = s.real("velocity_cutoff");

  const Section enc = s.child("encoders");
  enc.only({"x", "y1", "y2", "link"});
  for (int i = 0; i < kEncoders; ++i) {
    const Section e = enc.child(kEncoderKeys[i]);
    e.only({"counts_per_unit", "sign", "home"});
    c.encoders[i] = {e.real("counts_per_unit"), e.integer("sign"), e.real("home")};
  }
  const Section amp = s.child("amplifiers");
  amp.only({"x", "y1", "y2"});
  for (int i = 0; i < kAmplifiers; ++i) {
    const Section a = amp.child(kAxisKeys[i]);
    a.only({"gain", "sign"});
    c.amplifiers[i] = {a.real("gain"), a.integer("sign")};
  }
  const Section dac = s.child("dac");
  dac.only({"bits", "v_min", "v_max"});
  c.dac = {dac.integer("bits"), dac.real("v_min"), dac.real("v_max")};
  c.safety = parse_safety(s.child("safety"));

  if (c.device == DeviceKind::comedi) {
    c.comedi = parse_comedi(s.child("comedi"));
  } else {
    c.emulated = parse_emulated(s.child("emulated"));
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
