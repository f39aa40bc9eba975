#include "hdrive/tuning/params.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace hdrive::tuning {
namespace {

constexpr ParamDecl kSupervisor[] = {
    {"k0", "1/s", ValueType::real, 0.0, 1000.0, 100.0, When::live,
     "outer-loop (3.11) gain on the tracking-error rate e'"},
    {"k1", "1/s^2", ValueType::real, 0.0, 250000.0, 2500.0, When::live,
     "outer-loop (3.11) gain on the tracking error e"},
    {"travel_limit", "m", ValueType::real, 0.05, 0.5, 0.35, When::live,
     "|r_x| or |r_y| beyond this while enabled is a fault"},
    {"tracking_error_limit", "m", ValueType::real, 1e-4, 1.0, 1.0, When::live,
     "|e_r| beyond this while running is a fault (1 m: never, within the travel)"},
    {"circle_radius", "m", ValueType::real, 0.01, 0.3, 0.2, When::idle_only, "radius R of the circle (4.1)"},
    {"circle_frequency", "Hz", ValueType::real, 0.01, 2.0, 0.25, When::idle_only, "frequency f of the circle (4.1)"},
    {"circle_centre_x", "m", ValueType::real, -0.3, 0.3, 0.0, When::idle_only, "r_x of the circle's centre"},
    {"circle_centre_y", "m", ValueType::real, -0.3, 0.3, 0.0, When::idle_only, "r_y of the circle's centre"},
    {"profile_target_x", "m", ValueType::real, -0.3, 0.3, 0.0, When::idle_only,
     "r_x the constant experiment's third-order profile moves to"},
    {"profile_target_y", "m", ValueType::real, -0.3, 0.3, 0.0, When::idle_only,
     "r_y the constant experiment's third-order profile moves to"},
    {"profile_v_max", "m/s", ValueType::real, 0.01, 2.0, 0.5, When::idle_only, "the profile's velocity bound"},
    {"profile_a_max", "m/s^2", ValueType::real, 0.1, 50.0, 5.0, When::idle_only, "the profile's acceleration bound"},
    {"profile_j_max", "m/s^3", ValueType::real, 1.0, 10000.0, 100.0, When::idle_only, "the profile's jerk bound"},
    {"compensation", "", ValueType::integer, 0.0, 2.0, 0.0, When::live,
     "axis feed-forward from the twin's models at the reference: 0 off, 1 friction, 2 friction and cogging"},
};

constexpr ParamDecl kServo[] = {
    {"crossover_hz", "Hz", ValueType::real, 1.0, 100.0, 30.0, When::live,
     "open-loop crossover of the PI lead/lag loops (X, Y1, Y2)"},
    {"phase_margin_deg", "deg", ValueType::real, 10.0, 80.0, 40.0, When::live,
     "phase margin of the discrete open loop at the crossover"},
    {"current_limit", "A", ValueType::real, 0.1, 50.0, 5.0, When::live,
     "per-amplifier current command limit (never above the amplifier's)"},
    {"setpoint_timeout", "samples", ValueType::integer, 1.0, 10000.0, 20.0, When::live,
     "a set-point older than this is stale: the servo holds"},
    {"feed_forward_scale", "", ValueType::real, 0.0, 1.0, 1.0, When::live,
     "share of the set-point's current feed-forward added to the loops' output (0: loops alone)"},
};

constexpr ParamDecl kTelemetry[] = {
    {"rate", "Hz", ValueType::real, 1.0, 1000.0, 100.0, When::live, "rate of hdrive/telemetry"},
};

static_assert(std::size(kSupervisor) == supervisor_param::count && std::size(kSupervisor) <= kMaxParams);
static_assert(std::size(kServo) == servo_param::count);
static_assert(std::size(kTelemetry) == telemetry_param::count);

Verdict refusal(Rule rule, std::string_view name, std::string detail) {
  return Verdict{rule, std::string(name), std::move(detail)};
}

Verdict check_supervisor(const ParamValues& c, const Context&) {
  namespace p = supervisor_param;
  // s^2 + k0 s + k1: both roots in the open left half-plane iff k0 > 0 and k1 > 0.
  if (!(c[p::k0] > 0.0 && c[p::k1] > 0.0)) {
    return refusal(Rule::not_hurwitz, c[p::k0] > 0.0 ? "k1" : "k0",
                   "s^2 + k0 s + k1 with k0 = " + format_value(c[p::k0]) + ", k1 = " + format_value(c[p::k1]) +
                       " is not Hurwitz (needs k0 > 0 and k1 > 0)");
  }
  const double travel = c[p::travel_limit];
  const double r = c[p::circle_radius];
  for (std::size_t i : {std::size_t{p::circle_centre_x}, std::size_t{p::circle_centre_y}}) {
    if (std::abs(c[i]) + r > travel) {
      return refusal(Rule::outside_travel, supervisor_table().params[i].name,
                     "the circle reaches |" + format_value(std::abs(c[i]) + r) + "| m, beyond travel_limit " +
                         format_value(travel) + " m");
    }
  }
  for (std::size_t i : {std::size_t{p::profile_target_x}, std::size_t{p::profile_target_y}}) {
    if (std::abs(c[i]) > travel) {
      return refusal(Rule::outside_travel, supervisor_table().params[i].name,
                     "target " + format_value(c[i]) + " m beyond travel_limit " + format_value(travel) + " m");
    }
  }
  return {};
}

Verdict check_servo(const ParamValues& c, const Context& ctx) {
  namespace p = servo_param;
  if (c[p::current_limit] > ctx.hardware_current_limit) {
    return refusal(Rule::above_hardware_limit, "current_limit",
                   format_value(c[p::current_limit]) + " A is above the amplifier limit " +
                       format_value(ctx.hardware_current_limit) + " A of the plant source");
  }
  for (ServoSpec spec : {ctx.servo_x, ctx.servo_y}) {
    spec.crossover_hz = c[p::crossover_hz];
    spec.phase_margin_deg = c[p::phase_margin_deg];
    spec.sample_period = ctx.sample_period;
    try {
      (void)design_servo(spec);
    } catch (const std::invalid_argument& e) {
      return refusal(Rule::no_servo_design, "crossover_hz", e.what());
    }
  }
  return {};
}

Verdict check_telemetry(const ParamValues& c, const Context& ctx) {
  const double loop_rate = 1.0 / ctx.sample_period;
  if (c[telemetry_param::rate] > loop_rate) {
    return refusal(Rule::above_loop_rate, "rate",
                   format_value(c[telemetry_param::rate]) + " Hz is above the loop rate " + format_value(loop_rate) + " Hz");
  }
  return {};
}

constexpr std::array<const char*, 17> kRuleNames{
    "ok",           "unknown_service", "unknown_name",   "repeated_name",        "not_finite",
    "wrong_type",   "out_of_bounds",   "not_while_running", "not_hurwitz",       "outside_travel",
    "above_hardware_limit", "no_servo_design", "above_loop_rate", "too_late",    "busy",
    "too_far_ahead", "not_in_use"};

}  // namespace

