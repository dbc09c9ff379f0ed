// Our RRT* against OMPL 1.5.2's RRTstar on the four-spheres scene, side by side: the same
// validity checker (wrapped as an OMPL StateValidityChecker and MotionValidator), the same cost
// (wrapped as an OMPL OptimizationObjective, asymmetric for ISTA), the same step (range), goal
// region, goal bias and r-disc neighbourhood, 3000 iterations from the same start/goal pairs.
// Counters: planner iterations per CPU second (the machine is shared, so wall time is noisy),
// best cost after 3000 iterations, tree size; and state-validity checks per second of our
// checker. After the benchmarks, a paired comparison of the best costs per start/goal pair
// (mean ratio ours / OMPL with its standard error, and how many pairs each planner won).
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "tauex/core/random.hpp"
#include "tauex/cost/factory.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/planning/rrt.hpp"
#include "tauex/planning/scene_validity_checker.hpp"

namespace {

using namespace tauex;
namespace ob = ompl::base;
namespace og = ompl::geometric;

constexpr long long kIterations = 3000;
constexpr int kInstances = 20;

struct Problem {
  std::shared_ptr<const robot::RobotModel> model;
  std::shared_ptr<const geometry::Scene> scene;
  std::shared_ptr<planning::SceneValidityChecker> checker;
  std::vector<std::pair<VecX, VecX>> queries;  // start, goal
  planning::PlannerSettings settings;

  static const Problem& get() {
    static const Problem p = [] {
      Problem q;
      const io::Catalog catalog = io::Catalog::load(io::Catalog::defaultDir());
      const auto& entry = catalog.scene("four_spheres");
      q.scene = entry.scene;
      q.model = catalog.robot(entry.scene->robot);
      q.checker = std::make_shared<planning::SceneValidityChecker>(q.model, q.scene);
      q.settings.iterations = kIterations;
      const auto random_valid = [&](Rng& rng) {
        for (;;) {
          VecX c(q.model->dof());
          for (int i = 0; i < c.size(); ++i) {
            c[i] = rng.uniform(q.model->lowerLimits()[i], q.model->upperLimits()[i]);
          }
          if (q.checker->isValid(c)) return c;
        }
      };
      for (int s = 1; s <= kInstances; ++s) {
        Rng rng = Rng(static_cast<std::uint64_t>(s)).split(1);
        const VecX start = random_valid(rng);
        const VecX goal = random_valid(rng);
        q.queries.emplace_back(start, goal);
      }
      return q;
    }();
    return p;
  }
};

std::shared_ptr<const cost::EdgeCost> costNamed(const std::string& name) {
  return cost::makeCost(name, Problem::get().model);
}

// ---- OMPL wrappers around our checker and cost ----------------------------------------------

VecX toVec(const ob::State* s, int n) {
  const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  return Eigen::Map<const VecX>(v, n);
}

class CheckerAdapter final : public ob::StateValidityChecker {
 public:
  CheckerAdapter(const ob::SpaceInformationPtr& si, const planning::ValidityChecker& c)
      : ob::StateValidityChecker(si), c_(c), n_(static_cast<int>(si->getStateDimension())) {}
  bool isValid(const ob::State* s) const override { return c_.isValid(toVec(s, n_)); }

 private:
  const planning::ValidityChecker& c_;
  int n_;
};

class MotionAdapter final : public ob::MotionValidator {
 public:
  MotionAdapter(const ob::SpaceInformationPtr& si, const planning::ValidityChecker& c)
      : ob::MotionValidator(si), c_(c), n_(static_cast<int>(si->getStateDimension())) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const bool ok = c_.isMotionValid(toVec(a, n_), toVec(b, n_));
    if (ok) {
      ++valid_;
    } else {
      ++invalid_;
    }
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>& last_valid) const override {
    const bool ok = checkMotion(a, b);
    if (!ok) {
      if (last_valid.first != nullptr) si_->copyState(last_valid.first, a);
      last_valid.second = 0.0;
    }
    return ok;
  }

 private:
  const planning::ValidityChecker& c_;
  int n_;
};

