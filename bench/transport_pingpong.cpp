// hdrive-bench-transport-pingpong: ping-pong of hdrive_msg_MeasuredState through the hdrive
// transport API (Writer<T> with loans, Reader<T>::wait_for_data), fast-path QoS profile (the
// topic's profile in topics.h). Protocol and statistics: pingpong.h.
//
// Every transport flag is accepted (--shm on|off, --domain N, --interface lo, ...; see
// docs/transport.md), so a backend selected by a transport flag (a Fast DDS vendor flag, when
// it lands) is benchmarked without changes here. The ping leg uses domain N, the pong leg N+1:
// one topic type for both directions, isolated by domain (also over SHM).
//
//   hdrive-bench-transport-pingpong --role pong --shm on --domain 80 &
//   hdrive-bench-transport-pingpong --role ping --shm on --domain 80 --count 20000
#include <array>
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/transport/messages.h"
#include "hdrive/transport/participant.h"
#include "hdrive/transport/reader.h"
#include "hdrive/transport/transport_config.h"
#include "hdrive/transport/writer.h"
#include "measured_state_sample.h"
#include "pingpong_options.h"

namespace {

namespace tr = hdrive::transport;
using hdrive::bench::PingSample;
using Msg = hdrive_msg_MeasuredState;

/// One end: writes on participant `out`, reads on participant `in`.
class TransportLink {
 public:
  TransportLink(tr::Participant& out, tr::Participant& in) : writer_(out), reader_(in) {}

  bool send(const PingSample& s) {
    auto loan = writer_.loan();
    if (!loan) return false;
    hdrive::bench::to_message(s, *loan);
    return writer_.publish(std::move(loan)) == tr::WriteResult::ok;
  }
  bool wait(std::chrono::nanoseconds timeout) { return reader_.wait_for_data(timeout) == tr::WaitResult::data; }
  bool take(PingSample& out) {
    if (next_ == count_) {
      next_ = 0;
      count_ = reader_.take(buffer_);
      if (count_ == 0) return false;
    }
    out = hdrive::bench::from_message(buffer_[next_++]);
    return true;
  }
  bool wait_for_match(std::chrono::seconds timeout) {
    return writer_.wait_for_match(1, timeout) && reader_.wait_for_match(1, timeout);
  }
  const tr::Writer<Msg>& writer() const { return writer_; }
  const tr::Reader<Msg>& reader() const { return reader_; }

 private:
  tr::Writer<Msg> writer_;
  tr::Reader<Msg> reader_;
  std::array<Msg, 8> buffer_{};
  std::size_t count_ = 0;
  std::size_t next_ = 0;
};

int run(int argc, char** argv) {
  std::string label = "hdrive";
  hdrive::cli::ArgParser p("hdrive-bench-transport-pingpong",
                           "Ping-pong latency through the hdrive transport (MeasuredState, fast-path profile).");
  hdrive::bench::PingPongOptions o;
  hdrive::bench::add_pingpong_options(p, o);
  p.option("label", &label, "NAME", "transport name in the JSON line (default hdrive)");
  tr::TransportFlags flags;
  tr::add_transport_flags(p, flags, /*config_file_flag=*/true);
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  tr::TransportConfig ping_cfg = flags.resolve();

  tr::TransportConfig pong_cfg = ping_cfg;
  pong_cfg.domain = ping_cfg.domain + 1;
  tr::Participant ping_leg(ping_cfg);
  tr::Participant pong_leg(pong_cfg);
  const bool is_ping = o.role == "ping";
  TransportLink link(is_ping ? ping_leg : pong_leg, is_ping ? pong_leg : ping_leg);
  if (!link.wait_for_match(std::chrono::seconds(15))) {
    std::fprintf(stderr, "transport-pingpong: %s: no match within 15 s\n", o.role.c_str());
    return 1;
  }
  if (!is_ping) {
    const std::size_t n = hdrive::bench::run_pong(link, std::chrono::seconds(o.idle_timeout));
    std::fprintf(stderr, "transport-pingpong: pong echoed %zu pings\n", n);
    return 0;
  }
  const auto r = hdrive::bench::run_ping(link, static_cast<std::size_t>(o.count), static_cast<std::size_t>(o.warmup),
                                         std::chrono::seconds(10));
  const auto yes_no = [](bool b) { return b ? std::string("true") : std::string("false"); };
  hdrive::bench::print_ping_json(label.c_str(), r,
                                 "\"shm\": " + yes_no(link.writer().shm_in_use() && link.reader().shm_in_use()) +
                                     ", \"loans\": " + yes_no(link.writer().loans_in_use()) +
                                     ", \"payload_bytes\": " + std::to_string(sizeof(Msg)));
  return r.handshake ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "transport-pingpong: %s\n", e.what());
    return 2;
  }
}
