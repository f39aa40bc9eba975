#include "param_client.h"

#include <unistd.h>

#include <cstdio>
#include <map>

#include "hdrive/tuning/params.h"
#include "operator_client.h"

namespace hdrive::tool {

using namespace std::chrono;

namespace {
std::string seconds_text(milliseconds t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", static_cast<double>(t.count()) / 1000.0);
  return buf;
}
}  // namespace

ParamClient::ParamClient(transport::Participant& participant, std::string who)
    : requests_(participant),
      answers_(participant),
      who_(std::move(who)),
      client_id_(static_cast<std::uint32_t>(getpid())),
      next_id_(static_cast<std::uint64_t>(steady_clock::now().time_since_epoch().count())) {}

std::optional<std::string> ParamClient::build(const ParamCall& c, signals::ParameterRequest& req) {
  const tuning::ServiceTable* table = tuning::table_for(c.service);
  if (table == nullptr) return "unknown service '" + c.service + "' (supervisor, servo, telemetry)";
  req = {};
  req.client_id = client_id_;
  req.client.assign(who_);
  req.service.assign(c.service);
  req.op = c.op;
  req.at_sample = c.at_sample;
  if (c.op == signals::ParameterOp::set) {
    if (c.names.empty() || c.names.size() > 8 || c.values.size() != c.names.size()) return "a set names 1 to 8 parameters, each with a value";
    double* values[] = {&req.value0, &req.value1, &req.value2, &req.value3, &req.value4, &req.value5, &req.value6, &req.value7};
    for (std::size_t i = 0; i < c.values.size(); ++i) *values[i] = c.values[i];
  }
  std::string names;
  if (c.op != signals::ParameterOp::list) {
    for (const std::string& n : c.names) names += (names.empty() ? "" : ",") + n;
  }
  if (names.size() > 255) return "the names are longer than a request holds (255 characters)";
  req.names.assign(names);
  return std::nullopt;
}

ParamOutcome ParamClient::call(const ParamCall& c, milliseconds timeout) {
  ParamOutcome out;
  signals::ParameterRequest req;
  if (const auto why = build(c, req)) {
    out.status = ParamOutcome::Status::bad_request;
    out.error = *why;
    return out;
  }
  req.request_id = ++next_id_;
  const auto deadline = steady_clock::now() + timeout;
  // Once matched, later calls need not wait again (a long-lived client: the dashboard).
  if (!matched_ || requests_.writer().status().matched_readers < 1) {
    matched_ = wait_matched_stable(requests_, answers_, deadline);
    if (!matched_) {
      out.status = ParamOutcome::Status::no_service;
      out.error = "no service answered within " + seconds_text(timeout) + " (is the graph running?)";
      return out;
    }
  }
  if (!requests_.publish(req)) {
    out.status = ParamOutcome::Status::unanswered;
    out.error = "the request could not be sent";
    return out;
  }
  // A list (or a get of all) is answered with every parameter the service has, a controller
  // plugin's tunables included: each answer says how many (count).
  const bool all = c.op != signals::ParameterOp::set && (c.op == signals::ParameterOp::list || c.names.empty());
  std::size_t expected = all ? tuning::table_for(c.service)->params.size() : c.names.size();
  // list, get and set with wait: the answers whose value is in force; set: the validated ones.
  const bool want_in_force = c.op != signals::ParameterOp::set || c.wait;
  std::map<std::uint32_t, signals::ParameterAnswer> got;
  while (got.size() < expected && steady_clock::now() < deadline) {
    if (!answers_.wait(duration_cast<nanoseconds>(deadline - steady_clock::now()))) continue;
    bool refused = false;
    answers_.take_each([&](const signals::ParameterAnswer& a) {
      if (a.request_id != req.request_id || a.client_id != req.client_id || a.service.view() != c.service) return;
      if (!a.accepted) {
        refused = true;
        out.refusal = a;
      } else if (a.in_force == want_in_force) {
        got[a.index] = a;
        if (all) expected = a.count;
      }
    });
    if (refused) {
      out.status = ParamOutcome::Status::refused;
      out.error = refusal_message(out.refusal);
      return out;
    }
  }
  for (auto& [index, a] : got) out.answers.push_back(a);
  if (got.size() < expected) {
    out.status = ParamOutcome::Status::unanswered;
    out.error = std::to_string(got.size()) + " of " + std::to_string(expected) + " answers from " + c.service + " within " + seconds_text(timeout);
    return out;
  }
  out.status = ParamOutcome::Status::answered;
  return out;
}

std::string refusal_message(const signals::ParameterAnswer& a) {
  const std::string name(a.name.view());
  return "refused (" + std::string(a.rule.view()) + "): " + name + (name.empty() ? "" : ": ") + std::string(a.detail.view());
}

}  // namespace hdrive::tool
