// MATLAB export of one log table (libmatio, MAT 5 format).
#pragma once

#include <string>
#include <string_view>

#include "hdrive/log/log_reader.h"

namespace hdrive::log {

/// Writes topic to a new MAT 5 file at path holding one variable, a 1x1 struct named after the
/// topic, whose fields are the table's columns in order: REAL/INTEGER columns as N x 1 double
/// column vectors (NULL as NaN), TEXT columns as N x 1 cell arrays of char row vectors.
/// In MATLAB: s = load('run.mat'); plot(s.plant_truth.t, s.plant_truth.r_x).
/// Throws like LogReader::read, and std::runtime_error naming path if it cannot be written.
void export_mat(const LogReader& reader, std::string_view topic, const std::string& path);

}  // namespace hdrive::log
