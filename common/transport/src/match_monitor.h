#pragma once
// MatchMonitor: keeps WriterCounters::network_readers of a participant's Cyclone fast-path
// writers up to date: how many matched readers are not on our iceoryx (they need the DDS copy).
// Cyclone's listeners run inside its discovery path, where asking Cyclone about the matched
// readers can deadlock; so a listener only pokes this monitor, and its own thread (never the
// loop) asks Cyclone and stores the count. It also recounts every 200 ms, so a poke that races a
// recount is never lost for long.

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace hdrive::transport::detail {

class CycloneWriter;

class MatchMonitor {
 public:
  MatchMonitor();
  ~MatchMonitor();
  MatchMonitor(const MatchMonitor&) = delete;
  MatchMonitor& operator=(const MatchMonitor&) = delete;

  void add(CycloneWriter* writer);
  void remove(CycloneWriter* writer);
  /// A match changed somewhere: recount soon. Safe from any thread, never blocks.
  void poke() noexcept;

 private:
  void run();
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<CycloneWriter*> writers_;
  std::atomic<bool> dirty_{false};
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace hdrive::transport::detail
