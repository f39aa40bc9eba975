// Descriptor table of the Cyclone backend, in the order of kTopics (both from idl/topics.table).

#include <array>
#include <string_view>

#include "cyclone_detail.h"
#include "hdrive/transport/messages.h"

namespace hdrive::transport::detail {

namespace {

#define HDRIVE_DESCRIPTOR(Name, topic, profile, logged, writers, rate, readers, doc) &hdrive_msg_##Name##_desc,
const std::array<const dds_topic_descriptor_t*, kTopics.size()> kDescriptors{{HDRIVE_TOPICS(HDRIVE_DESCRIPTOR)}};
#undef HDRIVE_DESCRIPTOR

}  // namespace

const dds_topic_descriptor_t& descriptor(std::size_t topic_index) { return *kDescriptors.at(topic_index); }

}  // namespace hdrive::transport::detail
