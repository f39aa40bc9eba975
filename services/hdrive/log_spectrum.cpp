// hdrive log spectrum: Welch power spectrum of a run's residual motion (Figure A.9), with the
// frequencies the run's configuration predicts marked (docs/twin.md "Welch spectrum").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/control/chained_form_controller.h"
#include "hdrive/log/log_reader.h"
#include "hdrive/params/plant_params.h"
#include "hdrive/twin/welch.h"
#include "subcommands.h"

#include <yaml-cpp/yaml.h>

namespace hdrive::tool {
namespace {

// A.5: "a frequency resolution of 1/1024 [of fs] ..., using 512 samples overlap and ... a Hann
// window": segments of 1024 samples, 512 shared with the next.
constexpr std::size_t kSegment = 1024;
constexpr std::size_t kOverlap = 512;
// Harmonics of the chained form's frequency marked: Figure A.9 marks them across the band where
// the rig's resonances (85, 155 Hz) lie; 50 x 4 Hz = 200 Hz with Table A.1's eps.
constexpr int kHarmonics = 50;

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

bool chained_run(const log::LogReader& reader) {
  if (reader.meta("controller") == std::optional<std::string>("chained")) return true;
  if (const auto config = reader.meta("config")) {
    const YAML::Node c = YAML::Load(*config)["services"]["servo"]["controller"];
    return c && c.as<std::string>() == "chained";
  }
  return false;
}

/// The period eps of the chained form's time-varying term: meta chained_eps (hdrive simulate),
/// else Table A.1's default (the deployment file does not set it).
double chained_eps(const log::LogReader& reader) {
  if (const auto eps = reader.meta("chained_eps")) return std::stod(*eps);
  return ChainedGains{}.eps;
}

std::vector<SpectrumMark> marks(const log::LogReader& reader, double fs) {
  std::vector<SpectrumMark> out;
  if (chained_run(reader)) {
    // omega = 2 pi / eps [rad/s] (chained_form_controller.h): the term repeats at 1/eps Hz.
    const double f1 = 1.0 / chained_eps(reader);
    for (int k = 1; k <= kHarmonics && k * f1 < fs / 2; ++k) {
      out.push_back({k == 1 ? "1/eps" : std::to_string(k) + "/eps", k * f1});
    }
  }
  if (const auto params = reader.meta("plant_params")) {
    const PlantParams p = parse_plant_params(*params, reader.path() + " meta plant_params");
    for (std::size_t i = 0; i < p.effects.modes.size(); ++i) {
      const auto& m = p.effects.modes[i];
      if (m.frequency > 0.0 && (m.gain_x > 0.0 || m.gain_y > 0.0)) {
        out.push_back({"mode " + std::to_string(i + 1), m.frequency});
      }
    }
  }
  return out;
}

}  // namespace

SpectrumRequest default_spectrum_request(const log::LogReader& reader) {
  SpectrumRequest r;
  const auto topics = reader.topics();
  const auto has = [&](const char* t) { return std::find(topics.begin(), topics.end(), t) != topics.end(); };
  if (chained_run(reader)) {
    // Figure A.9: r_x, r_y, theta as measured (x = r_x, y1 = r_y up to the beam's tilt); from
    // half-way, on the orbit A.5 describes.
    r.topic = "measured_state";
    r.columns = {"x", "y1", "theta"};
    r.from = -1.0;
  } else if (has("servo_telemetry")) {
    r.topic = "servo_telemetry";
    r.columns = {"e_x", "e_y1", "e_y2"};
  } else {
    r.topic = "supervisor_telemetry";
    r.columns = {"e_r_x", "e_r_y"};
  }
  return r;
}

LogSpectrum log_spectrum(const log::LogReader& reader, const SpectrumRequest& request) {
  const log::TableData table = reader.read(request.topic);
  const std::vector<double>& t = table.column("t").values;
  std::vector<const std::vector<double>*> values;  // every column named before any length check
  for (const auto& name : request.columns) values.push_back(&table.column(name).values);
  if (values.empty()) throw std::invalid_argument("no column to analyse");
  if (t.size() < 2) throw std::invalid_argument(request.topic + " has fewer than two rows");
  LogSpectrum s;
  s.topic = request.topic;
  s.from = request.from >= 0.0 ? request.from : t.front() + 0.5 * (t.back() - t.front());
  const auto first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), s.from) - t.begin());
  s.samples = t.size() - first;
  if (s.samples < kSegment) {
    throw std::invalid_argument(request.topic + " has " + std::to_string(s.samples) + " rows from t = " +
                                std::to_string(s.from) + " s, fewer than one Welch segment (" +
                                std::to_string(kSegment) + ")");
  }
  s.fs = static_cast<double>(s.samples - 1) / (t.back() - t[first]);
  for (std::size_t c = 0; c < values.size(); ++c) {
    const std::string& name = request.columns[c];
    const std::span<const double> x(values[c]->data() + first, s.samples);
    if (std::any_of(x.begin(), x.end(), [](double e) { return !std::isfinite(e); })) {
      throw std::invalid_argument(request.topic + "." + name + " has non-finite values after t = " +
                                  std::to_string(s.from) + " s");
    }
    s.columns.push_back(name);
    s.spectra.push_back(twin::welch(x, s.fs, kSegment, kOverlap));
  }
  s.marks = marks(reader, s.fs);
  return s;
}

