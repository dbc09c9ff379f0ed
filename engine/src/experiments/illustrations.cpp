#include "tauex/experiments/illustrations.hpp"

#include <cassert>
#include <limits>

#include "tauex/core/error.hpp"
#include "tauex/core/random.hpp"
#include "tauex/cost/energy.hpp"
#include "tauex/cost/factory.hpp"
#include "tauex/experiments/protocols.hpp"
#include "tauex/planning/planner.hpp"
#include "tauex/planning/rrt.hpp"
#include "tauex/planning/scene_validity_checker.hpp"

namespace tauex::experiments {
namespace {

/// Embeds a 2-D subspace configuration into the full configuration `fixed`.
struct Embedding {
  VecX fixed;
  std::array<int, 2> joints{};
  VecX operator()(const VecX& q) const {
    VecX full = fixed;
    full[joints[0]] = q[0];
    full[joints[1]] = q[1];
    return full;
  }
};

class SubspaceChecker final : public planning::ValidityChecker {
 public:
  SubspaceChecker(std::shared_ptr<const planning::ValidityChecker> full, Embedding embed)
      : full_(std::move(full)), embed_(std::move(embed)) {
    setResolution(full_->resolution());
  }
  bool isValid(const VecX& q) const override { return full_->isValid(embed_(q)); }
  bool isMotionValid(const VecX& a, const VecX& b) const override {
    return full_->isMotionValid(embed_(a), embed_(b));
  }

 private:
  std::shared_ptr<const planning::ValidityChecker> full_;
  Embedding embed_;
};

class SubspaceCost final : public cost::EdgeCost {
 public:
  SubspaceCost(std::shared_ptr<const cost::EdgeCost> full, Embedding embed)
      : full_(std::move(full)), embed_(std::move(embed)) {}
  std::string name() const override { return full_->name(); }
  double edgeCost(const VecX& from, const VecX& to) const override {
    return full_->edgeCost(embed_(from), embed_(to));
  }
  bool symmetric() const override { return full_->symmetric(); }
  double initialCost() const override { return full_->initialCost(); }

