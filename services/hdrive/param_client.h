// The client side of the parameter protocol (issue 13, docs/parameters.md): one request on
// hdrive/parameter_request, its answers from hdrive/parameter_answer. Used by `hdrive param` and
// by `hdrive dashboard` (its page's parameter panel and the Foxglove getParameters /
// setParameters), so every client goes through the services' same rules.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hdrive/service/endpoints.h"

namespace hdrive::tool {

struct ParamCall {
  signals::ParameterOp op = signals::ParameterOp::get;
  std::string service;
  std::vector<std::string> names;  ///< get, set: the parameters (get: none means all, as list)
  std::vector<double> values;      ///< set: one per name
  std::uint64_t at_sample = 0;     ///< set: before this measured sample; 0 the next boundary
  bool wait = true;                ///< set: answer once in force (false: once validated)
};

struct ParamOutcome {
  enum class Status { answered, refused, no_service, unanswered, bad_request };
  Status status = Status::unanswered;
  std::vector<signals::ParameterAnswer> answers;  ///< answered: by index
  signals::ParameterAnswer refusal{};             ///< refused: the service's refusal
  std::string error;                              ///< what went wrong, in words (all but answered)
};

class ParamClient {
 public:
  /// `who`: what the services log as who asked (hdrive/parameter_change), at most 31 characters.
  ParamClient(transport::Participant& participant, std::string who);

  /// Sends one request and waits up to `timeout` (for a matched service and for its answers).
  ParamOutcome call(const ParamCall& c, std::chrono::milliseconds timeout);

  /// The request for `c`, or the reason it cannot be one (a usage error: nothing is sent).
  [[nodiscard]] std::optional<std::string> build(const ParamCall& c, signals::ParameterRequest& out);

 private:
  service::Publisher<signals::ParameterRequest> requests_;
  service::Subscriber<signals::ParameterAnswer> answers_;
  std::string who_;
  std::uint32_t client_id_;
  std::uint64_t next_id_;
  bool matched_ = false;
};

/// "refused (out_of_bounds): k0: ..." (tuning::Verdict::message) for a refusal answer.
[[nodiscard]] std::string refusal_message(const signals::ParameterAnswer& refusal);

}  // namespace hdrive::tool
