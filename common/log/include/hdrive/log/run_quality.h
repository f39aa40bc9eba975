// Loop-quality figures of one run, from its log: missing and late commands, cycles at the current
// limit and the tracking error after the transient (docs/log-format.md "Loop quality").
// run_quality() is pure (tables in, figures out); read_quality_tables() is the only I/O.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "hdrive/log/log_reader.h"

namespace hdrive::log {

struct QualityOptions {
  double transient = 2.0;        ///< [s] after the experiment's start (first running row)
  double current_limit = 5.0;    ///< [A] per amplifier, as the servo and the plant apply it
  double limit_epsilon = 1e-6;   ///< [A] |i| >= current_limit - limit_epsilon is "at the limit"
};

/// The tables run_quality reads, with the columns it uses (names as in idl/hdrive.idl).
struct QualityTables {
  TableData measured;                 ///< measured_state: seq
  TableData commands;                 ///< current_command: measured_seq, enable, i_x, i_y1, i_y2
  std::optional<TableData> truth;     ///< plant_truth (simulator only): seq, r_x, r_y, i_x, i_y1, i_y2
  TableData supervisor;               ///< supervisor_telemetry: t, measured_seq, state, r_*_ref, e_r_*
};

struct RunQuality {
  std::size_t samples = 0;          ///< measured samples counted (up to the last answered one)
  std::size_t tail = 0;             ///< measured samples after the last answered one (graph stopping)
  std::size_t missing = 0;          ///< counted samples no current_command answers (measured_seq)
  std::optional<std::size_t> late;  ///< answered, but not the currents held over its period (needs plant_truth)
  std::size_t late_checked = 0;     ///< answered samples where lateness shows in the log (see run_quality)
  double experiment_start = 0.0;    ///< [s] t of the first running supervisor row (NaN: never ran)
  double transient = 0.0;           ///< [s] the options' transient
  double current_limit = 0.0;       ///< [A] the options' limit
  std::size_t steady_cycles = 0;    ///< running rows at or after experiment_start + transient
  std::size_t at_limit = 0;         ///< of those, commands with |i| >= limit - epsilon on any motor
  double tracking_p99 = 0.0;        ///< [m] p99 (nearest rank) of ||r - r_ref|| over those (NaN: none)
  double tracking_max = 0.0;        ///< [m] max of the same
  std::size_t tracking_samples = 0; ///< how many entered tracking_p99
  std::string tracking_source;      ///< "plant_truth" (r of the plant) or "supervisor_telemetry" (e_r)
};

/// The figures. Rules (docs/log-format.md "Loop quality"):
/// - a sample is answered by the first current_command row whose measured_seq is its seq;
/// - late: an answered sample whose plant_truth row (same seq) does not hold the currents its
///   command asked for (enable ? (i_x, i_y1, i_y2) : 0; a refused command, non-finite or over the
///   limit, asks for 0), i.e. the plant applied an older command or none over that period.
///   Checked only where the command asks for other currents than the plant held over the
///   previous period (plant_truth seq - 1): otherwise on time and late leave the same log
///   (while disabled, every command asks for the zero the plant holds);
/// - tracking: r of plant_truth against r_ref of the supervisor row of the same sample; without
///   plant_truth (a hardware run) the supervisor's own e_r;
/// - a row whose seq (or measured_seq) is no sample number (NULL, negative, >= 2^64) answers and
///   matches nothing and is not a measured sample.
/// Throws std::out_of_range naming a missing column.
[[nodiscard]] RunQuality run_quality(const QualityTables& tables, const QualityOptions& options = {});

/// Reads the tables from a log; plant_truth only when it has rows (simulator runs). Throws
/// std::invalid_argument naming a missing table.
[[nodiscard]] QualityTables read_quality_tables(const LogReader& reader);

/// One JSON object, NaN and absent figures as null (for scripts/bench).
[[nodiscard]] std::string quality_json(const RunQuality& q);
/// Human-readable lines for a run summary.
[[nodiscard]] std::string format_quality(const RunQuality& q);

}  // namespace hdrive::log