 private:
  std::shared_ptr<const cost::EdgeCost> full_;
  Embedding embed_;
};

VecX vec2(const std::array<double, 2>& a) {
  VecX v(2);
  v << a[0], a[1];
  return v;
}

}  // namespace

IllustrationResult runIllustrations(std::shared_ptr<const robot::RobotModel> model,
                                    std::shared_ptr<const geometry::Scene> scene,
                                    const IllustrationOptions& options) {
  TAUEX_CHECK(!options.iterations.empty(), ErrorCode::kInvalidArgument, "iterations",
              "needs at least one iteration limit");
  for (long long it : options.iterations) {
    TAUEX_CHECK(it >= 1, ErrorCode::kInvalidArgument, "iterations", "must be positive");
  }
  TAUEX_CHECK(options.step > 0 && options.speed > 0 && options.obstacle_grid >= 2,
              ErrorCode::kInvalidArgument, "options", "step, speed and grid must be positive");
  TAUEX_CHECK(model->dof() >= 4, ErrorCode::kInvalidArgument, "robot",
              "needs shoulder (0, 1) and elbow (3) planning joints");
  geometry::Scene empty = *scene;
  empty.obstacles.clear();
  auto empty_scene = std::make_shared<const geometry::Scene>(std::move(empty));

  IllustrationResult result;
  std::vector<std::shared_ptr<const planning::ValidityChecker>> checkers;
  std::vector<Embedding> embeddings;
  for (int s = 0; s < 2; ++s) {
    IllustrationScenario sc;
    sc.name = s == 0 ? "shoulder" : "lowering";
    sc.joints = s == 0 ? std::array<int, 2>{0, 1} : std::array<int, 2>{1, 3};
    sc.fixed = VecX::Zero(model->dof());
    for (int k = 0; k < 2; ++k) {
      sc.joint_names[k] = model->joints()[model->planningJoint(sc.joints[k])].name;
      sc.lower[k] = model->lowerLimits()[sc.joints[k]];
      sc.upper[k] = model->upperLimits()[sc.joints[k]];
    }
    auto full =
        std::make_shared<planning::SceneValidityChecker>(model, s == 0 ? scene : empty_scene);
    const Embedding embed{sc.fixed, sc.joints};
    auto checker = std::make_shared<SubspaceChecker>(full, embed);
    if (s == 0) {
      // a valid pair whose straight motion collides: the path has to go around an obstacle
      Rng rng = Rng(options.seed).split(1000);
      bool chosen = false;
      for (int attempt = 0; attempt < 20000 && !chosen; ++attempt) {
        VecX a(2), b(2);
        for (int k = 0; k < 2; ++k) {
          a[k] = rng.uniform(sc.lower[k], sc.upper[k]);
          b[k] = rng.uniform(sc.lower[k], sc.upper[k]);
        }
        if ((a - b).norm() < 1.5 || !checker->isValid(a) || !checker->isValid(b) ||
            checker->isMotionValid(a, b)) {
          continue;
        }
        sc.start = {a[0], a[1]};
        sc.goal = {b[0], b[1]};
        chosen = true;
      }
      TAUEX_CHECK(chosen, ErrorCode::kInvalidScenario, "scene",
                  "found no start/goal pair separated by an obstacle in the shoulder plane");
    } else {
      sc.start = {1.6, 0.1};
      sc.goal = {0.0, 0.1};
    }
    const int g = options.obstacle_grid;
    for (int i = 0; i < g; ++i) {
      for (int j = 0; j < g; ++j) {
        VecX q(2);
        q << sc.lower[0] + (i + 0.5) / g * (sc.upper[0] - sc.lower[0]),
            sc.lower[1] + (j + 0.5) / g * (sc.upper[1] - sc.lower[1]);
        if (!checker->isValid(q)) sc.blocked.push_back({q[0], q[1]});
      }
    }
    result.scenarios.push_back(sc);
    checkers.push_back(checker);
    embeddings.push_back(embed);
  }

  const std::shared_ptr<const cost::EdgeCost> ed = cost::makeCost("ed", model);
  const std::shared_ptr<const cost::EdgeCost> ista = cost::makeCost("ista", model);
  for (std::size_t s = 0; s < 2; ++s) {
    for (long long it : options.iterations) {
      for (const char* planner : {"tau-RRT*", "d-RRT*"}) {
        IllustrationRun run;
        run.scenario = result.scenarios[s].name;
        run.planner = planner;
        run.iterations = it;
        result.runs.push_back(run);
      }
    }
  }
  parallelFor(static_cast<long>(result.runs.size()), options.threads, [&](long i) {
    IllustrationRun& run = result.runs[static_cast<std::size_t>(i)];
    const std::size_t s = run.scenario == "shoulder" ? 0 : 1;
    const IllustrationScenario& sc = result.scenarios[s];
    const bool tau = run.planner == "tau-RRT*";
    auto cost = std::make_shared<SubspaceCost>(tau ? ista : ed, embeddings[s]);
    planning::PlannerSettings settings;
    settings.step = options.step;
    settings.iterations = run.iterations;
    auto planner = planning::makePlanner("rrt_star", checkers[s], cost, vec2(sc.lower),
                                         vec2(sc.upper), settings);
    Rng rng = Rng(options.seed).split(s);
    const planning::PlanResult r = planner->solve(vec2(sc.start), vec2(sc.goal), rng);
    const auto* tree_planner = dynamic_cast<const planning::TreePlanner*>(planner.get());
    assert(tree_planner != nullptr);
    const planning::SearchTree& tree = tree_planner->tree();
    for (int n = 0; n < static_cast<int>(tree.size()); ++n) {
      const planning::TreeNode& node = tree.node(n);
      if (node.parent < 0) continue;
      const VecX& p = tree.node(node.parent).q;
      run.tree_edges.push_back({p[0], p[1], node.q[0], node.q[1]});
    }
    run.found = r.found() && r.path.size() >= 2;
    run.energy = run.ista = run.ed = std::numeric_limits<double>::quiet_NaN();
    if (!run.found) return;
    std::vector<VecX> full;
    for (const VecX& q : r.path) {
      run.path.push_back({q[0], q[1]});
      full.push_back(embeddings[s](q));
    }
    run.ista = cost::pathCost(*ista, full);
    run.ed = cost::pathCost(*ed, full);
    cost::ExecutionOptions exec;
    exec.speed = options.speed;
    exec.record_every = 0;
    const cost::ExecutionResult e = cost::executePath(*model, full, exec);
    run.energy = e.energy;
    run.admissible = e.admissible;
  });
  return result;
}

}  // namespace tauex::experiments