class CostObjective final : public ob::OptimizationObjective {
 public:
  CostObjective(const ob::SpaceInformationPtr& si, std::shared_ptr<const cost::EdgeCost> c)
      : ob::OptimizationObjective(si),
        c_(std::move(c)),
        n_(static_cast<int>(si->getStateDimension())) {
    description_ = c_->name();
  }
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State* a, const ob::State* b) const override {
    return ob::Cost(c_->edgeCost(toVec(a, n_), toVec(b, n_)));
  }
  ob::Cost initialCost(const ob::State*) const override { return ob::Cost(c_->initialCost()); }
  bool isSymmetric() const override { return c_->symmetric(); }

 private:
  std::shared_ptr<const cost::EdgeCost> c_;
  int n_;
};

struct Totals {
  double iterations = 0, best_cost_sum = 0, solved = 0, tree = 0;
};

// Best cost per pair (NaN: not solved) of each run "planner/cost", for the paired comparison.
std::map<std::string, std::vector<double>>& bestCosts() {
  static std::map<std::string, std::vector<double>> costs;
  return costs;
}

void recordBest(const std::string& run, int instance, double cost) {
  auto& v = bestCosts()[run];
  v.resize(kInstances, std::nan(""));
  v[static_cast<std::size_t>(instance)] = cost;
}

void printPairedComparison() {
  for (const char* c : {"ed", "ista"}) {
    const auto ours = bestCosts().find(std::string("tauex_rrt_star/") + c);
    const auto ompl = bestCosts().find(std::string("ompl_rrt_star/") + c);
    if (ours == bestCosts().end() || ompl == bestCosts().end()) continue;
    double sum = 0, sum2 = 0, n = 0;
    int ours_lower = 0, ompl_lower = 0;
    for (int i = 0; i < kInstances; ++i) {
      const double a = ours->second[static_cast<std::size_t>(i)];
      const double b = ompl->second[static_cast<std::size_t>(i)];
      if (!std::isfinite(a) || !std::isfinite(b)) continue;
      const double r = a / b;
      sum += r;
      sum2 += r * r;
      n += 1;
      ours_lower += a < b ? 1 : 0;
      ompl_lower += b < a ? 1 : 0;
    }
    if (n < 2) continue;
    const double mean = sum / n;
    const double se = std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1)) / n);
    std::printf(
        "paired best cost %-4s: ours/OMPL mean %.4f ± %.4f (s.e.), %d pairs ours lower, "
        "%d OMPL lower, %d pairs solved by both\n",
        c, mean, se, ours_lower, ompl_lower, static_cast<int>(n));
  }
}

void report(benchmark::State& state, const Totals& t) {
  state.counters["planner_it_per_s"] =
      benchmark::Counter(t.iterations, benchmark::Counter::kIsRate);
  const double runs = static_cast<double>(state.iterations() * kInstances);
  state.counters["best_cost"] = t.solved > 0 ? t.best_cost_sum / t.solved : 0.0;
  state.counters["solved"] = t.solved / runs;
  state.counters["tree_size"] = t.tree / static_cast<double>(state.iterations() * kInstances);
}

// ---- benchmarks ------------------------------------------------------------------------------

void BM_TauexRrtStar(benchmark::State& state, const std::string& cost_name) {
  const Problem& p = Problem::get();
  const auto c = costNamed(cost_name);
  Totals t;
  for (auto _ : state) {
    for (int i = 0; i < kInstances; ++i) {
      planning::RrtStar planner(p.checker, c, p.model->lowerLimits(), p.model->upperLimits(),
                                p.settings);
      Rng rng(static_cast<std::uint64_t>(i + 1));
      const planning::PlanResult r =
          planner.solve(p.queries[static_cast<std::size_t>(i)].first,
                        p.queries[static_cast<std::size_t>(i)].second, rng);
      t.iterations += static_cast<double>(r.iterations);
      t.tree += static_cast<double>(r.tree_size);
      if (r.found()) {
        t.best_cost_sum += r.cost;
        t.solved += 1.0;
      }
      recordBest("tauex_rrt_star/" + cost_name, i, r.found() ? r.cost : std::nan(""));
    }
  }
  report(state, t);
}

