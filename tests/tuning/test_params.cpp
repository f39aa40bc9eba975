// The parameter model: every refusal rule, each leaving the values in force unchanged, the
// all-or-nothing rule for multi-parameter requests, and the tables' own consistency.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include "hdrive/control/outer_loop.h"
#include "hdrive/control/servo_loop3.h"
#include "hdrive/tuning/params.h"

namespace hdrive::tuning {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Context rig_context(bool running = false) {
  const ServoLoop3Config loop = default_servo_loop3_config(Rigid3Params{}, 5e-4);
  Context c;
  c.running = running;
  c.hardware_current_limit = 5.0;
  c.sample_period = 5e-4;
  c.servo_x = loop.x;
  c.servo_y = loop.y;
  return c;
}

/// Validates `request` against the defaults; expects the refusal `rule` naming `name`, and `out`
/// (pre-filled with a marker) untouched.
void expect_refused(const ServiceTable& t, std::vector<NamedValue> request, Rule rule, const std::string& name,
                    const Context& ctx = rig_context()) {
  const ParamValues current = t.defaults();
  ParamValues out;
  out.v.fill(-7.0);
  const ParamValues marker = out;
  const Verdict v = validate(t, current, request, ctx, out);
  EXPECT_EQ(v.rule, rule) << v.message();
  EXPECT_EQ(v.name, name) << v.message();
  EXPECT_FALSE(v.detail.empty());
  EXPECT_EQ(out, marker) << "a refused request wrote values";
  EXPECT_EQ(current, t.defaults());
}

TEST(TuningTables, DefaultsAreInsideTheirBoundsAndPassTheSetRules) {
  for (const ServiceTable* t : all_tables()) {
    ASSERT_LE(t->params.size(), kMaxParams);
    for (const ParamDecl& d : t->params) {
      EXPECT_LE(d.min, d.default_value) << t->service << "." << d.name;
      EXPECT_LE(d.default_value, d.max) << t->service << "." << d.name;
      EXPECT_FALSE(d.meaning.empty());
      EXPECT_EQ(t->find(d.name).value_or(99), static_cast<std::size_t>(&d - t->params.data()));
    }
    ParamValues out;
    EXPECT_TRUE(t->check(t->defaults(), rig_context()).ok()) << t->service;
    EXPECT_TRUE(validate(*t, t->defaults(), {}, rig_context(), out).ok());
    EXPECT_EQ(out, t->defaults());
  }
  EXPECT_EQ(table_for("servo"), &servo_table());
  EXPECT_EQ(table_for("nobody"), nullptr);
}

TEST(TuningTables, DefaultsAreTheCodesDefaults) {
  // The tables describe the values the code runs with when nothing is tuned.
  const ServoLoop3Config loop{};
  EXPECT_EQ(servo_table().defaults()[servo_param::crossover_hz], loop.x.crossover_hz);
  EXPECT_EQ(servo_table().defaults()[servo_param::phase_margin_deg], loop.x.phase_margin_deg);
  EXPECT_EQ(servo_table().defaults()[servo_param::current_limit], loop.current_limit);
  const OuterLoopGains g{};
  EXPECT_EQ(supervisor_table().defaults()[supervisor_param::k0], g.k0());
  EXPECT_EQ(supervisor_table().defaults()[supervisor_param::k1], g.k1());
}

TEST(TuningValidate, AcceptsAValidSetAndReturnsTheWholeNewSet) {
  const ServiceTable& t = supervisor_table();
  ParamValues out;
  const Verdict v = validate(t, t.defaults(), std::vector<NamedValue>{{"k0", 80.0}, {"k1", 1600.0}}, rig_context(true), out);
  ASSERT_TRUE(v.ok()) << v.message();
  ParamValues expected = t.defaults();
  expected[supervisor_param::k0] = 80.0;
  expected[supervisor_param::k1] = 1600.0;
  EXPECT_EQ(out, expected);
}

TEST(TuningValidate, UnknownName) {
  expect_refused(servo_table(), {{"gain", 1.0}}, Rule::unknown_name, "gain");
}

TEST(TuningValidate, RepeatedName) {
  expect_refused(servo_table(), {{"current_limit", 4.0}, {"current_limit", 3.0}}, Rule::repeated_name, "current_limit");
}

TEST(TuningValidate, NaNAndInfinity) {
  expect_refused(servo_table(), {{"current_limit", kNaN}}, Rule::not_finite, "current_limit");
  expect_refused(supervisor_table(), {{"k0", kInf}}, Rule::not_finite, "k0");
  expect_refused(supervisor_table(), {{"k1", -kInf}}, Rule::not_finite, "k1");
}

TEST(TuningValidate, WrongType) {
  expect_refused(servo_table(), {{"setpoint_timeout", 2.5}}, Rule::wrong_type, "setpoint_timeout");
  ParamValues out;
  EXPECT_TRUE(validate(servo_table(), servo_table().defaults(), std::vector<NamedValue>{{"setpoint_timeout", 3.0}},
                       rig_context(), out).ok());
}

TEST(TuningValidate, OutOfBounds) {
  expect_refused(servo_table(), {{"crossover_hz", 0.5}}, Rule::out_of_bounds, "crossover_hz");
  expect_refused(supervisor_table(), {{"k0", -1.0}}, Rule::out_of_bounds, "k0");
  expect_refused(supervisor_table(), {{"travel_limit", 0.51}}, Rule::out_of_bounds, "travel_limit");
  expect_refused(telemetry_table(), {{"rate", 0.0}}, Rule::out_of_bounds, "rate");
}

TEST(TuningValidate, IdleOnlyNotWhileRunning) {
  expect_refused(supervisor_table(), {{"circle_radius", 0.1}}, Rule::not_while_running, "circle_radius", rig_context(true));
  expect_refused(supervisor_table(), {{"profile_j_max", 50.0}}, Rule::not_while_running, "profile_j_max",
                 rig_context(true));
  ParamValues out;
  EXPECT_TRUE(validate(supervisor_table(), supervisor_table().defaults(), std::vector<NamedValue>{{"circle_radius", 0.1}},
                       rig_context(false), out).ok());
}

TEST(TuningValidate, NonHurwitzGainPairs) {
  // s^2 + k0 s + k1 with k0 = 0: roots +-j sqrt(k1), on the imaginary axis; k1 = 0: a root at 0.
  expect_refused(supervisor_table(), {{"k0", 0.0}}, Rule::not_hurwitz, "k0");
  expect_refused(supervisor_table(), {{"k0", 100.0}, {"k1", 0.0}}, Rule::not_hurwitz, "k1");
  expect_refused(supervisor_table(), {{"k0", 0.0}, {"k1", 0.0}}, Rule::not_hurwitz, "k0");
}

TEST(TuningValidate, CurrentLimitAboveTheHardwareLimit) {
  expect_refused(servo_table(), {{"current_limit", 5.5}}, Rule::above_hardware_limit, "current_limit");
  Context ctx = rig_context();
  ctx.hardware_current_limit = 10.0;
  ParamValues out;
  EXPECT_TRUE(validate(servo_table(), servo_table().defaults(), std::vector<NamedValue>{{"current_limit", 5.5}}, ctx, out).ok());
}

TEST(TuningValidate, NoServoDesign) {
  // 80 deg at 60 Hz and 2 kHz needs a lead ratio above max_lead_ratio = 36.
  expect_refused(servo_table(), {{"crossover_hz", 60.0}, {"phase_margin_deg", 80.0}}, Rule::no_servo_design,
                 "crossover_hz");
  // fs/20: 100 Hz at 2 kHz is in the table's bounds but not below fs/20.
  expect_refused(servo_table(), {{"crossover_hz", 100.0}}, Rule::no_servo_design, "crossover_hz");
}

TEST(TuningValidate, OutsideTravel) {
  expect_refused(supervisor_table(), {{"circle_centre_x", 0.2}}, Rule::outside_travel, "circle_centre_x");
  expect_refused(supervisor_table(), {{"travel_limit", 0.15}}, Rule::outside_travel, "circle_centre_x");
}

TEST(TuningValidate, TelemetryAboveTheLoopRate) {
  Context ctx = rig_context();
  ctx.sample_period = 1e-2;  // a 100 Hz loop
  expect_refused(telemetry_table(), {{"rate", 200.0}}, Rule::above_loop_rate, "rate", ctx);
}

TEST(TuningValidate, AllOrNothing) {
  // The first pair is valid, the second is not: nothing of the request is taken.
  expect_refused(servo_table(), {{"current_limit", 4.0}, {"crossover_hz", kNaN}}, Rule::not_finite, "crossover_hz");
  expect_refused(supervisor_table(), {{"k0", 80.0}, {"k1", 0.0}}, Rule::not_hurwitz, "k1");
  expect_refused(supervisor_table(), {{"k0", 80.0}, {"nope", 1.0}}, Rule::unknown_name, "nope");
}

TEST(TuningValidate, RefusalOnChangedValuesLeavesThemUnchanged) {
  // The values in force after an accepted change stay exactly as they were after a refusal.
  const ServiceTable& t = servo_table();
  ParamValues in_force = t.defaults();
  ASSERT_TRUE(validate(t, in_force, std::vector<NamedValue>{{"current_limit", 3.0}}, rig_context(), in_force).ok());
  const ParamValues before = in_force;
  EXPECT_EQ(validate(t, in_force, std::vector<NamedValue>{{"current_limit", 9.0}}, rig_context(), in_force).rule,
            Rule::above_hardware_limit);
  EXPECT_EQ(in_force, before);
  EXPECT_EQ(in_force[servo_param::current_limit], 3.0);
}

TEST(TuningRules, NamesRoundTrip) {
  for (int i = 0; i <= static_cast<int>(Rule::busy); ++i) {
    const auto r = static_cast<Rule>(i);
    EXPECT_EQ(rule_by_name(rule_name(r)), r);
  }
  EXPECT_EQ(rule_by_name("nonsense"), std::nullopt);
  EXPECT_EQ(Verdict{}.message(), "ok");
  EXPECT_EQ((Verdict{Rule::not_hurwitz, "k0", "x"}).message(), "refused (not_hurwitz): k0: x");
}

}  // namespace
}  // namespace hdrive::tuning