void write_spectrum_csv(const LogSpectrum& s, std::ostream& out) {
  char line[256];
  std::snprintf(line, sizeof line,
                "# welch: %s from t = %.6g s, %zu samples at %.6g Hz, Hann, segment %zu, overlap %zu, "
                "resolution %.6g Hz\n",
                s.topic.c_str(), s.from, s.samples, s.fs, kSegment, kOverlap, s.fs / static_cast<double>(kSegment));
  out << line;
  for (const auto& m : s.marks) {
    std::snprintf(line, sizeof line, "# mark,%s,%.17g\n", m.label.c_str(), m.frequency);
    out << line;
  }
  out << "f";
  for (const auto& c : s.columns) out << "," << c;
  out << "\n";
  const std::size_t bins = s.spectra.front().frequency.size();
  for (std::size_t j = 0; j < bins; ++j) {
    std::snprintf(line, sizeof line, "%.17g", s.spectra.front().frequency[j]);
    out << line;
    for (const auto& p : s.spectra) {
      std::snprintf(line, sizeof line, ",%.17g", p.power[j]);
      out << line;
    }
    out << "\n";
  }
}

int log_spectrum_command(int argc, const char* const* argv) {
  std::string file, topic, columns, out;
  double from = -1.0;  // unset: the request's default
  bool csv = false;
  cli::ArgParser p("hdrive log spectrum",
                   "Welch power spectrum (Hann window, 1024-sample segments, 512 overlap: the report's A.5)\n"
                   "of a run's residual motion, with the chained form's frequency 1/eps and its harmonics and\n"
                   "the twin's flexible modes marked when the log's meta configures them.");
  p.positional("FILE", &file, "run log (SQLite)");
  p.option("topic", &topic, "NAME", "table (default: measured_state for a chained run, else servo_telemetry)");
  p.option("column", &columns, "A,B", "columns (default: x,y1,theta for chained, else e_x,e_y1,e_y2)");
  p.option("from", &from, "S", "analyse rows from this time (default: half the run for chained, else 2 s)", 0.0, 1e9);
  p.flag("csv", &csv, "the whole spectrum as CSV (f and one power column each; '# mark,LABEL,HZ' lines)");
  p.option("out", &out, "PATH", "write the CSV here instead of stdout (with --csv)");
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  const log::LogReader reader(file);
  SpectrumRequest request = default_spectrum_request(reader);
  if (!topic.empty()) request.topic = topic;
  if (!columns.empty()) request.columns = split(columns);
  if (from >= 0.0) request.from = from;
  const LogSpectrum s = log_spectrum(reader, request);
  if (csv) {
    write_output(out, [&](std::ostream& o) { write_spectrum_csv(s, o); });
    return 0;
  }
  std::printf("%s from t = %.6g s: %zu samples at %.6g Hz, resolution %.6g Hz\n", s.topic.c_str(), s.from,
              s.samples, s.fs, s.fs / static_cast<double>(kSegment));
  for (std::size_t c = 0; c < s.columns.size(); ++c) {
    const auto& sp = s.spectra[c];
    const auto peak = std::max_element(sp.power.begin() + 1, sp.power.end()) - sp.power.begin();
    std::printf("%-8s peak %.6g Hz, %.4g /Hz\n", s.columns[c].c_str(), sp.frequency[peak], sp.power[peak]);
  }
  for (const auto& m : s.marks) std::printf("mark %-8s %.6g Hz\n", m.label.c_str(), m.frequency);
  return 0;
}

}  // namespace hdrive::tool
