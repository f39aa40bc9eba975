// The live parameter model (issue 13, docs/parameters.md): every service declares its tunables in
// one table (name, SI unit, type, bounds, default, live or idle-only, one-line meaning), and that
// table drives validation, the `hdrive param` tool, the generated docs and the log.
//
// A request names one service and one or more (name, value) pairs. validate() checks every pair
// and then the whole candidate set, and either returns the complete new set or a refusal naming
// the first rule broken; nothing is half-applied (all-or-nothing). Rules, in the order checked:
//   per pair:  unknown_name, repeated_name, not_finite (NaN, inf), wrong_type (an integer
//              parameter given a fraction), out_of_bounds (the table's [min, max]),
//              not_while_running (an idle-only parameter while the service runs)
//   per set:   not_hurwitz (k0, k1: the error dynamics e'' + k0 e' + k1 e = 0 of (3.11),
//              outer_loop.h, are Hurwitz iff k0 > 0 and k1 > 0), outside_travel (the circle or the
//              profile target beyond the supervisor's travel limit), above_hardware_limit (the
//              servo's current limit above the amplifier limit the plant source gives),
//              no_servo_design (no PI lead/lag design for that crossover and phase margin at the
//              loop's rate, servo_design.h), above_loop_rate (telemetry faster than the loop).
// Values are doubles in the parameter's SI unit; an integer parameter holds a whole number.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hdrive/control/servo_design.h"

namespace hdrive::tuning {

enum class ValueType : std::uint8_t { real, integer };
/// live: may change while the service runs (at a cycle boundary); idle_only: only while it does
/// not (the supervisor: no experiment running), so a reference never steps.
enum class When : std::uint8_t { live, idle_only };

struct ParamDecl {
  std::string_view name;
  std::string_view unit;  ///< SI unit ("" when dimensionless)
  ValueType type;
  double min;  ///< inclusive
  double max;  ///< inclusive
  double default_value;
  When when;
  std::string_view meaning;  ///< one line
};

/// Most parameters one service has: its own table and, for the supervisor, a controller plugin's
/// tunables (ExtendedTable; 14 of its own, so a plugin may declare up to 18).
inline constexpr std::size_t kMaxParams = 32;

/// One value per declaration, in table order (fixed size: copied into a loop without allocating).
struct ParamValues {
  std::array<double, kMaxParams> v{};
  [[nodiscard]] double operator[](std::size_t i) const { return v[i]; }
  double& operator[](std::size_t i) { return v[i]; }
  friend bool operator==(const ParamValues&, const ParamValues&) = default;
};

enum class Rule : std::uint8_t {
  ok,
  unknown_service,
  unknown_name,
  repeated_name,
  not_finite,
  wrong_type,
  out_of_bounds,
  not_while_running,
  not_hurwitz,
  outside_travel,
  above_hardware_limit,
  no_servo_design,
  above_loop_rate,
  too_late,  ///< "at sample k" with k already served
  busy,      ///< another request is still pending for this service
  too_far_ahead,  ///< "at sample k" more than an hour of samples after the last one served
  not_in_use,     ///< the parameter tunes a part that does not run (supervisor k0, k1 under a controller plugin)
};

/// "out_of_bounds", ...: the rule's stable name (wire, CLI, tests).
[[nodiscard]] const char* rule_name(Rule rule);
/// The rule named `name`, or nullopt.
[[nodiscard]] std::optional<Rule> rule_by_name(std::string_view name);

struct Verdict {
  Rule rule = Rule::ok;
  std::string name;    ///< the parameter concerned ("" for the whole request)
  std::string detail;  ///< what was wrong, in words with numbers
  [[nodiscard]] bool ok() const { return rule == Rule::ok; }
  /// "refused (not_hurwitz): k0: ..." or "ok".
  [[nodiscard]] std::string message() const;
};

/// What validation needs to know about the service and its plant beyond the values.
struct Context {
  bool running = false;  ///< the service runs (idle-only parameters refused)
  double hardware_current_limit = std::numeric_limits<double>::infinity();  ///< [A] from the plant source
  double sample_period = 5e-4;  ///< [s] the loop's period
  ServoSpec servo_x{};          ///< the servo's axis models (mass, k_m, period); crossover and margin replaced
  ServoSpec servo_y{};
};

struct NamedValue {
  std::string name;
  double value = 0.0;
};

using SetCheck = Verdict (*)(const ParamValues& candidate, const Context& context);

struct ServiceTable {
  std::string_view service;
  std::span<const ParamDecl> params;
  SetCheck check;  ///< the per-set rules

