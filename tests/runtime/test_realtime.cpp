#include "hdrive/runtime/realtime.h"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace hdrive::runtime;

/// Whether the effective capability set holds capability bit `cap` (/proc/self/status CapEff),
/// read independently of the code under test.
bool has_capability(int cap) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("CapEff:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> cap) & 1u;
  }
  return false;
}
constexpr int kCapIpcLock = 14;
constexpr int kCapSysNice = 23;

/// The kernel lets this process use SCHED_FIFO at `priority`: CAP_SYS_NICE or an rtprio limit.
bool fifo_permitted(int priority) {
  rlimit rt{};
  return has_capability(kCapSysNice) || (getrlimit(RLIMIT_RTPRIO, &rt) == 0 && rt.rlim_cur >= static_cast<rlim_t>(priority));
}

/// Runs f on a fresh thread: settings applied there leave the test process's main thread alone.
void on_own_thread(const std::function<void()>& f) { std::thread(f).join(); }

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& w : v) s += w + "\n";
  return s;
}

TEST(Realtime, ValidationNamesTheProblem) {
  EXPECT_THROW(validate({SchedPolicy::fifo, 0, {}, false, {}}), std::invalid_argument);
  EXPECT_THROW(validate({SchedPolicy::rr, 100, {}, false, {}}), std::invalid_argument);
  EXPECT_THROW(validate({SchedPolicy::other, 5, {}, false, {}}), std::invalid_argument);
  EXPECT_THROW(validate({SchedPolicy::other, 0, {-1}, false, {}}), std::invalid_argument);
  EXPECT_NO_THROW(validate({SchedPolicy::fifo, 80, {0}, true, {}}));
  try {
    validate({SchedPolicy::fifo, 0, {}, false, {}});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1..99"), std::string::npos) << e.what();
  }
}

TEST(Realtime, ParsePolicy) {
  EXPECT_EQ(parse_policy("fifo"), SchedPolicy::fifo);
  EXPECT_EQ(parse_policy("rr"), SchedPolicy::rr);
  EXPECT_EQ(parse_policy("other"), SchedPolicy::other);
  EXPECT_THROW((void)parse_policy("FIFO"), std::invalid_argument);
}

TEST(Realtime, DefaultSettingsApplyWithoutWarnings) {
  EXPECT_TRUE(apply_realtime(RealtimeConfig{}).empty());
}

TEST(Realtime, FifoTakesEffectWhereItIsPermittedAndIsRefusedInWordsWhereNot) {
  const bool permitted = fifo_permitted(10);
  on_own_thread([&] {
    const auto problems = apply_realtime({SchedPolicy::fifo, 10, {}, false, {}});
    int policy = -1;
    sched_param param{};
    ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &param), 0);
    if (permitted) {
      EXPECT_TRUE(problems.empty()) << joined(problems);
      EXPECT_EQ(policy, SCHED_FIFO);
      EXPECT_EQ(sched_getscheduler(0), SCHED_FIFO);  // the calling thread (tid) as the kernel sees it
      EXPECT_EQ(param.sched_priority, 10);
    } else {
      ASSERT_EQ(problems.size(), 1u) << joined(problems);
      EXPECT_NE(problems[0].find("could not set scheduling policy fifo priority 10"), std::string::npos) << problems[0];
      EXPECT_NE(problems[0].find("CAP_SYS_NICE"), std::string::npos) << problems[0];
      EXPECT_EQ(policy, SCHED_OTHER);
    }
    // Back to normal: lowering needs no privilege.
    reset_to_normal_scheduling();
    EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
  });
}

TEST(Realtime, AffinityToAnAllowedCpuTakesEffect) {
  // Restricting one's own thread to a CPU it may already use needs no privilege: it must work.
  cpu_set_t allowed;
  ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof(allowed), &allowed), 0);
  int cpu = 0;
  while (!CPU_ISSET(cpu, &allowed)) ++cpu;
  on_own_thread([&] {
    const auto problems = apply_realtime({SchedPolicy::other, 0, {cpu}, false, {}});
    EXPECT_TRUE(problems.empty()) << joined(problems);
    cpu_set_t set;
    ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof(set), &set), 0);
    EXPECT_TRUE(CPU_ISSET(cpu, &set));
    EXPECT_EQ(CPU_COUNT(&set), 1);
  });
}

