#pragma once
// The command-line options every ping-pong program shares (--role, --count, --warmup,
// --idle-timeout), declared once so all of them read alike.

#include <string>

#include "hdrive/cli/arg_parser.h"

namespace hdrive::bench {

struct PingPongOptions {
  std::string role = "ping";
  int count = 10000;
  int warmup = 500;
  int idle_timeout = 20;  ///< [s]
};

inline void add_pingpong_options(cli::ArgParser& p, PingPongOptions& o) {
  p.choice("role", &o.role, {"ping", "pong"}, "ping measures and prints JSON; pong echoes");
  p.option("count", &o.count, "N", "recorded round trips (default 10000)", 1, 10000000);
  p.option("warmup", &o.warmup, "N", "unrecorded round trips first (default 500)", 0, 1000000);
  p.option("idle-timeout", &o.idle_timeout, "S", "pong: exit after S seconds without a ping (default 20)", 1, 3600);
}

}  // namespace hdrive::bench
