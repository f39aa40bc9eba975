#include "hdrive/service/graph_wiring.h"

#include <algorithm>

namespace hdrive::service {

bool lists(const DeploymentConfig& d, const std::string& service) {
  return std::find(d.services.begin(), d.services.end(), service) != d.services.end();
}

std::int32_t measured_state_readers(const DeploymentConfig& d) {
  std::int32_t n = 0;
  for (const char* s : {"servo", "supervisor", "logger", "telemetry"}) n += lists(d, s) ? 1 : 0;
  return n;
}

}  // namespace hdrive::service
