#include "hdrive/nodes/tuning_schedule.h"

#include <stdexcept>
#include <string>

namespace hdrive::nodes {
namespace {

[[noreturn]] void refuse(const tuning::ScheduledRequest& r, const tuning::Verdict& v) {
  throw std::invalid_argument("change at sample " + std::to_string(r.sample) + " for " + r.service + " " + v.message());
}

}  // namespace

std::vector<ScheduledTuning<ServoTuning>> prepare_servo_schedule(const ServoNodeConfig& config,
                                                                 double hardware_current_limit,
                                                                 std::span<const tuning::ScheduledRequest> schedule) {
  std::vector<ScheduledTuning<ServoTuning>> out;
  tuning::ParamValues in_force = servo_params(config);
  const tuning::Context context = servo_context(config, hardware_current_limit);
  for (const tuning::ScheduledRequest& r : schedule) {
    if (r.service != tuning::servo_table().service) continue;
    ScheduledTuning<ServoTuning> s{r.sample, {}};
    if (const tuning::Verdict v = prepare_servo_tuning(config, in_force, r.items, context, s.tuning); !v.ok()) refuse(r, v);
    in_force = s.tuning.values;
    out.push_back(s);
  }
  return out;
}

std::vector<ScheduledTuning<SupervisorTuning>> prepare_supervisor_schedule(
    const SupervisorParams& params, double sample_period, std::span<const tuning::ScheduledRequest> schedule) {
  std::vector<ScheduledTuning<SupervisorTuning>> out;
  tuning::ParamValues in_force = params.initial();
  tuning::Context context;
  context.running = true;
  context.sample_period = sample_period;
  for (const tuning::ScheduledRequest& r : schedule) {
    if (r.service != tuning::supervisor_table().service) continue;
    ScheduledTuning<SupervisorTuning> s{r.sample, {}};
    if (const tuning::Verdict v = prepare_supervisor_tuning(params, in_force, r.items, context, s.tuning); !v.ok()) refuse(r, v);
    in_force = s.tuning.values;
    out.push_back(s);
  }
  return out;
}

std::size_t change_messages(const tuning::ServiceTable& table, const tuning::Applied& applied, std::string_view who,
                            std::array<signals::ParameterChange, tuning::kMaxParams>& out) noexcept {
  if (applied.rule != tuning::Rule::ok) return 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < table.params.size(); ++i) {
    if (applied.before[i] == applied.after[i]) continue;
    signals::ParameterChange& c = out[n++];
    c.t = applied.t;
    c.sample = applied.sample;
    c.service.assign(table.service);
    c.name.assign(table.params[i].name);
    c.old_value = applied.before[i];
    c.new_value = applied.after[i];
    c.who.assign(who);
  }
  return n;
}

}  // namespace hdrive::nodes
