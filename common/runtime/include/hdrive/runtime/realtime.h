// Real-time settings of a process: scheduling policy and priority, CPU affinity, locked memory.
// Set from configuration; a refusal (no CAP_SYS_NICE, a CPU that does not exist) is reported as
// one warning line and the process carries on, as ros2_control's node does: a lab PC without RT
// rights still runs, slower, and says so. Which thread gets what: docs/deployment.md
// "Real-time settings" (the services' loop thread only, see common/service service_main.h).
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
/// Returns one problem per setting the OS refused; empty when everything took effect.
[[nodiscard]] std::vector<std::string> apply_realtime(const RealtimeConfig& config);

/// "fifo 80, cpus 1, mlockall" (what the configuration asks for); "other" for the defaults.
[[nodiscard]] std::string describe(const RealtimeConfig& config);

/// The one line a process prints when apply_realtime refused something ("" when nothing was):
/// what was asked, every problem, and that the process carries on.
[[nodiscard]] std::string refusal_line(const RealtimeConfig& config, const std::vector<std::string>& problems);

/// Puts the calling thread back to SCHED_OTHER (nice unchanged) if it is not; lowering needs no
/// privilege. Threads created afterwards by this thread inherit it.
void reset_to_normal_scheduling();

}  // namespace hdrive::runtime
