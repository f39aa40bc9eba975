// Benchmarks of the plant models: one RK4 control step of rigid3 (3.2) and tilt4 (Appendix B),
// a plant step with sub-steps, and the central-difference linearisations.
#include <benchmark/benchmark.h>

#include "hdrive/model/analysis/controllability.h"
#include "hdrive/model/analysis/linearisation.h"
#include "hdrive/model/plant.h"
#include "hdrive/model/rk4.h"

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

}  // namespace

BENCHMARK_MAIN();
