// Real-time settings of a process: scheduling policy and priority, CPU affinity, locked memory.
// Set from configuration; a refusal (no CAP_SYS_NICE, a CPU that does not exist) is reported as a
// warning and the process carries on, as ros2_control's node does: a lab PC without RT rights
// still runs, slower, and says so.
#pragma once

#include <string>
#include <vector>

namespace hdrive::runtime {

enum class SchedPolicy { other, fifo, rr };

struct RealtimeConfig {
  SchedPolicy policy = SchedPolicy::other;
  int priority = 0;           ///< 1..99 for fifo/rr, 0 for other
  std::vector<int> cpus;      ///< empty: no affinity change
  bool lock_memory = false;   ///< mlockall(MCL_CURRENT | MCL_FUTURE)
};

/// Throws std::invalid_argument naming the field when the configuration is inconsistent
/// (priority out of range for the policy, negative CPU index).
void validate(const RealtimeConfig& config);

[[nodiscard]] SchedPolicy parse_policy(const std::string& text);  ///< "other"|"fifo"|"rr"
[[nodiscard]] const char* to_string(SchedPolicy policy);

/// Applies the settings to the calling thread (policy, affinity) and the process (mlockall).
/// Returns one warning per setting the OS refused; empty when everything took effect.
[[nodiscard]] std::vector<std::string> apply_realtime(const RealtimeConfig& config);

}  // namespace hdrive::runtime
