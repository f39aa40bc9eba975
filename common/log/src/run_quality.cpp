#include "hdrive/log/run_quality.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace hdrive::log {
namespace {

// SupervisorState::running (idl/hdrive.idl); the log stores enums as their ordinal.
// tests/log/test_run_quality.cpp checks it against the signals mirror.
constexpr double kRunning = 2.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A logged seq as a sample number; nullopt where no sample number can be (a NULL read as NaN,
/// negative, 2^64 or more: converting those is undefined behaviour; found by tests/fuzz).
std::optional<std::uint64_t> as_seq(double v) {
  if (!(v >= 0.0 && v < 18446744073709551616.0)) return std::nullopt;
  return static_cast<std::uint64_t>(v);
}

/// First row of each seq value in column (later rows with the same seq are ignored).
std::unordered_map<std::uint64_t, std::size_t> first_row_of(const std::vector<double>& seqs) {
  std::unordered_map<std::uint64_t, std::size_t> rows;
  rows.reserve(seqs.size());
  for (std::size_t k = 0; k < seqs.size(); ++k) {
    if (const auto s = as_seq(seqs[k])) rows.emplace(*s, k);
  }
  return rows;
}

/// Nearest-rank percentile (p in (0, 1]) of values; NaN when empty.
double percentile(std::vector<double> values, double p) {
  if (values.empty()) return kNaN;
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(values.size())));
  const std::size_t k = std::max<std::size_t>(rank, 1) - 1;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back as v
  return std::string(buf, r.ptr);
}

}  // namespace

RunQuality run_quality(const QualityTables& tables, const QualityOptions& options) {
  RunQuality q;
  q.transient = options.transient;
  q.current_limit = options.current_limit;
  const auto& cmd_seq = tables.commands.column("measured_seq").values;
  const auto& cmd_enable = tables.commands.column("enable").values;
  const std::vector<double>* cmd_i[3] = {&tables.commands.column("i_x").values, &tables.commands.column("i_y1").values,
                                         &tables.commands.column("i_y2").values};
  const auto answer = first_row_of(cmd_seq);

  // Samples and missing answers. The plant source outlives the servo by a sample or two when the
  // graph stops: samples after the last answered one are the tail, not missing commands.
  std::unordered_set<std::uint64_t> measured;
  std::uint64_t last_answered = 0;
  bool any_answered = false;
  for (double v : tables.measured.column("seq").values) {
    const auto seq = as_seq(v);
    if (!seq || !measured.insert(*seq).second) continue;
    const std::uint64_t s = *seq;
    if (answer.count(s) != 0 && (!any_answered || s > last_answered)) {
      last_answered = s;
      any_answered = true;
    }
  }
  for (const std::uint64_t s : measured) {
    if (any_answered && s > last_answered) {
      ++q.tail;
      continue;
    }
    ++q.samples;
    if (answer.count(s) == 0) ++q.missing;
  }

  // Late: the plant's applied currents over sample s against what s's command asked for.
  auto requested = [&](std::size_t row, int axis) {
    bool refused = false;
    for (const auto* col : cmd_i) {
      const double i = (*col)[row];
      refused = refused || !std::isfinite(i) || std::abs(i) > options.current_limit;
    }
    return cmd_enable[row] != 0.0 && !refused ? (*cmd_i[axis])[row] : 0.0;
  };
  std::unordered_map<std::uint64_t, std::size_t> truth_row;
  if (tables.truth) {
    const TableData& truth = *tables.truth;
    truth_row = first_row_of(truth.column("seq").values);
    const std::vector<double>* applied[3] = {&truth.column("i_x").values, &truth.column("i_y1").values,
                                             &truth.column("i_y2").values};
    std::size_t late = 0;
    for (const std::uint64_t s : measured) {
      const auto a = answer.find(s);
      const auto t = truth_row.find(s);
      const auto before = s > 0 ? truth_row.find(s - 1) : truth_row.end();
      if (a == answer.end() || t == truth_row.end() || before == truth_row.end() || (any_answered && s > last_answered)) {
        continue;
      }
      // A command asking for the currents the plant already held leaves the same log whether it
      // came in time or not: only the others can be checked.
      bool same_as_before = true, held = true;
      for (int axis = 0; axis < 3; ++axis) {
        const double want = requested(a->second, axis);
        same_as_before = same_as_before && (*applied[axis])[before->second] == want;
        held = held && (*applied[axis])[t->second] == want;
      }
      if (same_as_before) continue;
      ++q.late_checked;
      if (!held) ++late;
    }
    q.late = late;
  }

  // After the transient: the running rows from experiment_start + transient on.
  const TableData& sup = tables.supervisor;
  const auto& st = sup.column("state").values;
  const auto& ts = sup.column("t").values;
  const auto& sup_seq = sup.column("measured_seq").values;
  const auto& r_x_ref = sup.column("r_x_ref").values;
  const auto& r_y_ref = sup.column("r_y_ref").values;
  const auto& e_r_x = sup.column("e_r_x").values;
  const auto& e_r_y = sup.column("e_r_y").values;
  q.experiment_start = kNaN;
  for (std::size_t k = 0; k < sup.rows(); ++k) {
    if (st[k] == kRunning) {
      q.experiment_start = ts[k];
      break;
    }
  }
  q.tracking_source = tables.truth ? "plant_truth" : "supervisor_telemetry";
  std::vector<double> errors;
  for (std::size_t k = 0; k < sup.rows(); ++k) {
    if (st[k] != kRunning || !(ts[k] - q.experiment_start >= options.transient)) continue;
    ++q.steady_cycles;
    const auto s = as_seq(sup_seq[k]);
    if (const auto a = s ? answer.find(*s) : answer.end(); a != answer.end()) {
      bool at = false;
      for (const auto* col : cmd_i) at = at || std::abs((*col)[a->second]) >= options.current_limit - options.limit_epsilon;
      if (at) ++q.at_limit;
    }
    if (tables.truth) {
      const auto t = s ? truth_row.find(*s) : truth_row.end();
      if (t == truth_row.end()) continue;
      errors.push_back(std::hypot(tables.truth->column("r_x").values[t->second] - r_x_ref[k],
                                  tables.truth->column("r_y").values[t->second] - r_y_ref[k]));
    } else {
      errors.push_back(std::hypot(e_r_x[k], e_r_y[k]));
    }
  }
  q.tracking_samples = errors.size();
  q.tracking_max = errors.empty() ? kNaN : *std::max_element(errors.begin(), errors.end());
  q.tracking_p99 = percentile(std::move(errors), 0.99);
  return q;
}

