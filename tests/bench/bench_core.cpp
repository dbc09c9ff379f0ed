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

// The same poses as Eigen's Transform operations chain them, joint by joint (the definition
// linkPoses is tested against bitwise: LinkPosesAreEachJointsTransformChainedBitwise).
void BM_ForwardKinematicsArm6TransformChain(benchmark::State& state) {
  const auto catalog = tauex::io::Catalog::load(tauex::io::Catalog::defaultDir());
  const auto robot = catalog.robot("arm6");
  std::vector<tauex::Pose> poses(robot->joints().size());
  tauex::VecX q = robot->home();
  for (auto _ : state) {
    for (std::size_t j = 0; j < poses.size(); ++j) {
      const tauex::robot::Joint& jt = robot->joints()[j];
      const int i = robot->planningIndex(static_cast<int>(j));
      tauex::Pose X_PL = jt.X_PJ;
      X_PL.rotate(Eigen::AngleAxisd(i >= 0 ? q[i] : jt.fixed_position, jt.axis));
      poses[j] = jt.parent < 0 ? X_PL : poses[static_cast<std::size_t>(jt.parent)] * X_PL;
    }
    benchmark::DoNotOptimize(poses.data());
  }
}
BENCHMARK(BM_ForwardKinematicsArm6TransformChain);

}  // namespace

BENCHMARK_MAIN();
