// Enumerations of idl/hdrive.idl, with the same order (and so the same wire values).
#pragma once

#include <cstdint>

namespace hdrive::signals {

enum class PlantSource : std::int32_t { none, sim, hardware };
enum class Lifecycle : std::int32_t { unconfigured, inactive, active, fault, finalized };
enum class SupervisorState : std::int32_t { idle, hold, running, fault };
enum class CommandKind : std::int32_t { enable, disable, hold, start, stop, estop, reset, select_plant };
enum class Severity : std::int32_t { info, warning, error, fatal };
enum class ParameterOp : std::int32_t { list, get, set };

/// Bits of MeasuredState::flags (FLAG_* in the IDL).
namespace flags {
inline constexpr std::uint32_t amp_enabled = 1;
inline constexpr std::uint32_t amp_fault = 2;
inline constexpr std::uint32_t limit_switch = 4;
inline constexpr std::uint32_t watchdog = 8;
inline constexpr std::uint32_t inactive = 16;
inline constexpr std::uint32_t foreign_command = 32;  ///< command gate tripped (service/command_intake.h)
}  // namespace flags

/// Bits of ServoTelemetry::status.
namespace servo_status {
inline constexpr std::uint32_t saturated = 1;
inline constexpr std::uint32_t invalid_input = 2;
inline constexpr std::uint32_t stale_sample = 4;
inline constexpr std::uint32_t holding = 8;
}  // namespace servo_status

}  // namespace hdrive::signals
