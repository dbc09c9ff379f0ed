// Benchmarks of coverage's combinatorial core: greedy set cover and the (A)TSP solvers over
// random instances shaped like the ones coverage produces.

#include <benchmark/benchmark.h>

#include "tauex/core/random.hpp"
#include "tauex/coverage/set_cover.hpp"
#include "tauex/coverage/tour_improvement.hpp"
#include "tauex/coverage/tsp.hpp"

namespace {

using tauex::MatX;
using tauex::coverage::TourKind;

// Euclidean distances between n random points of [0, 1]^6 (symmetric, metric).
MatX metricInstance(std::size_t n, std::uint64_t seed) {
  tauex::Rng rng(seed);
  MatX p(static_cast<Eigen::Index>(n), 6);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    for (Eigen::Index d = 0; d < 6; ++d) p(i, d) = rng.uniform01();
  }
  MatX w(p.rows(), p.rows());
  for (Eigen::Index i = 0; i < w.rows(); ++i) {
    for (Eigen::Index j = 0; j < w.cols(); ++j) w(i, j) = (p.row(i) - p.row(j)).norm();
  }
  return w;
}

// The metric instance plus an ISTA-like holding charge that depends on the edge's ends.
MatX gravityLikeInstance(std::size_t n, std::uint64_t seed) {
  MatX w = metricInstance(n, seed);
  tauex::Rng rng(seed + 1000);
  tauex::VecX h(w.rows());
  for (Eigen::Index i = 0; i < h.size(); ++i) h[i] = rng.uniform01();
  for (Eigen::Index i = 0; i < w.rows(); ++i) {
    for (Eigen::Index j = 0; j < w.cols(); ++j) {
      if (i != j) w(i, j) += 0.2 + 0.6 * h[i] + 0.2 * h[j];
    }
  }
  return w;
}

void BM_HeldKarpOpen(benchmark::State& state) {
  const MatX w = gravityLikeInstance(static_cast<std::size_t>(state.range(0)), 1);
  for (auto _ : state) {
    benchmark::DoNotOptimize(tauex::coverage::heldKarpTour(w, TourKind::kOpen).cost);
  }
}
BENCHMARK(BM_HeldKarpOpen)->Arg(10)->Arg(12)->Arg(16)->Unit(benchmark::kMillisecond);

void BM_ChristofidesOpen(benchmark::State& state) {
  const MatX w = metricInstance(static_cast<std::size_t>(state.range(0)), 2);
  tauex::coverage::Tour tour;
  for (auto _ : state) {
    tour = tauex::coverage::christofidesTour(w, TourKind::kOpen);
    benchmark::DoNotOptimize(tour.cost);
  }
  state.counters["cost/construction"] = tour.cost / tour.construction_cost;
}
BENCHMARK(BM_ChristofidesOpen)->Arg(10)->Arg(50)->Arg(200)->Unit(benchmark::kMillisecond);

void BM_AsymmetricOpen(benchmark::State& state) {
  const MatX w = gravityLikeInstance(static_cast<std::size_t>(state.range(0)), 3);
  tauex::coverage::Tour tour;
  for (auto _ : state) {
    tour = tauex::coverage::asymmetricTour(w, TourKind::kOpen);
    benchmark::DoNotOptimize(tour.cost);
  }
  state.counters["cost/construction"] = tour.cost / tour.construction_cost;
  state.counters["cost/nn_from_0"] =
      tour.cost /
      tauex::coverage::tourCost(w, tauex::coverage::nearestNeighbourTour(w, 0), TourKind::kOpen);
}
BENCHMARK(BM_AsymmetricOpen)->Arg(10)->Arg(50)->Arg(200)->Unit(benchmark::kMillisecond);

// K candidate sets (tree nodes) over a goal region of `universe` cells, each a random
// contiguous-ish patch as a sensor view would give.
void BM_GreedySetCover(benchmark::State& state) {
  const auto candidates_count = static_cast<std::size_t>(state.range(0));
  constexpr std::size_t kUniverse = 20000;
  tauex::Rng rng(4);
  std::vector<std::vector<tauex::coverage::ElementId>> candidates(candidates_count);
  for (auto& set : candidates) {
    const std::size_t start = rng.below(kUniverse);
    const std::size_t size = 100 + rng.below(900);
    for (std::size_t i = 0; i < size; ++i) {
      set.push_back(
          static_cast<tauex::coverage::ElementId>((start + i * (1 + rng.below(3))) % kUniverse));
    }
  }
  std::size_t chosen = 0;
  for (auto _ : state) {
    const auto result = tauex::coverage::greedySetCover(kUniverse, candidates);
    chosen = result.chosen.size();
    benchmark::DoNotOptimize(result.covered_count);
  }
  state.counters["chosen"] = static_cast<double>(chosen);
}
BENCHMARK(BM_GreedySetCover)->Arg(300)->Arg(3000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
