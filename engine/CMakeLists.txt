# Engine modules, one static library each. The links below are the architecture diagram
# (docs/architecture.md, written from this file by tests/lint/module_layers.py --write, with the
# comment above each module as its label): every module depends only on the ones listed after
# DEPENDS.

find_package(Git QUIET)
set(TAUEX_GIT_REVISION "unknown")
if(GIT_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE TAUEX_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET)
  if(NOT TAUEX_GIT_REVISION)
    set(TAUEX_GIT_REVISION "unknown")
  endif()
endif()
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/tauex/core/version.hpp @ONLY)

# core: Eigen types, errors, seeded RNG, parameters, algorithm declarations, run requests, events
#   and stop reasons, cancellation, parallel-for
tauex_add_module(core
  SOURCES src/core/types.cpp src/core/error.cpp src/core/random.cpp src/core/params.cpp
          src/core/algorithm_info.cpp src/core/parallel.cpp src/core/events.cpp
  DEPENDS Eigen3::Eigen Threads::Threads)
target_include_directories(tauex_core PUBLIC ${PROJECT_BINARY_DIR}/generated)

# robot: RobotModel, kinematics, capsules and capsule fits, Simbody model, fast RNEA and forward
#   dynamics
tauex_add_module(robot
  SOURCES src/robot/robot_model.cpp src/robot/kinematics.cpp src/robot/collision_geometry.cpp
          src/robot/rnea.cpp src/robot/simbody_model.cpp src/robot/capsule_fit.cpp
          src/robot/arm_pose.cpp src/robot/forward_dynamics.cpp src/robot/holding_torque.cpp
  DEPENDS tauex::core tauex_simbody)

# trajectory: quintic, clamped cubic-spline timing law
tauex_add_module(trajectory
  SOURCES src/trajectory/quintic.cpp src/trajectory/cubic_spline.cpp
  DEPENDS tauex::core)

# cost: EdgeCost (ed, ista, energy), executePath: true energy (Simbody or fast plant)
tauex_add_module(cost
  SOURCES src/cost/cost.cpp src/cost/ista.cpp src/cost/factory.cpp src/cost/energy.cpp
  DEPENDS tauex::robot tauex::trajectory)


# geometry: scenes, meshes and volumes (CGAL), tessellation, collision (FCL)
tauex_add_module(geometry
  SOURCES src/geometry/scene.cpp src/geometry/mesh_io.cpp src/geometry/volume.cpp
          src/geometry/collision.cpp src/geometry/tessellate.cpp
  DEPENDS tauex::core tauex::robot
  PRIVATE_DEPENDS CGAL::CGAL fcl)

# io: JSON formats, URDF import (urdfdom), catalog, robot placement, run requests, events (the only
#   engine target with nlohmann)
tauex_add_module(io
  SOURCES src/io/json_reader.cpp src/io/json_util.cpp src/io/robot_io.cpp src/io/scene_io.cpp
          src/io/catalog.cpp src/io/event_json.cpp src/io/run_request_io.cpp
          src/io/urdf_import.cpp src/io/urdf_robot_io.cpp src/io/scene_placement.cpp
  DEPENDS tauex::robot tauex::geometry nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS urdfdom::urdfdom_model)
target_compile_definitions(tauex_io PRIVATE TAUEX_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
target_sources(tauex_io PRIVATE src/io/path_io.cpp src/io/install_paths.cpp)
# Debian's Simbody 3.7 is built without NDEBUG and some of its classes change layout with it
# (SimTK::CacheEntryInfo), so every file that includes Simbody headers is compiled without it.
set_source_files_properties(src/robot/simbody_model.cpp src/cost/energy.cpp
                            PROPERTIES COMPILE_OPTIONS -UNDEBUG)

# planning: scene validity, nearest neighbours (nanoflann), RRT, RRT*, PRM
tauex_add_module(planning
  SOURCES src/planning/scene_validity_checker.cpp src/planning/nearest_neighbors.cpp
          src/planning/planner.cpp src/planning/search_tree.cpp src/planning/rrt.cpp
          src/planning/prm.cpp
  DEPENDS tauex::cost tauex::geometry
  PRIVATE_DEPENDS nanoflann::nanoflann)

# map: octree (OctoMap), volumes, change sets, dense mirror
tauex_add_module(map
  SOURCES src/map/dense_grid.cpp src/map/occupancy_map.cpp
  DEPENDS tauex::core octomap)

# sensor: z-buffer range sensor (CGAL AABB tree), gain prediction
tauex_add_module(sensor
  SOURCES src/sensor/sensor_rays.cpp src/sensor/scene_ray_caster.cpp src/sensor/range_sensor.cpp
          src/sensor/gain_predictor.cpp src/sensor/gain_bound.cpp
  DEPENDS tauex::geometry tauex::map tauex::robot
  PRIVATE_DEPENDS CGAL::CGAL)

# session: the step loop of every exploration run (RunSession: execute a path, sense, budgets,
#   events), map validity (unknown blocks)
tauex_add_module(session
  SOURCES src/session/map_validity_checker.cpp src/session/run_session.cpp
  DEPENDS tauex::map tauex::sensor tauex::planning tauex::cost)

# exploration: Algorithm 5 and its variants, RF, MER (workspace and C-space entropy), SET
tauex_add_module(exploration
  SOURCES src/exploration/algorithms.cpp src/exploration/explorer.cpp
          src/exploration/view_planner.cpp
          src/exploration/execution.cpp src/exploration/rf.cpp src/exploration/mer.cpp
          src/exploration/cspace_entropy.cpp
          src/exploration/set.cpp
  DEPENDS tauex::session)

# coverage: goal regions (box, explorable), F(q), set cover, (A)TSP (LEMON), Algorithms 1, 2, 4, COV
tauex_add_module(coverage
  SOURCES src/coverage/set_cover.cpp src/coverage/tsp.cpp src/coverage/tour_improvement.cpp
          src/coverage/held_karp.cpp src/coverage/christofides.cpp
          src/coverage/assignment_patching.cpp src/coverage/goal_region.cpp
          src/coverage/coverage_planner.cpp src/coverage/algorithms.cpp
          src/coverage/coverage_run.cpp src/coverage/explorable_region.cpp
          src/coverage/cov_explorer.cpp
  DEPENDS tauex::core tauex::planning tauex::sensor tauex::cost tauex::session
  PRIVATE_DEPENDS tauex_lemon)

# runs: the registry of every run algorithm and the one execute() the CLI and the server call
tauex_add_module(runs
  SOURCES src/runs/run.cpp
  DEPENDS tauex::coverage tauex::exploration)

# experiments: chapter-3 protocols, chapter-5 study, statistics, SVG plots
tauex_add_module(experiments
  SOURCES src/experiments/statistics.cpp src/experiments/svg_plot.cpp
          src/experiments/protocols.cpp src/experiments/illustrations.cpp
          src/experiments/exploration_study.cpp src/experiments/exploration_study_results.cpp
          src/experiments/study_report.cpp src/experiments/explorable_volume.cpp
  DEPENDS tauex::planning tauex::cost tauex::runs)
