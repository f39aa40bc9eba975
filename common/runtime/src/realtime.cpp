#include "hdrive/runtime/realtime.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hdrive::runtime {

SchedPolicy parse_policy(const std::string& text) {
  if (text == "other") return SchedPolicy::other;
  if (text == "fifo") return SchedPolicy::fifo;
  if (text == "rr") return SchedPolicy::rr;
  throw std::invalid_argument("scheduling policy '" + text + "' is not one of other, fifo, rr");
}

const char* to_string(SchedPolicy policy) {
  switch (policy) {
    case SchedPolicy::fifo: return "fifo";
    case SchedPolicy::rr: return "rr";
    case SchedPolicy::other: break;
  }
  return "other";
}

void validate(const RealtimeConfig& config) {
  if (config.policy == SchedPolicy::other && config.priority != 0) {
    throw std::invalid_argument("priority must be 0 for policy 'other', got " +
                                std::to_string(config.priority));
  }
  if (config.policy != SchedPolicy::other && (config.priority < 1 || config.priority > 99)) {
    throw std::invalid_argument("priority must be in 1..99 for policy '" +
                                std::string(to_string(config.policy)) + "', got " +
                                std::to_string(config.priority));
  }
  for (const auto* list : {&config.cpus, &config.lockstep_cpus}) {
    for (int cpu : *list) {
      if (cpu < 0 || cpu >= CPU_SETSIZE) {
        throw std::invalid_argument("cpu index " + std::to_string(cpu) + " is out of range");
      }
    }
  }
}

RealtimeConfig for_lockstep(RealtimeConfig config) {
  if (!config.lockstep_cpus.empty()) config.cpus = config.lockstep_cpus;
  return config;
}

std::vector<std::string> apply_realtime(const RealtimeConfig& config) {
  validate(config);
  std::vector<std::string> warnings;
  if (config.policy != SchedPolicy::other) {
    sched_param param{};
    param.sched_priority = config.priority;
    const int policy = config.policy == SchedPolicy::fifo ? SCHED_FIFO : SCHED_RR;
    if (const int err = pthread_setschedparam(pthread_self(), policy, &param); err != 0) {
      warnings.push_back(std::string("could not set scheduling policy ") + to_string(config.policy) +
                         " priority " + std::to_string(config.priority) + ": " + std::strerror(err) +
                         " (needs root or CAP_SYS_NICE / an rtprio limit)");
    }
  }
  if (!config.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int cpu : config.cpus) CPU_SET(cpu, &set);
    if (const int err = pthread_setaffinity_np(pthread_self(), sizeof(set), &set); err != 0) {
      warnings.push_back(std::string("could not set CPU affinity: ") + std::strerror(err));
    }
  }
  if (config.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    warnings.push_back(std::string("could not lock memory (mlockall): ") + std::strerror(errno) +
                       " (raise the memlock limit or run with CAP_IPC_LOCK)");
  }
  return warnings;
}

std::vector<int> housekeeping_cpus(const std::vector<int>& loop_cpus, int online_cpus) {
  if (loop_cpus.empty()) return {};
  std::vector<int> rest;
  for (int cpu = 0; cpu < online_cpus; ++cpu) {
    if (std::find(loop_cpus.begin(), loop_cpus.end(), cpu) == loop_cpus.end()) rest.push_back(cpu);
  }
  return rest;
}

std::string keep_off_loop_cpus(const std::vector<int>& loop_cpus) {
  const std::vector<int> rest = housekeeping_cpus(loop_cpus, static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)));
  if (rest.empty()) return "";
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int cpu : rest) CPU_SET(cpu, &set);
  if (const int err = pthread_setaffinity_np(pthread_self(), sizeof(set), &set); err != 0) {
    return std::string("could not keep the middleware's threads off the loop CPUs: ") + std::strerror(err);
  }
  return "";
}

std::string describe(const RealtimeConfig& config) {
  std::string out = to_string(config.policy);
  if (config.policy != SchedPolicy::other) out += " " + std::to_string(config.priority);
  if (!config.cpus.empty()) {
    out += ", cpus";
    for (std::size_t k = 0; k < config.cpus.size(); ++k) out += (k == 0 ? " " : ",") + std::to_string(config.cpus[k]);
  }
  if (config.lock_memory) out += ", mlockall";
  return out;
}

std::string refusal_line(const RealtimeConfig& config, const std::vector<std::string>& problems) {
  if (problems.empty()) return "";
  std::string line = "warning: real-time settings (" + describe(config) + ") not all applied, carrying on without them: ";
  for (std::size_t k = 0; k < problems.size(); ++k) line += (k == 0 ? "" : "; ") + problems[k];
  return line;
}

void reset_to_normal_scheduling() {
  int policy = SCHED_OTHER;
  sched_param param{};
  if (pthread_getschedparam(pthread_self(), &policy, &param) == 0 && policy == SCHED_OTHER) return;
  param.sched_priority = 0;
  (void)pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
}

}  // namespace hdrive::runtime