  [[nodiscard]] std::optional<std::size_t> find(std::string_view name) const;
  [[nodiscard]] ParamValues defaults() const;
};

/// A parameter added to a service's table when the process starts (a controller plugin's tunable):
/// always real and live.
struct ExtraParam {
  std::string name;  ///< as the table has it (e.g. "controller.k0")
  std::string unit;
  double min = 0.0;
  double max = 0.0;
  double default_value = 0.0;
  std::string meaning;
};

/// A per-process table: a static `base` table followed by `extra` parameters, validated by the
/// same validate() (the base's per-set check sees the base's indices unchanged). Built off the
/// loop; its table() is read-only afterwards, so any thread may use it. Throws
/// std::invalid_argument for an extra parameter that cannot be one: more than kMaxParams in all,
/// a name that is empty, longer than 31 characters (the wire's bound), not letters, digits, '_'
/// and '.', or already in the table; a unit longer than 31; bounds not finite or min > max; a
/// default outside them.
class ExtendedTable {
 public:
  ExtendedTable(const ServiceTable& base, std::vector<ExtraParam> extra);
  ExtendedTable(const ExtendedTable&) = delete;
  ExtendedTable& operator=(const ExtendedTable&) = delete;
  [[nodiscard]] const ServiceTable& table() const noexcept { return table_; }
  /// Index of the first extra parameter (the base table's size).
  [[nodiscard]] std::size_t first_extra() const noexcept { return first_extra_; }

 private:
  std::vector<ExtraParam> extra_;  // owns the names the declarations view
  std::vector<ParamDecl> decls_;
  std::size_t first_extra_;
  ServiceTable table_;
};

/// The supervisor's, the servo's and the telemetry service's tables.
[[nodiscard]] const ServiceTable& supervisor_table();
[[nodiscard]] const ServiceTable& servo_table();
[[nodiscard]] const ServiceTable& telemetry_table();
[[nodiscard]] std::span<const ServiceTable* const> all_tables();
/// The table of `service`, or nullptr.
[[nodiscard]] const ServiceTable* table_for(std::string_view service);

/// Indices into the tables (table order).
namespace supervisor_param {
enum : std::size_t {
  k0, k1, travel_limit, tracking_error_limit,
  circle_radius, circle_frequency, circle_centre_x, circle_centre_y,
  profile_target_x, profile_target_y, profile_v_max, profile_a_max, profile_j_max,
  compensation,
  count
};
}
namespace servo_param {
enum : std::size_t { crossover_hz, phase_margin_deg, current_limit, setpoint_timeout, feed_forward_scale, count };
}
namespace telemetry_param {
enum : std::size_t { rate, count };
}

/// Checks `request` against `table` with the values in force `current`. On success `out` holds
/// the complete new set (current with the request applied) and the verdict is ok; on a refusal
/// `out` is untouched.
[[nodiscard]] Verdict validate(const ServiceTable& table, const ParamValues& current,
                               std::span<const NamedValue> request, const Context& context, ParamValues& out);

/// A service's configured values (every parameter of `table`, table order) as one request
/// against the table's defaults: the rules a live set obeys apply to the configuration too.
[[nodiscard]] Verdict validate_configured(const ServiceTable& table, const ParamValues& configured, const Context& context);

/// True when any idle-only parameter differs between a and b.
[[nodiscard]] bool changes_idle_only(const ServiceTable& table, const ParamValues& a, const ParamValues& b);

/// What a loop answers for a request it took at a cycle boundary: applied (ok) or refused there
/// (not_while_running: the service started running after the request was validated), the sample
/// it was taken before, and the values before and after (equal when refused).
struct Applied {
  Rule rule = Rule::ok;
  std::uint64_t sample = 0;  ///< the first sample served with the new values
  double t = 0.0;            ///< [s] that sample's time (the sample before when applied between samples)
  ParamValues before{};
  ParamValues after{};
};

/// One parameter that changed.
struct Change {
  std::size_t index = 0;
  double old_value = 0.0;
  double new_value = 0.0;
};

/// The parameters that differ between before and after, in table order.
[[nodiscard]] std::vector<Change> changes(const ServiceTable& table, const ParamValues& before, const ParamValues& after);

/// One scheduled change, "K:SERVICE.NAME=VALUE" (`hdrive simulate --set-at`, graph.set_at of a
/// deployment file): applied before the measured sample with seq K.
struct ScheduledSet {
  std::uint64_t sample = 0;
  std::string service;
  std::string name;
  double value = 0.0;
};

/// Parses "K:SERVICE.NAME=VALUE" (K a whole number, VALUE a number as strtod reads it, inf and
/// nan included: validation refuses those by rule). Throws std::invalid_argument saying what is
/// wrong with the text.
[[nodiscard]] ScheduledSet parse_scheduled_set(std::string_view text);

/// The changes of one service at one sample: one request, applied together or refused whole.
struct ScheduledRequest {
  std::uint64_t sample = 0;
  std::string service;
  std::vector<NamedValue> items;
};

/// Groups a schedule into requests: by sample (ascending, stable), the sets of one service at one
/// sample merged into one request in the order given.
[[nodiscard]] std::vector<ScheduledRequest> group_schedule(std::span<const ScheduledSet> schedule);

/// The shortest "%g" text that reads back as exactly v: the text form of a value everywhere.
[[nodiscard]] std::string format_value(double v);

}  // namespace hdrive::tuning
