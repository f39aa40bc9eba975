// MCAP export of a whole run log, so Foxglove, Lichtblick and PlotJuggler open hdrive runs
// offline (docs/log-format.md "MCAP export").
#pragma once

#include <ostream>

#include "hdrive/log/log_reader.h"

namespace hdrive::log {

/// Writes every topic table of `reader` as one MCAP channel `hdrive/<table>`: JSON messages, one
/// per row, with a JSON Schema (titles from the columns' units and descriptions), log and publish
/// time = the row's t in ns (t < 0 or NaN: 0), sequence = the row's seq where the table has one.
/// NaN (a NULL cell) becomes null; INTEGER columns stay integers. The run's _meta (configuration,
/// version, notes) and its events go in as Metadata records "hdrive_run" and "hdrive_events".
void export_mcap(const LogReader& reader, std::ostream& out);

}  // namespace hdrive::log