QualityTables read_quality_tables(const LogReader& reader) {
  QualityTables t;
  t.measured = reader.read("measured_state");
  t.commands = reader.read("current_command");
  t.supervisor = reader.read("supervisor_telemetry");
  const auto topics = reader.topics();
  // The logger creates every topic's table: an empty plant_truth is a run without the simulator.
  if (std::find(topics.begin(), topics.end(), "plant_truth") != topics.end()) {
    TableData truth = reader.read("plant_truth");
    if (truth.rows() > 0) t.truth = std::move(truth);
  }
  return t;
}

std::string quality_json(const RunQuality& q) {
  const double missing_fraction = q.samples > 0 ? static_cast<double>(q.missing) / static_cast<double>(q.samples) : kNaN;
  const std::string late = q.late ? std::to_string(*q.late) : "null";
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "{\"samples\": %zu, \"tail\": %zu, \"missing\": %zu, \"missing_fraction\": %s, \"late\": %s, "
                "\"late_checked\": %zu, \"experiment_start_s\": %s, \"transient_s\": %s, \"current_limit_a\": %s, "
                "\"steady_cycles\": %zu, \"at_limit\": %zu, \"tracking_p99_m\": %s, \"tracking_max_m\": %s, "
                "\"tracking_samples\": %zu, \"tracking_source\": \"%s\"}",
                q.samples, q.tail, q.missing, json_number(missing_fraction).c_str(), late.c_str(), q.late_checked,
                json_number(q.experiment_start).c_str(), json_number(q.transient).c_str(),
                json_number(q.current_limit).c_str(), q.steady_cycles, q.at_limit, json_number(q.tracking_p99).c_str(),
                json_number(q.tracking_max).c_str(), q.tracking_samples, q.tracking_source.c_str());
  return buf;
}

std::string format_quality(const RunQuality& q) {
  const double pct = q.samples > 0 ? 100.0 * static_cast<double>(q.missing) / static_cast<double>(q.samples) : kNaN;
  char late[96];
  if (q.late) {
    std::snprintf(late, sizeof late, "%zu of %zu checkable", *q.late, q.late_checked);
  } else {
    std::snprintf(late, sizeof late, "unknown (no plant_truth)");
  }
  // A run no longer than the transient has no steady cycles: say so rather than print nan.
  char tracking[160];
  if (q.tracking_samples > 0) {
    std::snprintf(tracking, sizeof tracking, "tracking error p99 %.3e m, max %.3e m (%s)", q.tracking_p99, q.tracking_max,
                  q.tracking_source.c_str());
  } else {
    std::snprintf(tracking, sizeof tracking, "no tracking error after the transient (run too short)");
  }
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "commands           %zu samples: %zu missing (%.3f %%), late %s; %zu after the last answer (stop)\n"
                "after transient    %zu cycles from %.2f s (start %.3f s + %.1f s): %zu at the %.3g A limit, %s\n",
                q.samples, q.missing, pct, late, q.tail, q.steady_cycles, q.experiment_start + q.transient,
                q.experiment_start, q.transient, q.at_limit, q.current_limit, tracking);
  return buf;
}

}  // namespace hdrive::log
