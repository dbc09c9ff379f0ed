#include "tauex/experiments/protocols.hpp"

#include <atomic>
#include <cmath>

#include <gtest/gtest.h>

#include "tauex/io/catalog.hpp"
#include "testing/matchers.hpp"

namespace tauex::experiments {
namespace {

struct FourSpheres {
  std::shared_ptr<const robot::RobotModel> model;
  std::shared_ptr<const geometry::Scene> scene;
};

FourSpheres fourSpheres() {
  const io::Catalog catalog = io::Catalog::load(testing::scenesDir());
  const io::SceneEntry& entry = catalog.scene("four_spheres");
  FourSpheres f;
  f.model = catalog.robot(entry.scene->robot);
  geometry::Scene scene = *entry.scene;
  io::checkSceneForRobot(scene, *f.model);
  f.scene = std::make_shared<const geometry::Scene>(std::move(scene));
  return f;
}

TEST(ParallelFor, RunsEveryIndexOnceAndRethrows) {
  std::vector<std::atomic<int>> hits(50);
  long calls = 0;
  parallelFor(
      50, 3,
      [&](long i) {
        ++hits[static_cast<std::size_t>(i)];
      },
      [&](long done) {
        calls = done;
      });
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  EXPECT_EQ(calls, 50);
  TAUEX_EXPECT_ERROR(parallelFor(20, 2,
                                 [](long i) {
                                   if (i == 7)
                                     throw Error(ErrorCode::kInvalidArgument, "body", "x");
                                 }),
                     ErrorCode::kInvalidArgument, "body");
}

TEST(IstaQuality, TinyRunIsDeterministicAcrossThreadCounts) {
  const FourSpheres f = fourSpheres();
  IstaQualityOptions o;
  o.paths = 6;
  o.speeds = {1.2, 1.6};
  o.seed = 3;
  o.threads = 1;
  const IstaQualityResult a = runIstaQuality(f.model, f.scene, o);
  o.threads = 3;
  const IstaQualityResult b = runIstaQuality(f.model, f.scene, o);
  ASSERT_EQ(a.rows.size(), 2u);
  ASSERT_EQ(b.rows.size(), 2u);
  ASSERT_EQ(a.paths.size(), 6u);
  for (std::size_t i = 0; i < a.paths.size(); ++i) {
    EXPECT_EQ(a.paths[i].ed, b.paths[i].ed);
    EXPECT_EQ(a.paths[i].ista, b.paths[i].ista);
    EXPECT_EQ(a.paths[i].ista_static, b.paths[i].ista_static);
    EXPECT_GT(a.paths[i].ed, 0);
    EXPECT_GT(a.paths[i].ista, 0);
    EXPECT_GT(a.paths[i].ista_static, 0);  // arm6 has gravity torques in every configuration
    ASSERT_EQ(a.paths[i].energy.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_TRUE((std::isnan(a.paths[i].energy[k]) && std::isnan(b.paths[i].energy[k])) ||
                  a.paths[i].energy[k] == b.paths[i].energy[k]);
    }
  }
  for (std::size_t k = 0; k < 2; ++k) {
    const IstaQualityRow& r = a.rows[k];
    EXPECT_EQ(r.speed, o.speeds[k]);
    EXPECT_GE(r.admissible_fraction, 0.0);
    EXPECT_LE(r.admissible_fraction, 1.0);
    EXPECT_EQ(r.paths, static_cast<long>(std::lround(r.admissible_fraction * 6)));
    if (r.paths >= 2) {
      EXPECT_GE(r.rho_ista, -1.0);
      EXPECT_LE(r.rho_ista, 1.0);
      EXPECT_EQ(r.rho_ista, b.rows[k].rho_ista);
      EXPECT_EQ(r.rho_ed, b.rows[k].rho_ed);
      EXPECT_EQ(r.rho_ista_static, b.rows[k].rho_ista_static);
      EXPECT_GE(r.rho_ista_static, -1.0);
      EXPECT_LE(r.rho_ista_static, 1.0);
    }
  }
  // faster executions need larger torques: no path admissible at 1.6 rad/s is inadmissible at
  // 1.2 rad/s on these paths
  EXPECT_GE(a.rows[0].admissible_fraction, a.rows[1].admissible_fraction);
}

TEST(EnergyTable, TinyRunIsDeterministicAcrossThreadCounts) {
  const FourSpheres f = fourSpheres();
  EnergyTableOptions o;
  o.instances = 2;
  o.iterations = 150;
  o.speeds = {1.2, 1.6};
  o.checkpoints = {100, 150, 500};
  o.seed = 5;
  o.threads = 1;
  const EnergyTableResult a = runEnergyTable(f.model, f.scene, o);
  o.threads = 3;
  const EnergyTableResult b = runEnergyTable(f.model, f.scene, o);
  ASSERT_EQ(a.rows.size(), 2u);
  ASSERT_EQ(a.runtime.size(), 2u);  // 500 > iterations is dropped
  EXPECT_EQ(a.runtime[0].iterations, 100);
  EXPECT_EQ(a.runtime[1].iterations, 150);
  for (const RuntimeRow& r : a.runtime) {
    EXPECT_EQ(r.instances, 2);
    EXPECT_GT(r.time_tau_s, 0);
    EXPECT_GT(r.time_d_s, 0);
  }
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    EXPECT_EQ(a.rows[k].instances, b.rows[k].instances);
    if (a.rows[k].instances > 0) {
      EXPECT_EQ(a.rows[k].energy_tau, b.rows[k].energy_tau);
      EXPECT_EQ(a.rows[k].energy_d, b.rows[k].energy_d);
      EXPECT_EQ(a.rows[k].p_value, b.rows[k].p_value);
      EXPECT_GT(a.rows[k].energy_tau, 0);
      EXPECT_NEAR(a.rows[k].saving_pct, 100 * (1 - a.rows[k].energy_tau / a.rows[k].energy_d),
                  1e-9);
    }
  }
  for (std::size_t i = 0; i < a.instances.size(); ++i) {
    EXPECT_EQ(a.instances[i].found_tau, b.instances[i].found_tau);
    EXPECT_EQ(a.instances[i].found_d, b.instances[i].found_d);
    const PathScores* sa[2] = {&a.instances[i].scores_tau, &a.instances[i].scores_d};
    const PathScores* sb[2] = {&b.instances[i].scores_tau, &b.instances[i].scores_d};
    const bool found[2] = {a.instances[i].found_tau, a.instances[i].found_d};
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(sa[k]->ista, sb[k]->ista);
      EXPECT_EQ(sa[k]->ista_static, sb[k]->ista_static);
      if (!found[k]) {
        EXPECT_EQ(sa[k]->vertices, 0u);
        continue;
      }
      EXPECT_GE(sa[k]->vertices, 2u);
      EXPECT_GT(sa[k]->ed, 0);
      EXPECT_GT(sa[k]->ista_static, 0);
    }
  }
}

