// Dynamics on arm6, side by side: Simbody inverse dynamics, the fast RNEA kernel, the mass
// matrix and bias torques of forward dynamics, one ISTA edge, and the true-energy simulation
// (reported per simulated second).

#include <benchmark/benchmark.h>

#include "tauex/core/random.hpp"
#include "tauex/cost/energy.hpp"
#include "tauex/cost/ista.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/robot/rnea.hpp"
#include "tauex/robot/simbody_model.hpp"

namespace {

using tauex::VecX;

std::shared_ptr<const tauex::robot::RobotModel> arm6() {
  static const auto robot =
      tauex::io::Catalog::load(tauex::io::Catalog::defaultDir()).robot("arm6");
  return robot;
}

// A fixed pool of random states within the limits, so every benchmark sees the same inputs.
struct States {
  std::vector<VecX> q, qd, qdd;
  explicit States(const tauex::robot::RobotModel& m, int count = 256) {
    tauex::Rng rng(42);
    for (int k = 0; k < count; ++k) {
      VecX a(m.dof()), b(m.dof()), c(m.dof());
      for (int i = 0; i < m.dof(); ++i) {
        a[i] = rng.uniform(m.lowerLimits()[i], m.upperLimits()[i]);
        b[i] = rng.uniform(-2.0, 2.0);
        c[i] = rng.uniform(-10.0, 10.0);
      }
      q.push_back(a);
      qd.push_back(b);
      qdd.push_back(c);
    }
  }
};

void BM_SimbodyInverseDynamics(benchmark::State& state) {
  tauex::robot::SimbodyModel sim(*arm6());
  const States s(*arm6());
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sim.inverseDynamics(s.q[k], s.qd[k], s.qdd[k]));
    k = (k + 1) % s.q.size();
  }
}
BENCHMARK(BM_SimbodyInverseDynamics)->Unit(benchmark::kMicrosecond);

void BM_FastInverseDynamics(benchmark::State& state) {
  const tauex::robot::Rnea rnea(*arm6());
  const States s(*arm6());
  tauex::robot::JointVec tau;
  std::size_t k = 0;
  for (auto _ : state) {
    rnea.inverseDynamics(s.q[k], s.qd[k], s.qdd[k], tau);
    benchmark::DoNotOptimize(tau.data());
    k = (k + 1) % s.q.size();
  }
}
BENCHMARK(BM_FastInverseDynamics)->Unit(benchmark::kMicrosecond);

// What forward dynamics evaluates four times per 1 kHz step: the mass matrix and the bias
// torques, computed apart (arg 0) or at once with each joint's rotation shared (arg 1, what
// ForwardDynamics does).
void BM_MassMatrixAndBias(benchmark::State& state) {
  const tauex::robot::Rnea rnea(*arm6());
  const States s(*arm6());
  tauex::robot::JointMat m;
  tauex::robot::JointVec bias;
  std::size_t k = 0;
  for (auto _ : state) {
    if (state.range(0) == 0) {
      rnea.massMatrix(s.q[k], m);
      rnea.biasTorques(s.q[k], s.qd[k], bias);
    } else {
      rnea.massMatrixAndBias(s.q[k], s.qd[k], m, bias);
    }
    benchmark::DoNotOptimize(m.data());
    benchmark::DoNotOptimize(bias.data());
    k = (k + 1) % s.q.size();
  }
}
BENCHMARK(BM_MassMatrixAndBias)->ArgName("shared")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_IstaEdge(benchmark::State& state) {
  const tauex::cost::IstaCost ista(arm6());
  const States s(*arm6());
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ista.edgeCost(s.q[k], s.q[(k + 1) % s.q.size()]));
    k = (k + 1) % s.q.size();
  }
}
BENCHMARK(BM_IstaEdge)->Unit(benchmark::kMicrosecond);

// One execution of a 3-vertex path at 0.8 rad/s on the Simbody reference plant (arg 0) or the
// fast plant (arg 1); the counter gives ms (CPU) per simulated second.
void BM_TrueEnergySimulation(benchmark::State& state) {
  const auto robot = arm6();
  VecX b = robot->home(), c = robot->home();
  b[0] += 0.5;
  b[1] -= 0.4;
  b[3] -= 0.8;
  c[2] += 0.6;
  c[4] += 0.5;
  const std::vector<VecX> path = {robot->home(), b, c};
  tauex::cost::ExecutionOptions options;
  options.speed = 0.8;
  options.record_every = 0;
  options.dynamics = state.range(0) == 0 ? tauex::cost::ExecutionOptions::Dynamics::kSimbody
                                         : tauex::cost::ExecutionOptions::Dynamics::kFast;
  double simulated = 0.0;
  for (auto _ : state) {
    const auto r = tauex::cost::executePath(*robot, path, options);
    benchmark::DoNotOptimize(r.energy);
    simulated += r.duration;
  }
  state.counters["sim_s_per_iter"] = simulated / static_cast<double>(state.iterations());
  // kIsRate | kInvert gives elapsed / value: with value = simulated / 1000, ms per second.
  state.counters["ms_per_sim_s"] = benchmark::Counter(
      simulated * 1e-3, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TrueEnergySimulation)->ArgName("fast")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
