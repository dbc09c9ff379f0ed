// Micro-benchmarks of the foundation: RNG draws, forward kinematics of arm6.

#include <benchmark/benchmark.h>

#include "tauex/core/random.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/robot/kinematics.hpp"

namespace {

void BM_RngUniform(benchmark::State& state) {
  tauex::Rng rng(1);
  double acc = 0;
  for (auto _ : state) acc += rng.uniform01();
  benchmark::DoNotOptimize(acc);
}
BENCHMARK(BM_RngUniform);

void BM_ForwardKinematicsArm6(benchmark::State& state) {
  const auto catalog = tauex::io::Catalog::load(tauex::io::Catalog::defaultDir());
  const auto robot = catalog.robot("arm6");
  std::vector<tauex::Pose> poses;
  tauex::VecX q = robot->home();
  for (auto _ : state) {
    tauex::robot::linkPoses(*robot, q, poses);
    benchmark::DoNotOptimize(poses.data());
  }
}
BENCHMARK(BM_ForwardKinematicsArm6);

}  // namespace

BENCHMARK_MAIN();
