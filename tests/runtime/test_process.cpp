// Starting programs (process.h): exit codes, signals, captured output, environment, process
// group and the in-child hook, each seen from the child itself.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <string>

#include "hdrive/runtime/process.h"

namespace hdrive::runtime {
namespace {

TEST(Process, ExitCodeAndOutput) {
  std::string out;
  const ExitStatus s = run({"/bin/sh", "-c", "echo to-out; echo to-err >&2; exit 3"}, &out);
  EXPECT_TRUE(s.exited);
  EXPECT_EQ(s.code, 3);
  EXPECT_FALSE(s.success());
  EXPECT_EQ(out, "to-out\nto-err\n");
  EXPECT_EQ(describe(s), "exit code 3");
  EXPECT_TRUE(run({"true"}).success()) << "a name without '/' is searched on PATH";
}

TEST(Process, KilledBySignal) {
  const ExitStatus s = run({"/bin/sh", "-c", "kill -9 $$"});
  EXPECT_FALSE(s.exited);
  EXPECT_EQ(s.signal, SIGKILL);
  EXPECT_EQ(describe(s), std::string("killed by signal ") + strsignal(SIGKILL));
}

TEST(Process, MissingProgramExits127SayingWhy) {
  std::string out;
  const ExitStatus s = run({"/nonexistent/hdrive-no-such-program"}, &out);
  EXPECT_EQ(s.code, 127);
  EXPECT_NE(out.find("cannot run /nonexistent/hdrive-no-such-program"), std::string::npos) << out;
  EXPECT_THROW(run({}), std::runtime_error);
}

TEST(Process, EnvironmentGroupAndHook) {
  SpawnOptions o;
  o.capture = true;
  o.own_process_group = true;
  o.env = {"HDRIVE_PROCESS_TEST=seen"};
  o.in_child = [] { (void)nice(1); };  // visible to the child as its niceness
  const Spawned s = spawn({"/bin/sh", "-c", "echo $HDRIVE_PROCESS_TEST $(ps -o pgid= -p $$) $$ $(nice)"}, o);
  std::string out;
  char buf[256];
  for (ssize_t n; (n = read(s.out_fd, buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  close(s.out_fd);
  EXPECT_TRUE(wait_for(s.pid).success());
  char var[32] = {};
  int pgid = 0, pid = 0, niceness = -100;
  ASSERT_EQ(std::sscanf(out.c_str(), "%31s %d %d %d", var, &pgid, &pid, &niceness), 4) << out;
  EXPECT_STREQ(var, "seen");
  EXPECT_EQ(pgid, pid) << "its own process group";
  EXPECT_EQ(niceness, nice(0) + 1) << "the hook ran in the child";
  EXPECT_EQ(std::getenv("HDRIVE_PROCESS_TEST"), nullptr) << "the parent's environment is untouched";
}

}  // namespace
}  // namespace hdrive::runtime
