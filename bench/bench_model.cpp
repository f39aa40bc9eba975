// Benchmarks of the plant models: one RK4 control step of rigid3 (3.2) and tilt4 (Appendix B),
// a plant step with sub-steps, the central-difference linearisations, the digital twin's step
// (sim/params/rig.yaml) next to the 2 kHz loop period, and hdrive simulate's closed-loop step
// without a log, with the full log and with a study's reduced log (issue 16's targets: >= 200x
// and >= 1000x real time; the counter realtime_x is simulated s per wall s).
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <unistd.h>

#include "hdrive/model/analysis/controllability.h"
#include "hdrive/model/analysis/linearisation.h"
#include "hdrive/model/plant.h"
#include "hdrive/model/rk4.h"
#include "hdrive/params/plant_params.h"
#include "hdrive/sim/closed_loop.h"
#include "hdrive/sim/logged_run.h"
#include "hdrive/sim/run_log.h"
#include "hdrive/twin/twin_plant.h"

namespace {

using namespace hdrive;

void BM_Rigid3Rk4Step(benchmark::State& state) {
  const Rigid3Params p;
  const auto f = [&p](const Rigid3State& x, const Vec2& u) { return rigid3_derivative(p, x, u); };
  Rigid3State x;
  x << 0.16, 0.24, 1.5, 0.1, -0.2, 3.0;
  const Vec2 u{0.3, -0.2};
  for (auto _ : state) {
    x = rk4_step(f, x, u, 1e-3);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_Rigid3Rk4Step);

void BM_Tilt4Rk4Step(benchmark::State& state) {
  Tilt4Params p;
  p.friction = Rigid3Params{}.friction;
  const auto f = [&p](const Tilt4State& x, const Vec3& u) { return tilt4_derivative(p, x, u); };
  Tilt4State x;
  x << 0.1, 0.001, 0.35, 1.5, 0.1, 0.0, -0.2, 3.0;
  const Vec3 u{0.3, 0.31, -0.2};
  for (auto _ : state) {
    x = rk4_step(f, x, u, 1e-3);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_Tilt4Rk4Step);

void BM_Tilt4PlantStep4Substeps(benchmark::State& state) {
  Tilt4Plant plant(Tilt4Params{}, MachineGeometry{}, 4);
  plant.reset(LinkState{Vec3{0.16, 0.24, 1.5}, Vec3{0.0, 0.0, 3.0}});
  const MachineCurrents u{-0.2, 0.3, 0.3};
  for (auto _ : state) {
    benchmark::DoNotOptimize(plant.step(u, 1e-3));
  }
}
BENCHMARK(BM_Tilt4PlantStep4Substeps);

void BM_Rigid3Linearisation(benchmark::State& state) {
  const Rigid3Params p;
  Rigid3State x;
  x << 0.16, 0.24, 1.5, 0.1, -0.2, 3.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rigid3_linearisation(p, x, Vec2::Zero()));
  }
}
BENCHMARK(BM_Rigid3Linearisation);

void BM_Tilt4LinearisationAndRank(benchmark::State& state) {
  const Tilt4Params p;
  Tilt4State x = Tilt4State::Zero();
  x(2) = p.D;
  for (auto _ : state) {
    const auto lin = tilt4_linearisation(p, x, Vec3::Zero());
    benchmark::DoNotOptimize(numerical_rank(controllability_matrix(lin.A, lin.B)));
  }
}
BENCHMARK(BM_Tilt4LinearisationAndRank);

constexpr double kLoopPeriod = 5e-4;  // [s] the graph's 2 kHz

/// The twin as the simulator service builds it from sim/params/rig.yaml: one control period.
void BM_TwinPlantStepRig(benchmark::State& state, bool tilt4) {
  PlantParams rig = load_plant_params(std::string(HDRIVE_SOURCE_DIR) + "/sim/params/rig.yaml");
  nodes::SimulationConfig c;
  c.plant = tilt4 ? nodes::PlantKind::tilt4 : nodes::PlantKind::rigid3;
  c.tilt4 = rig.tilt4;
  c.twin = rig.effects;
  auto plant = nodes::make_plant(c);
  plant->reset(LinkState{Vec3{0.16, 0.24, 1.5}, Vec3{0.0, 0.0, 3.0}});
  const MachineCurrents u{-0.2, 0.3, 0.31};
  for (auto _ : state) {
    benchmark::DoNotOptimize(plant->step(u, kLoopPeriod));
  }
  state.counters["loop_period_us"] = kLoopPeriod * 1e6;
}
BENCHMARK_CAPTURE(BM_TwinPlantStepRig, tilt4, true);
BENCHMARK_CAPTURE(BM_TwinPlantStepRig, rigid3, false);

/// hdrive simulate's run (Appendix A's chained run, 40 s at 2 kHz): one whole run per iteration,
/// as run_logged writes it (file created, every sample the options keep, the log closed), or
/// without a log (`tables` null: the in-process loop alone, the baseline and the floor). The
/// counter realtime_x is simulated s per wall s of these runs. Issue 16's targets: >= 200x with
/// the full log, >= 1000x with a study's reduced log. Run the four interleaved, best of several
/// (docs/performance.md): --benchmark_filter=Simulate --benchmark_repetitions=5
/// --benchmark_enable_random_interleaving=true.
void simulate_runs(benchmark::State& state, const std::optional<sim::RunLogOptions>& tables, bool direct_pages = true) {
  nodes::SimulationConfig c;
  c.controller = nodes::ControllerKind::chained;
  c.experiment = "stabilise";
  const std::string path = (std::filesystem::temp_directory_path() / ("hdrive-bench-run-" + std::to_string(::getpid()) + ".db")).string();
  sim::LoggedRunOptions options;
  options.overwrite = true;
  options.direct_pages = direct_pages;
  if (tables) options.log = *tables;
  double simulated = 0.0, wall = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    if (tables) {
      const sim::LoggedRun r = sim::run_logged(c, path, options);
      simulated += r.simulated;
    } else {
      sim::ClosedLoop loop(c);
      sim::SampleRecord r;
      while (loop.step(r)) benchmark::DoNotOptimize(r);
      simulated += loop.duration();
    }
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  std::filesystem::remove(path);
  state.counters["realtime_x"] = simulated / wall;
}

void BM_SimulateChainedNoLog(benchmark::State& state) { simulate_runs(state, std::nullopt); }
BENCHMARK(BM_SimulateChainedNoLog)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_SimulateChainedFullLog(benchmark::State& state) { simulate_runs(state, sim::RunLogOptions{}); }
BENCHMARK(BM_SimulateChainedFullLog)->Unit(benchmark::kMillisecond)->UseRealTime();
// The full log through SQLite's INSERT statements (64-row batches), the writer before direct pages.
void BM_SimulateChainedFullLogInsert(benchmark::State& state) { simulate_runs(state, sim::RunLogOptions{}, false); }
BENCHMARK(BM_SimulateChainedFullLogInsert)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_SimulateChainedStudyLog(benchmark::State& state) {
  simulate_runs(state, sim::RunLogOptions{.tables = {"current_command", "plant_truth"}, .every = 1});
}
BENCHMARK(BM_SimulateChainedStudyLog)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_SimulateChainedTruthEvery100(benchmark::State& state) {
  simulate_runs(state, sim::RunLogOptions{.tables = {"plant_truth"}, .every = 100});
}
BENCHMARK(BM_SimulateChainedTruthEvery100)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
