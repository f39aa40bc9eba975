// LoopHeartbeat in-process: the notifier thread stays alive while the "loop" (this test) stops
// beating, which is the hung-loop case SIGSTOP cannot show. The socket is a unix datagram
// socket the test binds, as systemd's NOTIFY_SOCKET would be.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "hdrive/service/sd_notify.h"

namespace hdrive::service {
namespace {

using namespace std::chrono;

class NotifySocket {
 public:
  NotifySocket() {
    path_ = "/tmp/hdrive-sdnotify-" + std::to_string(getpid()) + ".sock";
    unlink(path_.c_str());
    fd_ = socket(AF_UNIX, SOCK_DGRAM, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    path_.copy(a.sun_path, sizeof a.sun_path - 1);
    EXPECT_EQ(bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    timeval tv{0, 20000};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  ~NotifySocket() {
    close(fd_);
    unlink(path_.c_str());
  }
  const std::string& path() const { return path_; }
  /// Messages received during `d`.
  std::vector<std::string> receive(milliseconds d) const {
    std::vector<std::string> out;
    const auto end = steady_clock::now() + d;
    char buf[512];
    while (steady_clock::now() < end) {
      const ssize_t n = recv(fd_, buf, sizeof buf, 0);
      if (n > 0) out.emplace_back(buf, static_cast<std::size_t>(n));
    }
    return out;
  }

 private:
  std::string path_;
  int fd_ = -1;
};

long count(const std::vector<std::string>& v, const std::string& m) { return std::count(v.begin(), v.end(), m); }

TEST(LoopHeartbeat, WithoutNotifySocketNothingRuns) {
  unsetenv("NOTIFY_SOCKET");
  LoopHeartbeat h;
  h.beat();
  EXPECT_FALSE(h.active());
  EXPECT_FALSE(sd_notify_message("READY=1"));
}

TEST(LoopHeartbeat, ReadyAfterFirstBeatPingsOnlyWhileBeating) {
  NotifySocket s;
  setenv("NOTIFY_SOCKET", s.path().c_str(), 1);
  setenv("WATCHDOG_USEC", "200000", 1);  // pings every 100 ms while the loop progresses
  unsetenv("WATCHDOG_PID");
  EXPECT_EQ(sd_watchdog_interval(), microseconds(200000));
  LoopHeartbeat h;
  ASSERT_TRUE(h.active());
  // No beat yet: the loop has not started, so neither READY nor WATCHDOG.
  EXPECT_TRUE(s.receive(milliseconds(400)).empty());

  std::atomic<bool> beating{true};
  std::thread loop([&] {
    while (beating) {
      h.beat();
      std::this_thread::sleep_for(milliseconds(1));
    }
  });
  const auto running = s.receive(milliseconds(1000));
  ASSERT_FALSE(running.empty());
  EXPECT_EQ(running.front(), "READY=1");
  EXPECT_EQ(count(running, "READY=1"), 1);
  EXPECT_GE(count(running, "WATCHDOG=1"), 3);

  beating = false;  // the loop hangs; the notifier thread is still alive
  loop.join();
  (void)s.receive(milliseconds(150));  // a ping decided just before the hang
  EXPECT_EQ(count(s.receive(milliseconds(800)), "WATCHDOG=1"), 0);

  h.beat();  // progress again
  EXPECT_GE(count(s.receive(milliseconds(400)), "WATCHDOG=1"), 1);
  h.stop();
  EXPECT_EQ(count(s.receive(milliseconds(100)), "STOPPING=1"), 1);
  unsetenv("NOTIFY_SOCKET");
  unsetenv("WATCHDOG_USEC");
}

}  // namespace
}  // namespace hdrive::service
