// The transport settings of the operator tools (graph_tools.cpp): shared by hdrive cmd, status,
// echo, launch, param, dashboard and log play.
#pragma once

#include <optional>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/transport/transport_config.h"

namespace hdrive::tool {

/// Registers the transport flags and --transport-config FILE on a tool's parser (its --help lists them).
void add_tool_transport(cli::ArgParser& p, transport::TransportFlags& flags);
/// Transport settings of an operator tool after p parsed: defaults, --transport-config (or
/// HDRIVE_TRANSPORT_CONFIG), environment, flags. Operator tools never need shared memory: they
/// default to UDP. On a configuration error prints "<program>: <error>" and returns nothing
/// (exit code 2).
std::optional<transport::TransportConfig> tool_transport(const cli::ArgParser& p, const transport::TransportFlags& flags);

}  // namespace hdrive::tool
