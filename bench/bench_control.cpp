// Google Benchmark cases for the per-sample control calls (run by scripts/bench, not CTest).
#include <benchmark/benchmark.h>

#include <numbers>

#include "hdrive/control/circle_trajectory.h"
#include "hdrive/control/experiments.h"
#include "hdrive/control/high_level_controller.h"
#include "hdrive/control/io_linearizing_law.h"
#include "hdrive/control/servo_filter.h"
#include "hdrive/control/servo_loop3.h"
#include "hdrive/control/third_order_profile.h"

namespace hdrive {
namespace {

void BM_IoLinearizingCurrents(benchmark::State& state) {
  const Rigid3Params p;
  Rigid3State x;
  x << 0.1, -0.05, 0.7, 0.2, -0.1, 3.0;
  Vec2 nu{1.0, -2.0};
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(io_linearizing_currents(p, x, nu));
    x(2) += 1e-6;
  }
}
BENCHMARK(BM_IoLinearizingCurrents);

void BM_HighLevelControllerStep(benchmark::State& state) {
  HighLevelController c(HighLevelConfig{});
  const CircleTrajectory circle;
  Rigid3State x;
  x << 0.16, 0.24, std::numbers::pi / 2.0, 0.0, 0.0, 0.0;
  c.reset(x);
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.step(x, circle.sample(t)));
    t += 5e-4;
  }
}
BENCHMARK(BM_HighLevelControllerStep);

void BM_ServoFilterStep(benchmark::State& state) {
  ServoSpec s;
  s.mass = Rigid3Params{}.m_x;
  ServoFilter f(design_servo(s), 5.0);
  double e = 1e-5;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.step(e, 0.1));
    e = -e;
  }
}
BENCHMARK(BM_ServoFilterStep);

void BM_ServoLoop3Step(benchmark::State& state) {
  ServoLoop3 loop(default_servo_loop3_config(Rigid3Params{}, 5e-4));
  MachinePosition set{0.3, 0.5, 0.5, 0.0};
  const MachinePosition meas{0.3, 0.5, 0.5, 0.0};
  const MachineCurrents ff{0.1, 0.2, 0.2};
  for (auto _ : state) {
    set.x = -set.x;
    benchmark::DoNotOptimize(loop.step(set, meas, ff));
  }
}
BENCHMARK(BM_ServoLoop3Step);

void BM_ThirdOrderProfileSample(benchmark::State& state) {
  const Experiment e = constant_experiment(5e-4);
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(e.reference->sample(t));
    t = t > 0.6 ? 0.0 : t + 5e-4;
  }
}
BENCHMARK(BM_ThirdOrderProfileSample);

void BM_CircleSample(benchmark::State& state) {
  const CircleTrajectory c;
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.sample(t));
    t += 5e-4;
  }
}
BENCHMARK(BM_CircleSample);

}  // namespace
}  // namespace hdrive

BENCHMARK_MAIN();