const char* rule_name(Rule rule) {
  const auto i = static_cast<std::size_t>(rule);
  return i < kRuleNames.size() ? kRuleNames[i] : "unknown_rule";
}

std::optional<Rule> rule_by_name(std::string_view name) {
  for (std::size_t i = 0; i < kRuleNames.size(); ++i) {
    if (name == kRuleNames[i]) return static_cast<Rule>(i);
  }
  return std::nullopt;
}

std::string Verdict::message() const {
  if (ok()) return "ok";
  return std::string("refused (") + rule_name(rule) + "): " + (name.empty() ? "" : name + ": ") + detail;
}

std::string format_value(double v) {
  char buf[32];
  for (int precision = 1; precision < 17; ++precision) {  // the shortest text that reads back as v
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) != v) continue;
    const double magnitude = std::abs(v);
    if (magnitude >= 1.0 && magnitude < 1e16) {  // whole digits without an exponent: 2500, not 2.5e+03
      const int digits = static_cast<int>(std::floor(std::log10(magnitude))) + 1;
      std::snprintf(buf, sizeof buf, "%.*g", std::max(precision, digits), v);
    }
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::optional<std::size_t> ServiceTable::find(std::string_view name) const {
  for (std::size_t i = 0; i < params.size(); ++i) {
    if (params[i].name == name) return i;
  }
  return std::nullopt;
}