void BM_OmplRrtStar(benchmark::State& state, const std::string& cost_name) {
  const Problem& p = Problem::get();
  const auto c = costNamed(cost_name);
  const int n = p.model->dof();
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(n));
  ob::RealVectorBounds bounds(static_cast<unsigned>(n));
  for (int i = 0; i < n; ++i) {
    bounds.setLow(static_cast<unsigned>(i), p.model->lowerLimits()[i]);
    bounds.setHigh(static_cast<unsigned>(i), p.model->upperLimits()[i]);
  }
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<CheckerAdapter>(si, *p.checker));
  si->setMotionValidator(std::make_shared<MotionAdapter>(si, *p.checker));
  si->setup();
  Totals t;
  for (auto _ : state) {
    for (int i = 0; i < kInstances; ++i) {
      auto pdef = std::make_shared<ob::ProblemDefinition>(si);
      ob::ScopedState<> start(space), goal(space);
      for (int k = 0; k < n; ++k) {
        start[static_cast<unsigned>(k)] = p.queries[static_cast<std::size_t>(i)].first[k];
        goal[static_cast<unsigned>(k)] = p.queries[static_cast<std::size_t>(i)].second[k];
      }
      pdef->addStartState(start);
      auto goal_region = std::make_shared<ob::GoalState>(si);
      goal_region->setState(goal);
      goal_region->setThreshold(p.settings.goal_radius);
      pdef->setGoal(goal_region);
      pdef->setOptimizationObjective(std::make_shared<CostObjective>(si, c));
      auto planner = std::make_shared<og::RRTstar>(si);
      planner->setRange(p.settings.step);
      planner->setGoalBias(p.settings.goal_bias);
      planner->setKNearest(false);
      planner->setRewireFactor(p.settings.rewire_factor);
      planner->setDelayCC(true);
      planner->setProblemDefinition(pdef);
      planner->setup();
      const og::RRTstar* raw = planner.get();
      planner->solve(ob::PlannerTerminationCondition([raw] {
        return raw->numIterations() >= static_cast<unsigned>(kIterations);
      }));
      t.iterations += raw->numIterations();
      ob::PlannerData data(si);
      planner->getPlannerData(data);
      t.tree += data.numVertices();
      if (pdef->hasExactSolution()) {
        t.best_cost_sum += raw->bestCost().value();
        t.solved += 1.0;
      }
      recordBest("ompl_rrt_star/" + cost_name, i,
                 pdef->hasExactSolution() ? raw->bestCost().value() : std::nan(""));
    }
  }
  report(state, t);
}

void BM_SceneValidityChecks(benchmark::State& state) {
  const Problem& p = Problem::get();
  Rng rng(3);
  std::vector<VecX> qs;
  for (int i = 0; i < 4096; ++i) {
    VecX q(p.model->dof());
    for (int k = 0; k < q.size(); ++k) {
      q[k] = rng.uniform(p.model->lowerLimits()[k], p.model->upperLimits()[k]);
    }
    qs.push_back(q);
  }
  std::size_t i = 0, valid = 0;
  for (auto _ : state) {
    valid += p.checker->isValid(qs[i++ & 4095]) ? 1 : 0;
  }
  benchmark::DoNotOptimize(valid);
  state.counters["checks_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["valid_fraction"] =
      static_cast<double>(valid) / static_cast<double>(state.iterations());
}

const bool kRegistered = [] {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(1);
  for (const char* c : {"ed", "ista"}) {
    benchmark::RegisterBenchmark((std::string("tauex_rrt_star/") + c).c_str(), BM_TauexRrtStar,
                                 std::string(c))
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
    benchmark::RegisterBenchmark((std::string("ompl_rrt_star/") + c).c_str(), BM_OmplRrtStar,
                                 std::string(c))
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  benchmark::RegisterBenchmark("tauex_scene_validity_check", BM_SceneValidityChecks);
  return true;
}();

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  printPairedComparison();
  return 0;
}
