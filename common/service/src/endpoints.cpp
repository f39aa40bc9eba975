// The fast-path report of an endpoint (endpoints.h).

#include "hdrive/service/endpoints.h"

#include <cstdio>
#include <fstream>
#include <string>

namespace hdrive::service {

namespace {

std::string program() {
  std::string comm;
  std::ifstream("/proc/self/comm") >> comm;
  return comm;
}

}  // namespace

void report_fast_path(std::string_view topic, const transport::WriterStatus& s) {
  std::fprintf(stderr, "%s: fast path: %.*s writer: %llu samples over iceoryx, %llu over DDS, %d loans outstanding\n",
               program().c_str(), static_cast<int>(topic.size()), topic.data(), static_cast<unsigned long long>(s.iox_samples),
               static_cast<unsigned long long>(s.dds_samples), s.loans_outstanding);
}

void report_fast_path(std::string_view topic, const transport::ReaderStatus& s) {
  std::fprintf(stderr, "%s: fast path: %.*s reader: %llu samples over iceoryx, %llu over DDS, %llu DDS copies dropped\n",
               program().c_str(), static_cast<int>(topic.size()), topic.data(), static_cast<unsigned long long>(s.iox_samples),
               static_cast<unsigned long long>(s.dds_samples), static_cast<unsigned long long>(s.dds_local_dropped));
}

}  // namespace hdrive::service
