// Enumerations of idl/hdrive.idl, with the same order (and so the same wire values).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace hdrive::signals {

enum class PlantSource : std::int32_t { none, sim, hardware };
enum class Lifecycle : std::int32_t { unconfigured, inactive, active, fault, finalized };
enum class SupervisorState : std::int32_t { idle, hold, running, fault };
enum class CommandKind : std::int32_t { enable, disable, hold, start, stop, estop, reset, select_plant };
enum class Severity : std::int32_t { info, warning, error, fatal };
enum class ParameterOp : std::int32_t { list, get, set };

/// The names every tool shows and parses, by wire value (one place: the dashboard gets these in
/// its hello message, the log tools and `hdrive status` print them).
inline constexpr const char* kPlantSourceNames[] = {"none", "sim", "hardware"};
inline constexpr const char* kLifecycleNames[] = {"unconfigured", "inactive", "active", "fault", "finalized"};
inline constexpr const char* kSupervisorStateNames[] = {"idle", "hold", "running", "fault"};
inline constexpr const char* kCommandKindNames[] = {"enable", "disable", "hold", "start", "stop", "estop", "reset", "select-plant"};
inline constexpr const char* kSeverityNames[] = {"info", "warning", "error", "fatal"};
inline constexpr const char* kParameterOpNames[] = {"list", "get", "set"};

template <typename E> struct EnumNames;
template <> struct EnumNames<PlantSource> { static constexpr std::span<const char* const> names{kPlantSourceNames}; };
template <> struct EnumNames<Lifecycle> { static constexpr std::span<const char* const> names{kLifecycleNames}; };
template <> struct EnumNames<SupervisorState> { static constexpr std::span<const char* const> names{kSupervisorStateNames}; };
template <> struct EnumNames<CommandKind> { static constexpr std::span<const char* const> names{kCommandKindNames}; };
template <> struct EnumNames<Severity> { static constexpr std::span<const char* const> names{kSeverityNames}; };
template <> struct EnumNames<ParameterOp> { static constexpr std::span<const char* const> names{kParameterOpNames}; };

/// True when `value` is one of E's enumerators: a foreign writer can put any 32-bit value on the
/// wire in an enum's place (signals/valid_enums.h).
template <typename E>
[[nodiscard]] constexpr bool in_range(E value) noexcept {
  return static_cast<std::size_t>(value) < EnumNames<E>::names.size();  // negative values wrap far out of range
}

/// The value's name, "unknown" for a value outside the enumeration (a wire value no IDL names).
template <typename E>
[[nodiscard]] constexpr const char* name_of(E value) {
  return in_range(value) ? EnumNames<E>::names[static_cast<std::size_t>(value)] : "unknown";
}

/// The value named `name`, nullopt for another name.
template <typename E>
[[nodiscard]] constexpr std::optional<E> enum_from_name(std::string_view name) {
  for (std::size_t i = 0; i < EnumNames<E>::names.size(); ++i) {
    if (name == EnumNames<E>::names[i]) return static_cast<E>(i);
  }
  return std::nullopt;
}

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