namespace hdrive::tuning {
namespace {

TEST(TuningSchedule, ParsesTheSetAtForm) {
  const ScheduledSet s = parse_scheduled_set("4000:servo.crossover_hz=35.5");
  EXPECT_EQ(s.sample, 4000u);
  EXPECT_EQ(s.service, "servo");
  EXPECT_EQ(s.name, "crossover_hz");
  EXPECT_EQ(s.value, 35.5);
  EXPECT_TRUE(std::isnan(parse_scheduled_set("1:servo.current_limit=nan").value));  // refused later, by rule
  for (const char* bad : {"", "4000", "x:servo.k0=1", "-1:servo.k0=1", "10:servo=1", "10:servo.k0", "10:.k0=1",
                          "10:servo.=1", "10:servo.k0=", "10:servo.k0=1x"}) {
    EXPECT_THROW((void)parse_scheduled_set(bad), std::invalid_argument) << bad;
  }
}

TEST(TuningSchedule, GroupsBySampleAndService) {
  const std::vector<ScheduledSet> s{{20, "servo", "current_limit", 4.0}, {10, "supervisor", "k0", 80.0},
                                    {20, "supervisor", "k0", 70.0}, {10, "supervisor", "k1", 1600.0},
                                    {20, "servo", "crossover_hz", 35.0}};
  const std::vector<ScheduledRequest> g = group_schedule(s);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0].sample, 10u);
  EXPECT_EQ(g[0].service, "supervisor");
  ASSERT_EQ(g[0].items.size(), 2u);
  EXPECT_EQ(g[0].items[1].name, "k1");
  EXPECT_EQ(g[1].service, "servo");
  ASSERT_EQ(g[1].items.size(), 2u);
  EXPECT_EQ(g[1].items[1].name, "crossover_hz");
  EXPECT_EQ(g[2].service, "supervisor");
}

}  // namespace
}  // namespace hdrive::tuning

