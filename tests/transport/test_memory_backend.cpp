// The in-memory backend (dds: memory) through the public API: who receives (same process, same
// domain and partition), KEEP_LAST depth, KEEP_ALL refusal, transient-local, matched counts,
// wait timeouts, the fixed loan pool, no allocation on the hot path, and one writer thread
// against one reader thread. No middleware, no RouDi.

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "hdrive/transport/messages.h"
#include "hdrive/transport/participant.h"
#include "hdrive/transport/reader.h"
#include "hdrive/transport/writer.h"
#include "../support/alloc_counter.h"

namespace hdrive::transport {
namespace {

using namespace std::chrono_literals;
using Measured = hdrive_msg_MeasuredState;

TransportConfig memory(std::uint32_t domain, std::string partition = "") {
  TransportConfig c;
  c.vendor = Vendor::memory;
  c.domain = domain;
  c.partition = std::move(partition);
  return c;
}

bool send(Writer<Measured>& w, std::uint64_t seq) {
  auto loan = w.loan();
  if (!loan) return false;
  loan->seq = seq;
  loan->x = 1e-3 * static_cast<double>(seq);
  return w.publish(std::move(loan)) == WriteResult::ok;
}

std::vector<std::uint64_t> take_all(Reader<Measured>& r) {
  std::vector<std::uint64_t> seqs;
  std::array<Measured, 4> buf{};
  for (std::size_t n = r.take(buf); n > 0; n = r.take(buf)) {
    for (std::size_t i = 0; i < n; ++i) seqs.push_back(buf[i].seq);
  }
  return seqs;
}

TEST(MemoryBackend, DeliversWithinDomainAndPartitionOnly) {
  Participant a(memory(1)), b(memory(1)), other_domain(memory(2)), other_partition(memory(1, "p"));
  EXPECT_FALSE(a.shm_enabled());
  EXPECT_EQ(a.vendor(), Vendor::memory);
  Writer<Measured> w(a);
  Reader<Measured> same(b), d2(other_domain), p2(other_partition);
  EXPECT_EQ(w.status().matched_readers, 1);
  EXPECT_EQ(same.status().matched_writers, 1);
  EXPECT_EQ(d2.status().matched_writers, 0);
  EXPECT_EQ(p2.status().matched_writers, 0);
  ASSERT_TRUE(send(w, 7));
  ASSERT_EQ(same.wait_for_data(0ns), WaitResult::data);
  EXPECT_EQ(take_all(same), std::vector<std::uint64_t>{7});
  EXPECT_EQ(d2.wait_for_data(0ns), WaitResult::timeout);
  EXPECT_TRUE(take_all(d2).empty());
  EXPECT_TRUE(take_all(p2).empty());
}

TEST(MemoryBackend, TakeNamesEachSamplesWriter) {
  // What a plant source's command gate relies on (nodes/command_gate.h): one writer keeps its id,
  // two writers never share one, and a writer made after another is gone gets a new one.
  Participant p(memory(4));
  Reader<Measured> r(p);
  std::array<Measured, 8> buf{};
  std::array<WriterId, 8> from{};
  WriterId first_id;
  {
    Writer<Measured> a(p), b(p);
    ASSERT_TRUE(send(a, 1) && send(b, 2) && send(a, 3));
    ASSERT_EQ(r.take(buf, from), 3u);
    EXPECT_EQ(from[0].path, WriterId::Path::memory);
    EXPECT_EQ(from[0], from[2]);
    EXPECT_NE(from[0], from[1]);
    first_id = from[0];
  }
  Writer<Measured> later(p);
  ASSERT_TRUE(send(later, 4));
  ASSERT_EQ(r.take(buf, from), 1u);
  EXPECT_TRUE(from[0].known());
  EXPECT_NE(from[0], first_id);
}

TEST(MemoryBackend, KeepLastKeepsTheNewestDepthSamplesInOrder) {
  TransportConfig c = memory(3);
  c.qos.fast_path_depth = 5;
  Participant p(c);
  Writer<Measured> w(p);
  Reader<Measured> r(p);
  for (std::uint64_t s = 0; s < 12; ++s) ASSERT_TRUE(send(w, s));
  EXPECT_EQ(take_all(r), (std::vector<std::uint64_t>{7, 8, 9, 10, 11}));
  EXPECT_EQ(r.wait_for_data(1ms), WaitResult::timeout);  // taken: nothing left
}

TEST(MemoryBackend, MatchedCountsFollowEndpointLifetimes) {
  Participant p(memory(4));
  Writer<Measured> w(p);
  EXPECT_EQ(w.status().matched_readers, 0);
  EXPECT_FALSE(w.wait_for_match(1, 1ms));
  {
    Reader<Measured> r1(p), r2(p);
    EXPECT_TRUE(w.wait_for_match(2, 0ns));
    EXPECT_EQ(r1.status().matched_writers, 1);
    EXPECT_EQ(r1.status().alive_writers, 1);
    auto w2 = std::make_unique<Writer<Measured>>(p);
    EXPECT_EQ(r2.status().matched_writers, 2);
    w2.reset();
    EXPECT_EQ(r2.status().matched_writers, 1);
    EXPECT_FALSE(r2.status().peer_lost());  // a deleted writer unmatches; its liveliness was not lost
  }
  EXPECT_EQ(w.status().matched_readers, 0);
}

TEST(MemoryBackend, LoansComeFromAFixedPoolOfEight) {
  Participant p(memory(5));
  Writer<Measured> w(p);
  EXPECT_FALSE(w.loans_in_use());  // pool slots, copied on publish: not zero-copy
  EXPECT_FALSE(w.shm_in_use());
  std::vector<Loan<Measured>> loans;
  for (std::size_t i = 0; i < detail::WriterCore::kMaxLoans; ++i) {
    loans.push_back(w.loan());
    ASSERT_TRUE(loans.back());
    EXPECT_EQ(loans.back()->seq, 0u);
    loans.back()->seq = 42;
  }
  EXPECT_FALSE(w.loan());
  loans.pop_back();
  Loan<Measured> again = w.loan();
  ASSERT_TRUE(again);
  EXPECT_EQ(again->seq, 0u);  // zero-filled again
  // The status counts what is lent out (the soak's leak check): the pool is full again.
  EXPECT_EQ(w.status().loans_outstanding, static_cast<std::int32_t>(detail::WriterCore::kMaxLoans));
  ASSERT_EQ(w.publish(std::move(again)), WriteResult::ok);
  loans.clear();  // a Loan given back unpublished ends the loan too
  EXPECT_EQ(w.status().loans_outstanding, 0);
}

TEST(MemoryBackend, SupervisionIsTransientLocal) {
  Participant p(memory(6));
  Writer<hdrive_msg_PlantSelection> w(p);
  hdrive_msg_PlantSelection s{};
  s.selection = 3;
  ASSERT_EQ(w.write(s), WriteResult::ok);
  Reader<hdrive_msg_PlantSelection> late(p);  // created after the write
  std::array<hdrive_msg_PlantSelection, 2> buf{};
  ASSERT_EQ(late.take(buf), 1u);
  EXPECT_EQ(buf[0].selection, 3u);
  Reader<Measured> volatile_reader(p);
  EXPECT_EQ(volatile_reader.wait_for_data(0ns), WaitResult::timeout);
}

TEST(MemoryBackend, KeepAllCommandsRefuseWhenTheReaderIsFull) {
  Participant p(memory(7));
  Writer<hdrive_msg_OperatorCommand> w(p);
  Reader<hdrive_msg_OperatorCommand> r(p);
  hdrive_msg_OperatorCommand c{};
  std::uint64_t accepted = 0;
  while (accepted < 10000 && w.write(c) == WriteResult::ok) c.command_id = ++accepted;
  EXPECT_GT(accepted, 0u);
  EXPECT_LT(accepted, 10000u);  // bounded, and nothing was overwritten:
  std::array<hdrive_msg_OperatorCommand, 64> buf{};
  std::uint64_t next = 0;
  for (std::size_t n = r.take(buf); n > 0; n = r.take(buf)) {
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(buf[i].command_id, next++);
  }
  EXPECT_EQ(next, accepted);
  EXPECT_EQ(w.write(c), WriteResult::ok);  // room again
}

TEST(MemoryBackend, HotPathDoesNotAllocate) {
  Participant p(memory(8));
  Writer<Measured> w(p);
  Reader<Measured> r(p);
  std::array<Measured, 4> buf{};
  const std::size_t probe = hdrive::testing::thread_allocations();
  const std::vector<int> sees(16, 1);  // the counter works: this one is counted
  ASSERT_EQ(hdrive::testing::thread_allocations() - probe, 1u) << sees.size();
  const std::size_t before = hdrive::testing::thread_allocations();
  for (std::uint64_t s = 0; s < 100; ++s) {
    (void)send(w, s);
    (void)w.write(Measured{});
    (void)r.wait_for_data(0ns);
    (void)r.take(buf);
    (void)w.status();
    (void)r.status();
  }
  (void)r.wait_for_data(1ms);  // a wait that times out
  EXPECT_EQ(hdrive::testing::thread_allocations() - before, 0u);
}

// One writer thread against one reader thread: every sample the reader gets is newer than the
// one before, and the last one written always arrives (keep-last may drop older ones only).
TEST(MemoryBackend, OneWriterThreadAndOneReaderThread) {
  constexpr std::uint64_t kSamples = 20000;
  Participant p(memory(9));
  Writer<Measured> w(p);
  Reader<Measured> r(p);
  std::atomic<bool> failed{false};
  std::thread writer([&] {
    for (std::uint64_t s = 1; s <= kSamples; ++s) {
      if (!send(w, s)) failed = true;
    }
  });
  std::uint64_t last = 0, received = 0;
  std::array<Measured, 8> buf{};
  while (last < kSamples) {
    if (r.wait_for_data(10s) != WaitResult::data) break;  // bounds a hang only
    const std::size_t n = r.take(buf);
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_GT(buf[i].seq, last);
      EXPECT_DOUBLE_EQ(buf[i].x, 1e-3 * static_cast<double>(buf[i].seq));  // never torn
      last = buf[i].seq;
      ++received;
    }
  }
  writer.join();
  EXPECT_FALSE(failed);
  EXPECT_EQ(last, kSamples);
  EXPECT_GT(received, 0u);
}

}  // namespace
}  // namespace hdrive::transport
