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
  /// The loop thread's CPUs in lockstep (empty: `cpus`). A lockstep graph is a pipeline paced by
  /// its messages, not by a clock: a loop that works a sample ahead (the supervisor) overlaps
  /// with the others on a CPU of its own (docs/deployment.md "Real-time settings").
  std::vector<int> lockstep_cpus;
};

/// The settings for the loop thread of a graph in lockstep: `lockstep_cpus` replace `cpus`.
[[nodiscard]] RealtimeConfig for_lockstep(RealtimeConfig config);

/// Throws std::invalid_argument naming the field when the configuration is inconsistent
/// (priority out of range for the policy, negative CPU index).
void validate(const RealtimeConfig& config);

[[nodiscard]] SchedPolicy parse_policy(const std::string& text);  ///< "other"|"fifo"|"rr"
[[nodiscard]] const char* to_string(SchedPolicy policy);

/// Applies the settings to the calling thread (policy, affinity) and the process (mlockall).
/// Returns one problem per setting the OS refused; empty when everything took effect.
[[nodiscard]] std::vector<std::string> apply_realtime(const RealtimeConfig& config);

/// The CPUs for a process's other threads (middleware receive and timer threads, the status
/// reporter, the logger) when loop threads are pinned to `loop_cpus`: every one of `online_cpus`
/// but those. Empty (no change) when no loop CPU is given or nothing would be left.
[[nodiscard]] std::vector<int> housekeeping_cpus(const std::vector<int>& loop_cpus, int online_cpus);

/// Pins the calling thread to housekeeping_cpus(loop_cpus) of this machine; threads it creates
/// afterwards inherit that, so call it before the middleware starts its threads. The loop thread
/// then takes its own CPUs with apply_realtime. Why: under the kernel's non-preemptive model a
/// normal thread inside a system call delays a real-time wake-up on its CPU until it leaves the
/// kernel (docs/performance.md). Returns the problem, or "" when applied or nothing to do.
[[nodiscard]] std::string keep_off_loop_cpus(const std::vector<int>& loop_cpus);

/// "fifo 80, cpus 1, mlockall" (what the configuration asks for); "other" for the defaults.
[[nodiscard]] std::string describe(const RealtimeConfig& config);

/// The one line a process prints when apply_realtime refused something ("" when nothing was):
/// what was asked, every problem, and that the process carries on.
[[nodiscard]] std::string refusal_line(const RealtimeConfig& config, const std::vector<std::string>& problems);

/// Puts the calling thread back to SCHED_OTHER (nice unchanged) if it is not; lowering needs no
/// privilege. Threads created afterwards by this thread inherit it.
void reset_to_normal_scheduling();

}  // namespace hdrive::runtime
