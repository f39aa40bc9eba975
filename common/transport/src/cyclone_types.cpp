// Descriptor table of the Cyclone backend, in the order of kTopics (topics.h).

#include <array>
#include <string_view>

#include "cyclone_detail.h"
#include "hdrive/transport/messages.h"

namespace hdrive::transport::detail {

namespace {

const std::array<const dds_topic_descriptor_t*, kTopics.size()> kDescriptors{{
    &hdrive_msg_MeasuredState_desc,
    &hdrive_msg_CurrentCommand_desc,
    &hdrive_msg_ServoSetpoint_desc,
    &hdrive_msg_ServoTelemetry_desc,
    &hdrive_msg_SupervisorTelemetry_desc,
    &hdrive_msg_PlantTruth_desc,
    &hdrive_msg_ServiceStatus_desc,
    &hdrive_msg_OperatorCommand_desc,
    &hdrive_msg_CommandAck_desc,
    &hdrive_msg_ParameterUpdate_desc,
    &hdrive_msg_Event_desc,
    &hdrive_msg_Telemetry_desc,
    &hdrive_msg_PlantSelection_desc,
    &hdrive_msg_LoggerProgress_desc,
    &hdrive_msg_ParameterRequest_desc,
    &hdrive_msg_ParameterAnswer_desc,
    &hdrive_msg_ParameterChange_desc,
}};

}  // namespace

const dds_topic_descriptor_t& descriptor(std::size_t topic_index) { return *kDescriptors.at(topic_index); }

}  // namespace hdrive::transport::detail