TEST(Realtime, LockstepCpusReplaceTheCpusInLockstepOnly) {
  RealtimeConfig rt{SchedPolicy::fifo, 70, {1}, true, {0}};
  const RealtimeConfig ls = for_lockstep(rt);
  EXPECT_EQ(ls.cpus, (std::vector<int>{0}));
  EXPECT_EQ(ls.priority, 70);
  EXPECT_TRUE(ls.lock_memory);
  rt.lockstep_cpus.clear();
  EXPECT_EQ(for_lockstep(rt).cpus, (std::vector<int>{1}));  // none given: the same CPUs
  rt.lockstep_cpus = {-1};
  EXPECT_THROW(validate(rt), std::invalid_argument);
}

TEST(Realtime, HousekeepingCpusAreEveryOnlineCpuButTheLoops) {
  EXPECT_EQ(housekeeping_cpus({1}, 2), (std::vector<int>{0}));
  EXPECT_EQ(housekeeping_cpus({2, 3}, 4), (std::vector<int>{0, 1}));
  EXPECT_TRUE(housekeeping_cpus({}, 4).empty());      // no loop CPU: nothing to keep apart
  EXPECT_TRUE(housekeeping_cpus({0}, 1).empty());     // one CPU: nothing left for the others
  EXPECT_EQ(housekeeping_cpus({5}, 2), (std::vector<int>{0, 1}));  // a loop CPU that is not online
}

TEST(Realtime, KeepingOffTheLoopCpuIsInheritedByThreadsStartedAfterwards) {
  // Needs a second CPU to keep apart; on one CPU there is nothing to test.
  if (sysconf(_SC_NPROCESSORS_ONLN) < 2) GTEST_SKIP() << "one CPU online";
  const int loop = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)) - 1;
  on_own_thread([&] {
    ASSERT_EQ(keep_off_loop_cpus({loop}), "");
    cpu_set_t child{};
    std::thread([&] { ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof(child), &child), 0); }).join();
    EXPECT_FALSE(CPU_ISSET(loop, &child));  // a middleware thread started now stays off the loop CPU
    EXPECT_TRUE(CPU_ISSET(0, &child));
    // The loop thread itself may still take the loop CPU.
    const auto problems = apply_realtime({SchedPolicy::other, 0, {loop}, false, {}});
    EXPECT_TRUE(problems.empty()) << joined(problems);
  });
}

TEST(Realtime, AffinityToACpuThatDoesNotExistIsRefusedInWords) {
  const int absent = CPU_SETSIZE - 1;  // no machine this runs on has 1024 CPUs
  on_own_thread([&] {
    cpu_set_t before;
    ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof(before), &before), 0);
    const auto problems = apply_realtime({SchedPolicy::other, 0, {absent}, false, {}});
    ASSERT_EQ(problems.size(), 1u) << joined(problems);
    EXPECT_NE(problems[0].find("could not set CPU affinity"), std::string::npos) << problems[0];
    cpu_set_t after;
    ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof(after), &after), 0);
    EXPECT_TRUE(CPU_EQUAL(&before, &after));  // refused means unchanged
  });
}

TEST(Realtime, LockMemoryTakesEffectWithCapIpcLockOrIsRefusedInWords) {
  const auto problems = apply_realtime({SchedPolicy::other, 0, {}, true, {}});
  std::ifstream status("/proc/self/status");
  std::string line;
  long locked_kb = -1;
  while (std::getline(status, line)) {
    if (line.rfind("VmLck:", 0) == 0) locked_kb = std::stol(line.substr(6));
  }
  if (has_capability(kCapIpcLock)) {
    EXPECT_TRUE(problems.empty()) << joined(problems);
  }
  if (problems.empty()) {
    EXPECT_GT(locked_kb, 0);
  } else {
    ASSERT_EQ(problems.size(), 1u) << joined(problems);
    EXPECT_NE(problems[0].find("could not lock memory (mlockall)"), std::string::npos) << problems[0];
  }
  munlockall();
}

TEST(Realtime, RefusalIsOneLineSayingWhatWasAskedAndWhy) {
  const RealtimeConfig config{SchedPolicy::fifo, 80, {1}, true, {}};
  EXPECT_EQ(describe(config), "fifo 80, cpus 1, mlockall");
  EXPECT_EQ(describe(RealtimeConfig{}), "other");
  EXPECT_EQ(refusal_line(config, {}), "");
  const std::string line = refusal_line(config, {"could not set scheduling policy fifo priority 80: EPERM", "could not lock memory"});
  EXPECT_EQ(line,
            "warning: real-time settings (fifo 80, cpus 1, mlockall) not all applied, carrying on without them: "
            "could not set scheduling policy fifo priority 80: EPERM; could not lock memory");
  EXPECT_EQ(line.find('\n'), std::string::npos);
}

}  // namespace
