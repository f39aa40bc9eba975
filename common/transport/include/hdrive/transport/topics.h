#pragma once
// THE list of hdrive topics: name, IDL type and QoS profile of each (docs/topics.md).
// Adding a topic: add the IDL type, a row in kTopics, a Topic<> specialization below and the
// descriptor row in src/cyclone_types.cpp (checked against kTopics at start-up).
//
// Message types are the C structs generated from idl/hdrive.idl (hdrive_msg_MeasuredState, ...):
// plain fixed-layout value types with bounded strings as char arrays. They are the application's
// message types for every backend; a Fast DDS backend converts them to its fastddsgen classes
// internally. Include hdrive/transport/messages.h for their definitions.

#include <array>
#include <cstddef>
#include <string_view>

#include "hdrive/transport/qos_profile.h"

// Forward declarations of the generated C structs (defined in the generated hdrive.h).
extern "C" {
struct hdrive_msg_MeasuredState;
struct hdrive_msg_CurrentCommand;
struct hdrive_msg_ServoSetpoint;
struct hdrive_msg_ServoTelemetry;
struct hdrive_msg_SupervisorTelemetry;
struct hdrive_msg_PlantTruth;
struct hdrive_msg_ServiceStatus;
struct hdrive_msg_OperatorCommand;
struct hdrive_msg_CommandAck;
struct hdrive_msg_ParameterUpdate;
struct hdrive_msg_Event;
struct hdrive_msg_Telemetry;
struct hdrive_msg_PlantSelection;
struct hdrive_msg_LoggerProgress;
struct hdrive_msg_ParameterRequest;
struct hdrive_msg_ParameterAnswer;
struct hdrive_msg_ParameterChange;
}

namespace hdrive::transport {

/// One topic: DDS topic name, registered type name (IDL scoped name, identical for Cyclone and
/// Fast DDS), QoS profile, and who may publish it: identities (service or tool names) separated
/// by spaces, "services" meaning every service. The DDS Security permissions documents are
/// generated from `writers` (security.h, docs/security.md).
struct TopicInfo {
  std::string_view name;
  std::string_view type_name;
  QosProfile profile;
  std::string_view writers;
};

inline constexpr std::array<TopicInfo, 17> kTopics{{
    {"hdrive/measured_state", "hdrive::msg::MeasuredState", QosProfile::fast_path, "sim bridge"},
    {"hdrive/current_command", "hdrive::msg::CurrentCommand", QosProfile::fast_path, "servo"},
    {"hdrive/servo_setpoint", "hdrive::msg::ServoSetpoint", QosProfile::fast_path, "supervisor"},
    {"hdrive/servo_telemetry", "hdrive::msg::ServoTelemetry", QosProfile::fast_path, "servo"},
    {"hdrive/supervisor_telemetry", "hdrive::msg::SupervisorTelemetry", QosProfile::fast_path, "supervisor"},
    {"hdrive/plant_truth", "hdrive::msg::PlantTruth", QosProfile::fast_path, "sim"},
    {"hdrive/status", "hdrive::msg::ServiceStatus", QosProfile::supervision, "services"},
    {"hdrive/operator_command", "hdrive::msg::OperatorCommand", QosProfile::command, "operator"},
    {"hdrive/command_ack", "hdrive::msg::CommandAck", QosProfile::command, "supervisor"},
    {"hdrive/parameter_update", "hdrive::msg::ParameterUpdate", QosProfile::command, "operator"},
    {"hdrive/event", "hdrive::msg::Event", QosProfile::command, "services"},
    {"hdrive/telemetry", "hdrive::msg::Telemetry", QosProfile::telemetry, "telemetry"},
    {"hdrive/plant_selection", "hdrive::msg::PlantSelection", QosProfile::supervision, "supervisor"},
    {"hdrive/logger_progress", "hdrive::msg::LoggerProgress", QosProfile::supervision, "logger"},
    {"hdrive/parameter_request", "hdrive::msg::ParameterRequest", QosProfile::command, "operator"},
    {"hdrive/parameter_answer", "hdrive::msg::ParameterAnswer", QosProfile::command, "services"},
    {"hdrive/parameter_change", "hdrive::msg::ParameterChange", QosProfile::command, "services"},
}};

/// Topic<T>::index is the row of message type T in kTopics; undefined for non-topic types.
template <class T>
struct Topic;
template <> struct Topic<hdrive_msg_MeasuredState> { static constexpr std::size_t index = 0; };
template <> struct Topic<hdrive_msg_CurrentCommand> { static constexpr std::size_t index = 1; };
template <> struct Topic<hdrive_msg_ServoSetpoint> { static constexpr std::size_t index = 2; };
template <> struct Topic<hdrive_msg_ServoTelemetry> { static constexpr std::size_t index = 3; };
template <> struct Topic<hdrive_msg_SupervisorTelemetry> { static constexpr std::size_t index = 4; };
template <> struct Topic<hdrive_msg_PlantTruth> { static constexpr std::size_t index = 5; };
template <> struct Topic<hdrive_msg_ServiceStatus> { static constexpr std::size_t index = 6; };
template <> struct Topic<hdrive_msg_OperatorCommand> { static constexpr std::size_t index = 7; };
template <> struct Topic<hdrive_msg_CommandAck> { static constexpr std::size_t index = 8; };
template <> struct Topic<hdrive_msg_ParameterUpdate> { static constexpr std::size_t index = 9; };
template <> struct Topic<hdrive_msg_Event> { static constexpr std::size_t index = 10; };
template <> struct Topic<hdrive_msg_Telemetry> { static constexpr std::size_t index = 11; };
template <> struct Topic<hdrive_msg_PlantSelection> { static constexpr std::size_t index = 12; };
template <> struct Topic<hdrive_msg_LoggerProgress> { static constexpr std::size_t index = 13; };
template <> struct Topic<hdrive_msg_ParameterRequest> { static constexpr std::size_t index = 14; };
template <> struct Topic<hdrive_msg_ParameterAnswer> { static constexpr std::size_t index = 15; };
template <> struct Topic<hdrive_msg_ParameterChange> { static constexpr std::size_t index = 16; };

/// Name, type and profile of message type T.
template <class T>
constexpr const TopicInfo& topic_info() noexcept {
  return kTopics[Topic<T>::index];
}

}  // namespace hdrive::transport