TEST(EnergyTable, IstaTimeStepIsTheCostOfTauRrtStar) {
  const FourSpheres f = fourSpheres();
  EnergyTableOptions o;
  o.instances = 1;
  o.iterations = 100;
  o.speeds = {1.0};
  o.checkpoints = {100};
  o.seed = 5;
  o.threads = 1;
  const EnergyTableResult a = runEnergyTable(f.model, f.scene, o);
  o.ista_dt = 0.25;
  const EnergyTableResult b = runEnergyTable(f.model, f.scene, o);
  // d-RRT* does not use ISTA: the same path, scored by the longer-step ISTA
  ASSERT_TRUE(a.instances[0].found_d && b.instances[0].found_d);
  EXPECT_EQ(a.instances[0].scores_d.ed, b.instances[0].scores_d.ed);
  EXPECT_EQ(a.instances[0].energy_d, b.instances[0].energy_d);
  // Δt 2.5× longer: every sample's gravity hold counts 2.5× and the accelerations are
  // (1/2.5)² as large, so the static part scales by exactly 2.5
  EXPECT_NEAR(b.instances[0].scores_d.ista_static, 2.5 * a.instances[0].scores_d.ista_static,
              1e-9 * b.instances[0].scores_d.ista_static);
  o.ista_dt = 0.0;
  TAUEX_EXPECT_ERROR(runEnergyTable(f.model, f.scene, o), ErrorCode::kInvalidParameter, "dt");
}

TEST(EnergyTable, FastPlantGivesTheReferenceEnergies) {
  const FourSpheres f = fourSpheres();
  EnergyTableOptions o;
  o.instances = 2;
  o.iterations = 100;
  o.speeds = {0.8, 1.6};
  o.checkpoints = {100};
  o.seed = 7;
  o.threads = 1;
  const EnergyTableResult simbody = runEnergyTable(f.model, f.scene, o);
  o.dynamics = cost::ExecutionOptions::Dynamics::kFast;
  const EnergyTableResult fast = runEnergyTable(f.model, f.scene, o);
  int compared = 0;
  for (std::size_t i = 0; i < simbody.instances.size(); ++i) {
    // the plans do not depend on the plant; only the executions do
    EXPECT_EQ(simbody.instances[i].scores_tau.ista, fast.instances[i].scores_tau.ista);
    for (std::size_t k = 0; k < o.speeds.size(); ++k) {
      const double a = simbody.instances[i].energy_tau[k], b = fast.instances[i].energy_tau[k];
      if (std::isnan(a) || std::isnan(b)) continue;
      EXPECT_NEAR(b, a, 1e-4 * a);
      ++compared;
    }
  }
  EXPECT_GT(compared, 0);
}

TEST(EnergyTable, BadOptionsThrow) {
  const FourSpheres f = fourSpheres();
  EnergyTableOptions o;
  o.instances = 0;
  TAUEX_EXPECT_ERROR(runEnergyTable(f.model, f.scene, o), ErrorCode::kInvalidArgument, "instances");
  o.instances = 1;
  o.speeds = {-1};
  TAUEX_EXPECT_ERROR(runEnergyTable(f.model, f.scene, o), ErrorCode::kInvalidArgument, "speeds");
  IstaQualityOptions q;
  q.paths = 2;
  TAUEX_EXPECT_ERROR(runIstaQuality(f.model, f.scene, q), ErrorCode::kInvalidArgument, "paths");
}

}  // namespace
}  // namespace tauex::experiments
