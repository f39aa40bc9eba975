// In-process tests of Writer/Reader over UDP loopback (SHM off): loan pool limits, round trip in
// order, take into caller storage, status counters, RouDi detection against a socket we bind.

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>
#include <vector>

#include "hdrive/transport/messages.h"
#include "hdrive/transport/participant.h"
#include "hdrive/transport/reader.h"
#include "hdrive/transport/roudi.h"
#include "hdrive/transport/writer.h"

namespace hdrive::transport {
namespace {

using namespace std::chrono_literals;

TransportConfig loopback(std::uint32_t domain) {
  TransportConfig c;
  c.domain = domain;
  c.network_interface = "lo";
  c.multicast = false;
  c.peers = {"127.0.0.1"};
  c.shm = ShmMode::off;
  return c;
}

TEST(Topics, NamesAndTypesAreUnique) {
  for (std::size_t i = 0; i < kTopics.size(); ++i) {
    EXPECT_EQ(kTopics[i].name.rfind("hdrive/", 0), 0u);
    EXPECT_EQ(kTopics[i].type_name.rfind("hdrive::msg::", 0), 0u);
    for (std::size_t j = i + 1; j < kTopics.size(); ++j) {
      EXPECT_NE(kTopics[i].name, kTopics[j].name);
      EXPECT_NE(kTopics[i].type_name, kTopics[j].type_name);
    }
  }
  EXPECT_EQ(topic_info<hdrive_msg_MeasuredState>().profile, QosProfile::fast_path);
  EXPECT_EQ(topic_info<hdrive_msg_ServiceStatus>().profile, QosProfile::supervision);
  EXPECT_EQ(topic_info<hdrive_msg_OperatorCommand>().profile, QosProfile::command);
}

/// A writer and a reader of every topic (the Cyclone backend checks each descriptor against kTopics).
template <class... T>
void create_endpoints(Participant& p) {
  (..., (Writer<T>(p), Reader<T>(p)));
}

TEST(PubSub, EveryTopicCanBeCreated) {
  Participant p(loopback(208));
  create_endpoints<hdrive_msg_MeasuredState, hdrive_msg_CurrentCommand, hdrive_msg_ServoSetpoint, hdrive_msg_ServoTelemetry,
                   hdrive_msg_SupervisorTelemetry, hdrive_msg_PlantTruth, hdrive_msg_ServiceStatus, hdrive_msg_OperatorCommand,
                   hdrive_msg_CommandAck, hdrive_msg_ParameterUpdate, hdrive_msg_Event, hdrive_msg_Telemetry,
                   hdrive_msg_PlantSelection, hdrive_msg_LoggerProgress, hdrive_msg_ParameterRequest,
                   hdrive_msg_ParameterAnswer, hdrive_msg_ParameterChange>(p);
  static_assert(kTopics.size() == 17, "list every topic above");
}

TEST(PubSub, FallbackLoansAreLimitedAndReturned) {
  Participant p(loopback(209));
  Writer<hdrive_msg_MeasuredState> w(p);
  EXPECT_FALSE(w.shm_in_use());
  EXPECT_FALSE(w.loans_in_use());
  std::vector<Loan<hdrive_msg_MeasuredState>> loans;
  for (std::size_t i = 0; i < detail::WriterCore::kMaxLoans; ++i) {
    loans.push_back(w.loan());
    ASSERT_TRUE(loans.back());
    EXPECT_EQ(loans.back()->seq, 0u);  // zero-initialized
    loans.back()->seq = 99;
  }
  EXPECT_FALSE(w.loan());  // ninth outstanding loan refused
  loans.pop_back();        // returned by its destructor
  Loan<hdrive_msg_MeasuredState> again = w.loan();
  ASSERT_TRUE(again);
  EXPECT_EQ(again->seq, 0u);
  EXPECT_EQ(w.publish(Loan<hdrive_msg_MeasuredState>{}), WriteResult::error);
}

TEST(PubSub, RoundTripInOrderIntoCallerStorage) {
  Participant p(loopback(210));
  Reader<hdrive_msg_CurrentCommand> r(p);
  Writer<hdrive_msg_CurrentCommand> w(p);
  ASSERT_TRUE(w.wait_for_match(1, 10s));
  ASSERT_TRUE(r.wait_for_match(1, 10s));
  EXPECT_EQ(r.wait_for_data(1ms), WaitResult::timeout);
  constexpr unsigned kN = 6;  // < fast_path_depth, so keep-last keeps them all
  for (unsigned i = 0; i < kN; ++i) {
    auto loan = w.loan();
    ASSERT_TRUE(loan);
    loan->seq = 100 + i;
    loan->i_x = 0.5 * i;
    loan->enable = true;
    ASSERT_EQ(w.publish(std::move(loan)), WriteResult::ok);
  }
  std::array<hdrive_msg_CurrentCommand, 4> buf{};
  std::vector<hdrive_msg_CurrentCommand> got;
  for (int tries = 0; got.size() < kN && tries < 100; ++tries) {
    if (r.wait_for_data(100ms) != WaitResult::data) continue;
    const std::size_t n = r.take(buf);
    ASSERT_LE(n, buf.size());
    got.insert(got.end(), buf.begin(), buf.begin() + static_cast<long>(n));
  }
  ASSERT_EQ(got.size(), kN);
  for (unsigned i = 0; i < kN; ++i) {
    EXPECT_EQ(got[i].seq, 100u + i);
    EXPECT_DOUBLE_EQ(got[i].i_x, 0.5 * i);
    EXPECT_TRUE(got[i].enable);
  }
  EXPECT_EQ(w.status().matched_readers, 1);
  EXPECT_EQ(r.status().matched_writers, 1);
  EXPECT_EQ(r.status().incompatible_qos, 0u);
}

TEST(Roudi, DetectsABoundSocketOnly) {
  const std::string path = "/tmp/hdrive-transport-test-" + std::to_string(::getpid());
  ::unlink(path.c_str());
  EXPECT_FALSE(roudi_reachable(path));  // no file
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof(addr.sun_path) - 1);
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)), 0);
  EXPECT_TRUE(roudi_reachable(path));
  ::close(fd);
  EXPECT_FALSE(roudi_reachable(path));  // stale socket file, nobody bound
  ::unlink(path.c_str());
}

