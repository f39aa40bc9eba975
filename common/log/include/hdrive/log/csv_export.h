// CSV export of one log table.
#pragma once

#include <ostream>
#include <string_view>

#include "hdrive/log/log_reader.h"

namespace hdrive::log {

/// Writes topic as CSV to out: a header row of column names, then one line per row. Numbers use
/// the shortest text that parses back (strtod) to the identical double (std::to_chars), so the
/// export is exact; INTEGER columns print as integers; NaN (a NULL cell) prints as "nan". TEXT
/// cells are always quoted, with '"' doubled (RFC 4180). Throws like LogReader::read.
void export_csv(const LogReader& reader, std::string_view topic, std::ostream& out);

}  // namespace hdrive::log
