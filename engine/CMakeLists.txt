# Engine modules, one static library each. The links below are the architecture diagram
# (docs/architecture.md): every module depends only on the ones listed after DEPENDS.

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

tauex_add_module(core
  SOURCES src/core/types.cpp src/core/error.cpp src/core/random.cpp src/core/params.cpp
          src/core/algorithm_info.cpp src/core/parallel.cpp src/core/events.cpp
  DEPENDS Eigen3::Eigen Threads::Threads)
target_include_directories(tauex_core PUBLIC ${PROJECT_BINARY_DIR}/generated)

tauex_add_module(robot
  SOURCES src/robot/robot_model.cpp src/robot/kinematics.cpp src/robot/collision_geometry.cpp
          src/robot/rnea.cpp src/robot/simbody_model.cpp src/robot/capsule_fit.cpp
          src/robot/arm_pose.cpp src/robot/forward_dynamics.cpp src/robot/holding_torque.cpp
  DEPENDS tauex::core tauex_simbody)

tauex_add_module(trajectory
  SOURCES src/trajectory/quintic.cpp src/trajectory/cubic_spline.cpp
  DEPENDS tauex::core)

tauex_add_module(cost
  SOURCES src/cost/cost.cpp src/cost/ista.cpp src/cost/factory.cpp src/cost/energy.cpp
  DEPENDS tauex::robot tauex::trajectory)


tauex_add_module(geometry
  SOURCES src/geometry/scene.cpp src/geometry/mesh_io.cpp src/geometry/volume.cpp
          src/geometry/collision.cpp src/geometry/tessellate.cpp
  DEPENDS tauex::core tauex::robot
  PRIVATE_DEPENDS CGAL::CGAL fcl)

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

tauex_add_module(coverage
  SOURCES src/coverage/set_cover.cpp src/coverage/tsp.cpp src/coverage/tour_improvement.cpp
          src/coverage/held_karp.cpp src/coverage/christofides.cpp
          src/coverage/assignment_patching.cpp src/coverage/goal_region.cpp
          src/coverage/coverage_planner.cpp src/coverage/algorithms.cpp
          src/coverage/coverage_run.cpp src/coverage/explorable_region.cpp
          src/coverage/cov_explorer.cpp
  DEPENDS tauex::core tauex::planning tauex::sensor tauex::cost tauex::exploration
  PRIVATE_DEPENDS tauex_lemon)

tauex_add_module(planning
  SOURCES src/planning/scene_validity_checker.cpp src/planning/nearest_neighbors.cpp
          src/planning/planner.cpp src/planning/search_tree.cpp src/planning/rrt.cpp
          src/planning/prm.cpp
  DEPENDS tauex::cost tauex::geometry
  PRIVATE_DEPENDS nanoflann::nanoflann)

tauex_add_module(map
  SOURCES src/map/dense_grid.cpp src/map/occupancy_map.cpp
  DEPENDS tauex::core octomap)

tauex_add_module(sensor
  SOURCES src/sensor/sensor_rays.cpp src/sensor/scene_ray_caster.cpp src/sensor/range_sensor.cpp
          src/sensor/gain_predictor.cpp src/sensor/gain_bound.cpp
  DEPENDS tauex::geometry tauex::map tauex::robot
  PRIVATE_DEPENDS CGAL::CGAL)

tauex_add_module(exploration
  SOURCES src/exploration/map_validity_checker.cpp
          src/exploration/algorithms.cpp src/exploration/explorer.cpp
          src/exploration/view_planner.cpp
          src/exploration/execution.cpp src/exploration/rf.cpp src/exploration/mer.cpp
          src/exploration/cspace_entropy.cpp
          src/exploration/set.cpp
  DEPENDS tauex::map tauex::sensor tauex::planning tauex::cost)

tauex_add_module(runs
  SOURCES src/runs/run.cpp
  DEPENDS tauex::coverage tauex::exploration)

tauex_add_module(experiments
  SOURCES src/experiments/statistics.cpp src/experiments/svg_plot.cpp
          src/experiments/protocols.cpp src/experiments/illustrations.cpp
          src/experiments/exploration_study.cpp src/experiments/exploration_study_results.cpp
          src/experiments/study_report.cpp src/experiments/explorable_volume.cpp
  DEPENDS tauex::planning tauex::cost tauex::exploration)