TEST(Roudi, StuckWhenNobodyReadsTheQueue) {
  const std::string path = "/tmp/hdrive-transport-stuck-" + std::to_string(::getpid());
  ::unlink(path.c_str());
  EXPECT_FALSE(roudi_stuck(path, 10));  // absent is not stuck
  const int daemon = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  ASSERT_GE(daemon, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof(addr.sun_path) - 1);
  ASSERT_EQ(::bind(daemon, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)), 0);
  EXPECT_FALSE(roudi_stuck(path, 10));  // bound, empty queue
  // A client that keeps sending to a daemon that never reads, as RouDi's clients do.
  const int client = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  ASSERT_GE(client, 0);
  ASSERT_EQ(::connect(client, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)), 0);
  int sent = 0;
  while (sent < 100000 && ::send(client, "keepalive", 9, 0) == 9) ++sent;
  EXPECT_EQ(errno, EAGAIN);
  EXPECT_TRUE(roudi_stuck(path, 50)) << sent << " datagrams queued";
  char buf[64];
  int drained = 0;
  while (::recv(daemon, buf, sizeof(buf), 0) > 0) ++drained;
  EXPECT_EQ(drained, sent);
  EXPECT_FALSE(roudi_stuck(path, 50));  // reading again
  ::close(client);
  ::close(daemon);
  ::unlink(path.c_str());
}

TEST(Roudi, ShmOnWithoutRoudiFailsWithHowToStartIt) {
  TransportConfig c = loopback(211);
  c.shm = ShmMode::on;
  c.roudi_socket = "/tmp/hdrive-no-roudi-here";
  try {
    Participant p(c);
    FAIL() << "no exception";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("iox-roudi -c deploy/roudi.toml"), std::string::npos) << e.what();
  }
  c.shm = ShmMode::automatic;
  Participant p(c);
  EXPECT_FALSE(p.shm_enabled());
}

}  // namespace
}  // namespace hdrive::transport