ParamValues ServiceTable::defaults() const {
  ParamValues v;
  for (std::size_t i = 0; i < params.size(); ++i) v[i] = params[i].default_value;
  return v;
}

ExtendedTable::ExtendedTable(const ServiceTable& base, std::vector<ExtraParam> extra)
    : extra_(std::move(extra)), decls_(base.params.begin(), base.params.end()), first_extra_(base.params.size()),
      table_{base.service, {}, base.check} {
  if (decls_.size() + extra_.size() > kMaxParams) {
    throw std::invalid_argument(std::string(base.service) + " would have " + std::to_string(decls_.size() + extra_.size()) +
                                " parameters, more than " + std::to_string(kMaxParams) + " (" +
                                std::to_string(kMaxParams - decls_.size()) + " may be added)");
  }
  decls_.reserve(decls_.size() + extra_.size());  // the views below stay where they are
  for (const ExtraParam& e : extra_) {
    auto bad = [&](const std::string& why) { return std::invalid_argument("parameter '" + e.name + "': " + why); };
    if (e.name.empty() || e.name.size() > 31 ||
        e.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.") != std::string::npos) {
      throw bad("a name is 1 to 31 letters, digits, '_' or '.'");
    }
    for (const ParamDecl& d : decls_) {
      if (d.name == e.name) throw bad(std::string(base.service) + " has a parameter of that name already");
    }
    if (e.unit.size() > 31) throw bad("the unit is longer than 31 characters");
    if (!std::isfinite(e.min) || !std::isfinite(e.max) || e.min > e.max) {
      throw bad("bounds [" + format_value(e.min) + ", " + format_value(e.max) + "] are not finite with min <= max");
    }
    if (!(e.default_value >= e.min && e.default_value <= e.max)) {
      throw bad("default " + format_value(e.default_value) + " outside [" + format_value(e.min) + ", " + format_value(e.max) + "]");
    }
    decls_.push_back(ParamDecl{e.name, e.unit, ValueType::real, e.min, e.max, e.default_value, When::live, e.meaning});
  }
  table_.params = decls_;
}

const ServiceTable& supervisor_table() {
  static const ServiceTable t{"supervisor", kSupervisor, &check_supervisor};
  return t;
}

const ServiceTable& servo_table() {
  static const ServiceTable t{"servo", kServo, &check_servo};
  return t;
}

const ServiceTable& telemetry_table() {
  static const ServiceTable t{"telemetry", kTelemetry, &check_telemetry};
  return t;
}

std::span<const ServiceTable* const> all_tables() {
  static const std::array<const ServiceTable*, 3> tables{&supervisor_table(), &servo_table(), &telemetry_table()};
  return tables;
}

const ServiceTable* table_for(std::string_view service) {
  for (const ServiceTable* t : all_tables()) {
    if (t->service == service) return t;
  }
  return nullptr;
}

ScheduledSet parse_scheduled_set(std::string_view text) {
  const std::string whole(text);
  auto bad = [&](const std::string& why) {
    return std::invalid_argument("'" + whole + "' is not K:SERVICE.NAME=VALUE: " + why);
  };
  const auto colon = text.find(':');
  const auto dot = text.find('.', colon == std::string_view::npos ? 0 : colon);
  const auto eq = text.find('=', dot == std::string_view::npos ? 0 : dot);
  if (colon == std::string_view::npos || dot == std::string_view::npos || eq == std::string_view::npos) {
    throw bad("expected a sample, ':', a service, '.', a name, '=' and a value");
  }
  const std::string k(text.substr(0, colon));
  if (k.empty() || k.find_first_not_of("0123456789") != std::string::npos || k.size() > 18) {
    throw bad("the sample '" + k + "' is not a whole number");
  }
  ScheduledSet s;
  s.sample = std::stoull(k);
  s.service = std::string(text.substr(colon + 1, dot - colon - 1));
  s.name = std::string(text.substr(dot + 1, eq - dot - 1));
  if (s.service.empty() || s.name.empty()) throw bad("empty service or parameter name");
  const std::string v(text.substr(eq + 1));
  char* end = nullptr;
  s.value = std::strtod(v.c_str(), &end);
  if (v.empty() || end != v.c_str() + v.size()) throw bad("the value '" + v + "' is not a number");
  return s;
}