namespace hdrive::tuning {
namespace {

TEST(TuningFormat, ShortestTextThatRoundTrips) {
  EXPECT_EQ(format_value(0.35), "0.35");
  EXPECT_EQ(format_value(2500.0), "2500");
  EXPECT_EQ(format_value(0.1 + 0.2), "0.30000000000000004");
  for (double v : {1.0 / 3.0, 1e-300, -7.25e12, 5e-4}) EXPECT_EQ(std::strtod(format_value(v).c_str(), nullptr), v);
}

}  // namespace
}  // namespace hdrive::tuning

// A per-process table (a controller plugin's tunables added to the supervisor's): the added
// parameters obey every per-pair rule by their own bounds, the base table's set rules still hold
// on the base's indices, a request is still all-or-nothing, and a parameter that cannot be one is
// refused when the table is built.
namespace hdrive::tuning {
namespace {

std::vector<ExtraParam> plugin_gains() {
  return {{"controller.k0", "1/s", 1.0, 1000.0, 100.0, "a plugin's k0"},
          {"controller.k1", "1/s^2", 1.0, 250000.0, 2500.0, "a plugin's k1"}};
}

TEST(ExtendedTable, AddsLiveRealParametersAfterTheBaseOnes) {
  const ExtendedTable x(supervisor_table(), plugin_gains());
  const ServiceTable& t = x.table();
  EXPECT_EQ(t.service, "supervisor");
  EXPECT_EQ(x.first_extra(), supervisor_param::count);
  ASSERT_EQ(t.params.size(), supervisor_param::count + 2);
  for (std::size_t i = 0; i < supervisor_param::count; ++i) EXPECT_EQ(t.params[i].name, supervisor_table().params[i].name);
  const ParamDecl& k0 = t.params[*t.find("controller.k0")];
  EXPECT_EQ(*t.find("controller.k0"), supervisor_param::count);
  EXPECT_EQ(k0.unit, "1/s");
  EXPECT_EQ(k0.min, 1.0);
  EXPECT_EQ(k0.max, 1000.0);
  EXPECT_EQ(k0.default_value, 100.0);
  EXPECT_EQ(k0.type, ValueType::real);
  EXPECT_EQ(k0.when, When::live);
  EXPECT_EQ(t.defaults()[supervisor_param::count + 1], 2500.0);
  // Valid while running (live), applied in full with the base's.
  ParamValues out;
  const std::vector<NamedValue> both{{"controller.k0", 60.0}, {"travel_limit", 0.3}};
  ASSERT_TRUE(validate(t, t.defaults(), both, rig_context(true), out).ok());
  EXPECT_EQ(out[supervisor_param::count], 60.0);
  EXPECT_EQ(out[supervisor_param::travel_limit], 0.3);
  const std::vector<Change> c = changes(t, t.defaults(), out);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[1].index, supervisor_param::count);
  EXPECT_EQ(c[1].old_value, 100.0);
  EXPECT_EQ(c[1].new_value, 60.0);
}

TEST(ExtendedTable, ItsParametersObeyTheRulesAndARefusalChangesNothing) {
  const ExtendedTable x(supervisor_table(), plugin_gains());
  const ServiceTable& t = x.table();
  expect_refused(t, {{"controller.k0", kNaN}}, Rule::not_finite, "controller.k0");
  expect_refused(t, {{"controller.k1", kInf}}, Rule::not_finite, "controller.k1");
  expect_refused(t, {{"controller.k0", 0.5}}, Rule::out_of_bounds, "controller.k0");      // the plugin's min, not 0
  expect_refused(t, {{"controller.k0", 1000.5}}, Rule::out_of_bounds, "controller.k0");
  expect_refused(t, {{"controller.kp", 1.0}}, Rule::unknown_name, "controller.kp");
  expect_refused(t, {{"controller.k0", 60.0}, {"controller.k0", 70.0}}, Rule::repeated_name, "controller.k0");
  // All or nothing: a good plugin value with a bad base one, and the base's set rule still checked.
  expect_refused(t, {{"controller.k0", 60.0}, {"k0", 0.0}}, Rule::not_hurwitz, "k0");
  expect_refused(t, {{"controller.k0", 60.0}, {"circle_radius", 0.1}}, Rule::not_while_running, "circle_radius",
                 rig_context(true));
  // An unknown name lists the added ones among the known.
  ParamValues out;
  const Verdict v = validate(t, t.defaults(), std::vector<NamedValue>{{"kp", 1.0}}, rig_context(), out);
  EXPECT_NE(v.detail.find("controller.k1"), std::string::npos) << v.detail;
}

TEST(ExtendedTable, RefusesParametersThatCannotBeOnes) {
  auto refused = [](std::vector<ExtraParam> extra, const std::string& why) {
    try {
      const ExtendedTable x(supervisor_table(), std::move(extra));
      ADD_FAILURE() << "accepted: " << why;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  refused({{"k0", "1/s", 1.0, 2.0, 1.0, ""}}, "has a parameter of that name already");
  refused({{"controller.k0", "", 1.0, 2.0, 1.0, ""}, {"controller.k0", "", 1.0, 2.0, 1.0, ""}}, "already");
  refused({{"controller.a b", "", 1.0, 2.0, 1.0, ""}}, "letters, digits");
  refused({{"", "", 1.0, 2.0, 1.0, ""}}, "letters, digits");
  refused({{"controller." + std::string(21, 'k'), "", 1.0, 2.0, 1.0, ""}}, "1 to 31");  // 32 characters
  refused({{"controller.k", std::string(32, 'm'), 1.0, 2.0, 1.0, ""}}, "unit");
  refused({{"controller.k", "", 2.0, 1.0, 1.5, ""}}, "min <= max");
  refused({{"controller.k", "", kNaN, 1.0, 0.5, ""}}, "not finite");
  refused({{"controller.k", "", 1.0, 2.0, 3.0, ""}}, "default 3 outside");
  std::vector<ExtraParam> many;
  for (std::size_t i = 0; i < kMaxParams - supervisor_param::count + 1; ++i) {
    many.push_back({"controller.k" + std::to_string(i), "", 0.0, 1.0, 0.0, ""});
  }
  refused(many, "more than 32");
  many.pop_back();  // exactly kMaxParams in all
  EXPECT_EQ(ExtendedTable(supervisor_table(), many).table().params.size(), kMaxParams);
  // 31 characters is the longest name the wire holds.
  EXPECT_EQ(ExtendedTable(supervisor_table(), {{"controller." + std::string(20, 'k'), "", 0.0, 1.0, 0.0, ""}})
                .table().params.back().name.size(), 31u);
}

}  // namespace
}  // namespace hdrive::tuning
