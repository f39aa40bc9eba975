// THE list of hdrive topics as the transport uses it: name, IDL type, QoS profile and writers of
// each, derived from idl/topics.table through the generated hdrive/signals/message_table.h
// (docs/topics.md is generated from the same: `hdrive topics --doc`). Adding a topic: a struct in
// idl/hdrive.idl and a row in idl/topics.table, nothing else.
//
// Message types are the C structs generated from idl/hdrive.idl (hdrive_msg_MeasuredState, ...):
// plain fixed-layout value types with bounded strings as char arrays. They are the application's
// message types for every backend; a Fast DDS backend converts them to its fastddsgen classes
// internally. Include hdrive/transport/messages.h for their definitions.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

#include "hdrive/signals/message_table.h"
#include "hdrive/transport/qos_profile.h"

// Forward declarations of the generated C structs (defined in the generated hdrive.h).
extern "C" {
#define HDRIVE_FORWARD(Name, topic, profile, logged, writers, rate, readers, doc) struct hdrive_msg_##Name;
HDRIVE_TOPICS(HDRIVE_FORWARD)
#undef HDRIVE_FORWARD
}

namespace hdrive::transport {

/// One topic: DDS topic name, registered type name (IDL scoped name, identical for Cyclone and
/// Fast DDS), QoS profile, and who may publish it: identities (service or tool names) separated
/// by spaces, "services" meaning every service. The DDS Security permissions documents are
/// generated from `writers` (security.h, docs/security.md). `logged`, `rate`, `readers` and `doc`
/// are the table's documentation of the topic (the logger follows `logged`: signals::is_logged).
struct TopicInfo {
  std::string_view name;
  std::string_view type_name;
  QosProfile profile;
  std::string_view writers;
  bool logged;
  std::string_view rate;
  std::string_view readers;
  std::string_view doc;
};

#define HDRIVE_TOPIC_INFO(Name, topic, profile, logged, writers, rate, readers, doc) \
  TopicInfo{topic, "hdrive::msg::" #Name, QosProfile::profile, writers, logged, rate, readers, doc},
inline constexpr std::array<TopicInfo, HDRIVE_TOPIC_COUNT> kTopics{{HDRIVE_TOPICS(HDRIVE_TOPIC_INFO)}};
#undef HDRIVE_TOPIC_INFO

namespace detail {
#define HDRIVE_TOPIC_ENUM(Name, topic, profile, logged, writers, rate, readers, doc) Name,
enum class TopicIndex : std::size_t { HDRIVE_TOPICS(HDRIVE_TOPIC_ENUM) };
#undef HDRIVE_TOPIC_ENUM
}  // namespace detail

/// Topic<T>::index is the row of message type T in kTopics; undefined for non-topic types.
template <class T>
struct Topic;
#define HDRIVE_TOPIC_ROW(Name, topic, profile, logged, writers, rate, readers, doc) \
  template <>                                                                       \
  struct Topic<hdrive_msg_##Name> {                                                 \
    static constexpr std::size_t index = static_cast<std::size_t>(detail::TopicIndex::Name); \
  };
HDRIVE_TOPICS(HDRIVE_TOPIC_ROW)
#undef HDRIVE_TOPIC_ROW

/// Name, type and profile of message type T.
template <class T>
constexpr const TopicInfo& topic_info() noexcept {
  return kTopics[Topic<T>::index];
}

}  // namespace hdrive::transport