std::vector<ScheduledRequest> group_schedule(std::span<const ScheduledSet> schedule) {
  std::vector<ScheduledSet> sorted(schedule.begin(), schedule.end());
  std::stable_sort(sorted.begin(), sorted.end(), [](const ScheduledSet& a, const ScheduledSet& b) { return a.sample < b.sample; });
  std::vector<ScheduledRequest> out;
  for (const ScheduledSet& s : sorted) {
    auto same = std::find_if(out.begin(), out.end(),
                             [&](const ScheduledRequest& r) { return r.sample == s.sample && r.service == s.service; });
    if (same == out.end()) same = out.insert(out.end(), ScheduledRequest{s.sample, s.service, {}});
    same->items.push_back(NamedValue{s.name, s.value});
  }
  return out;
}

std::vector<Change> changes(const ServiceTable& table, const ParamValues& before, const ParamValues& after) {
  std::vector<Change> out;
  for (std::size_t i = 0; i < table.params.size(); ++i) {
    if (before[i] != after[i]) out.push_back(Change{i, before[i], after[i]});
  }
  return out;
}

bool changes_idle_only(const ServiceTable& table, const ParamValues& a, const ParamValues& b) {
  for (std::size_t i = 0; i < table.params.size(); ++i) {
    if (table.params[i].when == When::idle_only && a[i] != b[i]) return true;
  }
  return false;
}

Verdict validate_configured(const ServiceTable& table, const ParamValues& configured, const Context& context) {
  std::vector<NamedValue> request;
  for (std::size_t i = 0; i < table.params.size(); ++i) request.push_back({std::string(table.params[i].name), configured[i]});
  ParamValues out;
  return validate(table, table.defaults(), request, context, out);
}

Verdict validate(const ServiceTable& table, const ParamValues& current, std::span<const NamedValue> request,
                 const Context& context, ParamValues& out) {
  ParamValues candidate = current;
  std::array<bool, kMaxParams> seen{};
  for (const NamedValue& item : request) {
    const auto index = table.find(item.name);
    if (!index) {
      std::string known;
      for (const ParamDecl& d : table.params) known += (known.empty() ? "" : ", ") + std::string(d.name);
      return refusal(Rule::unknown_name, item.name,
                     std::string(table.service) + " has no such parameter (known: " + known + ")");
    }
    const ParamDecl& d = table.params[*index];
    if (seen[*index]) return refusal(Rule::repeated_name, d.name, "named twice in one request");
    seen[*index] = true;
    const double v = item.value;
    if (!std::isfinite(v)) return refusal(Rule::not_finite, d.name, format_value(v) + " is not a finite number");
    if (d.type == ValueType::integer && v != std::nearbyint(v)) {
      return refusal(Rule::wrong_type, d.name, format_value(v) + " is not a whole number (integer parameter)");
    }
    if (v < d.min || v > d.max) {
      return refusal(Rule::out_of_bounds, d.name,
                     format_value(v) + " " + std::string(d.unit) + " is outside [" + format_value(d.min) + ", " +
                         format_value(d.max) + "]");
    }
    if (d.when == When::idle_only && context.running) {
      return refusal(Rule::not_while_running, d.name, "idle-only: may change only while the service is not running");
    }
    candidate[*index] = v;
  }
  if (Verdict v = table.check(candidate, context); !v.ok()) return v;
  out = candidate;
  return {};
}

}  // namespace hdrive::tuning
