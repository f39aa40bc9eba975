#include "hdrive/service/param_server.h"

namespace hdrive::service {

std::vector<std::string> request_names(const signals::ParameterRequest& r) {
  std::vector<std::string> out;
  const std::string_view all = r.names.view();
  std::size_t start = 0;
  while (start < all.size()) {
    const std::size_t comma = std::min(all.find(',', start), all.size());
    if (comma > start) out.emplace_back(all.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

double request_value(const signals::ParameterRequest& r, std::size_t i) {
  const double values[kMaxRequestValues] = {r.value0, r.value1, r.value2, r.value3,
                                            r.value4, r.value5, r.value6, r.value7};
  return i < kMaxRequestValues ? values[i] : 0.0;
}

}  // namespace hdrive::service
