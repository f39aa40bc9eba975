#pragma once
// Cyclone-backend internals shared by participant.cpp, writer.cpp and reader.cpp.

#include <dds/dds.h>
#include <dds/ddsc/dds_loan_api.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <string>

#include "hdrive/transport/qos_profile.h"

namespace hdrive::transport::detail {

/// The generated descriptor of kTopics[index]; its type name is checked against kTopics.
const dds_topic_descriptor_t& descriptor(std::size_t topic_index);

/// A new QoS object for `profile` (caller deletes with dds_delete_qos).
dds_qos_t* make_qos(QosProfile profile, const QosSettings& settings);

/// "what: dds_strretcode(rc)" for exceptions.
std::string dds_error(const char* what, dds_return_t rc);

inline dds_duration_t seconds_to_duration(double s) { return static_cast<dds_duration_t>(s * 1e9); }

/// Stores `value` into a listener-fed counter unless a listener has already written it.
template <class V>
void seed(std::atomic<V>& counter, V value) noexcept {
  V expected{};
  counter.compare_exchange_strong(expected, value, std::memory_order_relaxed);
}

/// True when `qos` carries USER_DATA equal to `token` (a non-empty iceoryx token).
bool has_user_data(const dds_qos_t* qos, const std::string& token);

inline dds_duration_t to_duration(std::chrono::nanoseconds d) { return static_cast<dds_duration_t>(d.count()); }

}  // namespace hdrive::transport::detail
