// The transport settings of the operator tools (graph_tools.cpp): shared by hdrive cmd, status,
// echo, launch, param and log play.
#pragma once

#include <string>
#include <vector>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/transport/transport_config.h"

namespace hdrive::tool {

/// The transport flags and environment, for --help.
extern const char* const kTransportHelp;
/// Transport settings of an operator tool: defaults, --transport-config, environment, flags;
/// the other arguments in `rest`. Operator tools never need shared memory: they default to UDP.
transport::TransportConfig tool_transport(int argc, const char* const* argv, std::vector<std::string>& rest);
/// p.parse over `rest` (the arguments tool_transport left).
cli::ParseOutcome parse_rest(cli::ArgParser& p, const std::vector<std::string>& rest);

}  // namespace hdrive::tool
