// hdrive log: list, export, plot a run log and compute its loop-quality figures.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <unistd.h>
#include <sys/wait.h>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/log/csv_export.h"
#include "hdrive/log/log_reader.h"
#include "hdrive/log/mat_export.h"
#include "hdrive/log/mcap_export.h"
#include "hdrive/log/run_quality.h"
#include "hdrive/nodes/simulation_config.h"
#include "hdrive/runtime/data_dir.h"
#include "hdrive/runtime/process.h"
#include "subcommands.h"

#include <yaml-cpp/yaml.h>

namespace hdrive::tool {
namespace {

int log_topics(int argc, const char* const* argv) {
  std::string file;
  cli::ArgParser p("hdrive log topics", "Lists the topic tables of a run log with their row counts.");
  p.positional("FILE", &file, "run log (SQLite)");
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  const log::LogReader reader(file);
  for (const auto& t : reader.topics()) std::printf("%s\t%zu rows\n", t.c_str(), reader.read(t).rows());
  return 0;
}

int export_topic(int argc, const char* const* argv) {
  std::string file, topic, format = "csv", out;
  cli::ArgParser p("hdrive log export",
                   "Writes one topic of a run log as CSV (header row) or MATLAB .mat, or the whole run as MCAP\n"
                   "(one JSON channel per topic, chunked and indexed, the run's configuration and events as\n"
                   "metadata) for Foxglove, Lichtblick and PlotJuggler.");
  p.positional("FILE", &file, "run log (SQLite)");
  p.option("topic", &topic, "NAME", "topic table, e.g. plant_truth (required for csv and mat; see hdrive log topics)");
  p.choice("format", &format, {"csv", "mat", "mcap"}, "output format (default csv)");
  p.option("out", &out, "PATH", "output file (default: stdout for csv; TOPIC.mat for mat; FILE with .mcap for mcap)");
  p.epilog("Example: hdrive log export run.db --format mcap --out run.mcap");
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  const log::LogReader reader(file);
  if (format == "mcap") {
    const std::string path = out.empty() ? std::filesystem::path(file).replace_extension(".mcap").string() : out;
    std::ofstream o(path, std::ios::binary | std::ios::trunc);
    if (!o) {
      std::cerr << "hdrive log export: cannot write " << path << "\n";
      return 1;
    }
    log::export_mcap(reader, o);
    std::fprintf(stderr, "hdrive log export: wrote %s\n", path.c_str());
    return 0;
  }
  if (topic.empty()) {
    std::cerr << "hdrive log export: --topic is required for csv and mat (try 'hdrive log topics " << file << "')\n";
    return 2;
  }
  if (format == "mat") {
    log::export_mat(reader, topic, out.empty() ? topic + ".mat" : out);
  } else {
    write_output(out, [&](std::ostream& o) { log::export_csv(reader, topic, o); });
  }
  return 0;
}

std::string plot_script() {
  if (const char* env = std::getenv("HDRIVE_PLOT_SCRIPT")) return env;
  return runtime::data_path("scripts/plot_run.py");
}

int plot(int argc, const char* const* argv) {
  std::string file, out = ".";
  cli::ArgParser p("hdrive log plot",
                   "Draws the report's figures for a run as PNG files (states with references like\n"
                   "Figures 4.1/4.3; tracking errors and currents like 4.2/4.4; servo errors) and the residual\n"
                   "motion's Welch spectrum like A.9 (spectrum.png, from spectrum.csv: see hdrive log spectrum).");
  p.positional("FILE", &file, "run log (SQLite)");
  p.option("out", &out, "DIR", "output directory (default .)");
  p.epilog("Uses python3 with matplotlib (Debian: python3-matplotlib); the script is scripts/plot_run.py\n"
           "(override with HDRIVE_PLOT_SCRIPT).");
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  const std::string script = plot_script();
  // The spectrum comes from the tested C++ Welch (no numpy); a log too short for one segment
  // gets no spectrum.png, the other figures still.
  std::string spectrum_csv;
  try {
    const log::LogReader reader(file);
    const LogSpectrum s = log_spectrum(reader, default_spectrum_request(reader));
    std::filesystem::create_directories(out);
    spectrum_csv = out + "/spectrum.csv";
    write_output(spectrum_csv, [&](std::ostream& o) { write_spectrum_csv(s, o); });
  } catch (const std::exception& e) {  // the script reports an unreadable log itself
    std::fprintf(stderr, "hdrive log plot: no spectrum.png: %s\n", e.what());
    spectrum_csv.clear();
  }
  // Debian's interpreter has python3-matplotlib; a python3 earlier on PATH (pyenv, venv) may not.
  const char* python = access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
  std::vector<std::string> command{python, script, file, "--out", out};
  if (!spectrum_csv.empty()) command.insert(command.end(), {"--spectrum", spectrum_csv});
  const runtime::ExitStatus s = runtime::run(command);
  return s.exited ? s.code : 1;
}

int quality(int argc, const char* const* argv) {
  std::string file;
  double transient = 2.0, limit = 0.0;
  cli::ArgParser p("hdrive log quality",
                   "Loop-quality figures of a graph run as one JSON object: measured samples, missing and late\n"
                   "commands, cycles at the current limit and the tracking error p99 after the transient\n"
                   "(docs/log-format.md \"Loop quality\").");
  p.positional("FILE", &file, "run log (SQLite) with measured_state, current_command, supervisor_telemetry");
  p.option("transient", &transient, "S", "seconds after the experiment's start left out (default 2)", 0.0, 1e6);
  p.option("current-limit", &limit, "A", "amplifier limit (default: the one the run's servo applied, from the log)", 0.0, 1e9);
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  const log::LogReader reader(file);
  log::QualityOptions options;
  options.transient = transient;
  options.current_limit = limit > 0.0 ? limit : logged_current_limit(reader);
  std::printf("%s\n", log::quality_json(log::run_quality(log::read_quality_tables(reader), options)).c_str());
  return 0;
}

}  // namespace

void write_output(const std::string& path, const std::function<void(std::ostream&)>& write) {
  if (path.empty()) {
    write(std::cout);
    return;
  }
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  write(f);
}

double logged_current_limit(const log::LogReader& reader) {
  // The servo's limit as the services derive it (sim_node_config): services.servo of the
  // deployment file the logger stored, else the controller a `hdrive simulate` log names.
  nodes::SimulationConfig c;
  if (const auto config = reader.meta("config")) {
    const YAML::Node servo = YAML::Load(*config)["services"]["servo"];
    if (servo && servo["current_limit"]) c.current_limit = servo["current_limit"].as<double>();
    if (servo && servo["controller"] && servo["controller"].as<std::string>() == "ideal") c.controller = nodes::ControllerKind::ideal;
  } else if (reader.meta("controller") == std::optional<std::string>("ideal")) {
    c.controller = nodes::ControllerKind::ideal;
  }
  return nodes::sim_node_config(c).current_limit;
}

int log(int argc, const char* const* argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  if (what == "topics") return log_topics(argc - 1, argv + 1);
  if (what == "export") return export_topic(argc - 1, argv + 1);
  if (what == "plot") return plot(argc - 1, argv + 1);
  if (what == "quality") return quality(argc - 1, argv + 1);
  if (what == "spectrum") return log_spectrum_command(argc - 1, argv + 1);
  if (what == "play") return play(argc - 1, argv + 1);
  const bool help = what == "-h" || what == "--help";
  std::fprintf(help ? stdout : stderr,
               "usage: hdrive log topics|export|plot|quality|spectrum|play FILE [options]\n"
               "  topics   list the topic tables\n"
               "  export   one topic as CSV or MATLAB .mat, or the whole run as MCAP\n"
               "  plot     the report's figures as PNG files\n"
               "  quality  missing and late commands, limit cycles, tracking p99 (JSON)\n"
               "  spectrum Welch power spectrum of the residual motion (A.5, Figure A.9)\n"
               "  play     publish the run onto DDS again, at its pace, faster or stepped\n");
  if (!help && !what.empty()) std::fprintf(stderr, "hdrive log: unknown action '%s'\n", what.c_str());
  return help ? 0 : 2;
}

}  // namespace hdrive::tool
