// hdrive-bench-iox-pingpong: the raw iceoryx floor. Ping-pong of hdrive_msg_MeasuredState
// between two processes over iceoryx publishers/subscribers, woken by a WaitSet (no polling),
// the same wake-up mechanism Cyclone's SHM path uses. Protocol and statistics: pingpong.h.
//
//   hdrive-bench-iox-pingpong --role pong &
//   hdrive-bench-iox-pingpong --role ping --count 20000      (prints one JSON line)
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/transport/roudi.h"
#include "iceoryx_posh/popo/publisher.hpp"
#include "iceoryx_posh/popo/subscriber.hpp"
#include "iceoryx_posh/popo/wait_set.hpp"
#include "iceoryx_posh/runtime/posh_runtime.hpp"
#include "measured_state_sample.h"
#include "pingpong_options.h"

namespace {

using hdrive::bench::PingSample;
using Msg = hdrive_msg_MeasuredState;

/// One end: publishes on `out_leg`, subscribes to `in_leg` ("ping" or "pong").
class IoxLink {
 public:
  IoxLink(const char* out_leg, const char* in_leg)
      : pub_(service(out_leg)), sub_(service(in_leg), subscriber_options()) {
    waitset_.attachState(sub_, iox::popo::SubscriberState::HAS_DATA).or_else([](auto) {
      std::fprintf(stderr, "iox-pingpong: cannot attach the subscriber to the waitset\n");
    });
  }
  ~IoxLink() { waitset_.detachState(sub_, iox::popo::SubscriberState::HAS_DATA); }
  IoxLink(const IoxLink&) = delete;
  IoxLink& operator=(const IoxLink&) = delete;

  bool send(const PingSample& s) {
    bool ok = false;
    pub_.loan().and_then([&](auto& sample) {
      hdrive::bench::to_message(s, *sample);
      sample.publish();
      ok = true;
    });
    return ok;
  }
  bool wait(std::chrono::nanoseconds timeout) {
    const auto ns = static_cast<unsigned long long>(timeout.count());
    return !waitset_.timedWait(iox::units::Duration::fromNanoseconds(ns)).empty();
  }
  bool take(PingSample& out) {
    bool got = false;
    sub_.take().and_then([&](const auto& sample) {
      out = hdrive::bench::from_message(*sample);
      got = true;
    });
    return got;
  }

 private:
  static iox::capro::ServiceDescription service(const char* leg) {
    return {"hdrive-bench", iox::capro::IdString_t(iox::cxx::TruncateToCapacity, leg), "MeasuredState"};
  }
  static iox::popo::SubscriberOptions subscriber_options() {
    iox::popo::SubscriberOptions o;
    o.queueCapacity = 8;
    return o;
  }

  iox::popo::Publisher<Msg> pub_;
  iox::popo::Subscriber<Msg> sub_;
  iox::popo::WaitSet<> waitset_;
};

}  // namespace

int main(int argc, char** argv) {
  hdrive::cli::ArgParser p("hdrive-bench-iox-pingpong",
                           "Raw iceoryx ping-pong latency (publisher -> WaitSet subscriber), the floor\n"
                           "the hdrive SHM transport is compared against. Needs a running RouDi.");
  hdrive::bench::PingPongOptions o;
  hdrive::bench::add_pingpong_options(p, o);
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;

  if (!hdrive::transport::roudi_reachable("/tmp/roudi")) {
    std::fprintf(stderr, "iox-pingpong: RouDi is not running (start: iox-roudi -c deploy/roudi.toml)\n");
    return 3;
  }
  const std::string name = "hdrive-bench-" + o.role + "-" + std::to_string(getpid());
  iox::runtime::PoshRuntime::initRuntime(iox::RuntimeName_t(iox::cxx::TruncateToCapacity, name.c_str()));

  if (o.role == "pong") {
    IoxLink link("pong", "ping");
    const std::size_t n = hdrive::bench::run_pong(link, std::chrono::seconds(o.idle_timeout));
    std::fprintf(stderr, "iox-pingpong: pong echoed %zu pings\n", n);
    return 0;
  }
  IoxLink link("ping", "pong");
  const auto r = hdrive::bench::run_ping(link, static_cast<std::size_t>(o.count), static_cast<std::size_t>(o.warmup),
                                         std::chrono::seconds(10));
  hdrive::bench::print_ping_json("iceoryx", r, "\"payload_bytes\": " + std::to_string(sizeof(Msg)));
  return r.handshake ? 0 : 1;
}
