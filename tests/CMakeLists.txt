# Tests mirror the engine: tests/unit/<module>/<file>_test.cpp tests
# engine/include/tauex/<module>/<file>.hpp. Labels: unit, lint, contract, e2e, cluster, faults.

include(GoogleTest)

add_library(tauex_testing INTERFACE)
target_include_directories(tauex_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(tauex_testing INTERFACE
  TAUEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TAUEX_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# tauex_add_unit_test(NAME SOURCES ... LIBS ...): one GoogleTest binary in bin/, its cases
# registered with CTest under the label `unit`.
function(tauex_add_unit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} tauex_testing GTest::gtest GTest::gtest_main)
  tauex_apply_options(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

tauex_add_unit_test(core_test
  SOURCES unit/core/random_test.cpp unit/core/params_test.cpp unit/core/types_test.cpp
          unit/core/parallel_test.cpp unit/core/events_test.cpp
  LIBS tauex::core)

tauex_add_unit_test(robot_model_test
  SOURCES unit/robot/robot_model_test.cpp unit/robot/kinematics_test.cpp
          unit/robot/capsule_fit_test.cpp unit/robot/arm_pose_test.cpp
          unit/robot/kinematics_fixture_test.cpp
  LIBS tauex::io)

tauex_add_unit_test(dynamics_test
  SOURCES unit/robot/rnea_test.cpp unit/robot/simbody_model_test.cpp
          unit/robot/forward_dynamics_test.cpp unit/robot/holding_torque_test.cpp
  LIBS tauex::io)

tauex_add_unit_test(trajectory_test
  SOURCES unit/trajectory/quintic_test.cpp unit/trajectory/cubic_spline_test.cpp
  LIBS tauex::trajectory)

tauex_add_unit_test(cost_test
  SOURCES unit/cost/ista_test.cpp unit/cost/factory_test.cpp unit/cost/energy_test.cpp
  LIBS tauex::cost tauex::io)

tauex_add_unit_test(io_test
  SOURCES unit/io/catalog_test.cpp unit/io/examples_test.cpp unit/io/json_reader_test.cpp
          unit/io/run_request_io_test.cpp unit/io/robot_io_test.cpp unit/io/scene_io_test.cpp
          unit/io/urdf_import_test.cpp unit/io/urdf_robot_io_test.cpp
          unit/io/scene_placement_test.cpp
  LIBS tauex::io)

set_source_files_properties(unit/robot/simbody_model_test.cpp unit/robot/forward_dynamics_test.cpp
                            PROPERTIES COMPILE_OPTIONS -UNDEBUG)

tauex_add_unit_test(path_io_test
  SOURCES unit/io/path_io_test.cpp
  LIBS tauex::io)

tauex_add_unit_test(geometry_scene_test
  SOURCES unit/geometry/volume_test.cpp
  LIBS tauex::io)

tauex_add_unit_test(geometry_tessellate_test
  SOURCES unit/geometry/tessellate_test.cpp
  LIBS tauex::io)

tauex_add_unit_test(map_test
  SOURCES unit/map/dense_grid_test.cpp unit/map/occupancy_map_test.cpp
  LIBS tauex::map)

tauex_add_unit_test(sensor_test
  SOURCES unit/sensor/sensor_rays_test.cpp unit/sensor/scene_ray_caster_test.cpp
          unit/sensor/range_sensor_test.cpp unit/sensor/gain_predictor_test.cpp
          unit/sensor/gain_bound_test.cpp
  LIBS tauex::sensor tauex::io)

tauex_add_unit_test(session_map_validity_test
  SOURCES unit/session/map_validity_checker_test.cpp
  LIBS tauex::session tauex::io)

tauex_add_unit_test(session_run_session_test
  SOURCES unit/session/run_session_test.cpp
  LIBS tauex::exploration tauex::io)

tauex_add_unit_test(exploration_explorer_test
  SOURCES unit/exploration/explorer_test.cpp
  LIBS tauex::exploration tauex::io)

tauex_add_unit_test(exploration_view_planner_test
  SOURCES unit/exploration/view_planner_test.cpp
  LIBS tauex::exploration tauex::io)

tauex_add_unit_test(exploration_baselines_test
  SOURCES unit/exploration/baselines_test.cpp
  LIBS tauex::exploration tauex::io)

tauex_add_unit_test(exploration_cspace_entropy_test
  SOURCES unit/exploration/cspace_entropy_test.cpp
  LIBS tauex::exploration tauex::io)

tauex_add_unit_test(geometry_collision_test
  SOURCES unit/geometry/collision_test.cpp
  LIBS tauex::io fcl)

tauex_add_unit_test(planning_test
  SOURCES unit/planning/nearest_neighbors_test.cpp unit/planning/search_tree_test.cpp
          unit/planning/scene_validity_checker_test.cpp unit/planning/rrt_test.cpp
          unit/planning/prm_test.cpp unit/planning/planner_test.cpp
  LIBS tauex::planning tauex::io)

tauex_add_unit_test(coverage_test
  SOURCES unit/coverage/set_cover_test.cpp unit/coverage/tsp_test.cpp
          unit/coverage/tour_improvement_test.cpp
  LIBS tauex::coverage)

tauex_add_unit_test(experiments_test
  SOURCES unit/experiments/statistics_test.cpp unit/experiments/svg_plot_test.cpp
          unit/experiments/protocols_test.cpp unit/experiments/illustrations_test.cpp
  LIBS tauex::experiments tauex::io)

tauex_add_unit_test(exploration_study_test
  SOURCES unit/experiments/exploration_study_test.cpp unit/experiments/study_report_test.cpp
  LIBS tauex::experiments tauex::runs tauex::io)

tauex_add_unit_test(coverage_planner_test
  SOURCES unit/coverage/goal_region_test.cpp unit/coverage/coverage_planner_test.cpp
          unit/coverage/explorable_region_test.cpp
  LIBS tauex::coverage tauex::io)

tauex_add_unit_test(cov_explorer_test
  SOURCES unit/coverage/cov_explorer_test.cpp
  LIBS tauex::runs tauex::io)

tauex_add_unit_test(server_test
  SOURCES unit/server/router_test.cpp unit/server/problem_test.cpp
          unit/server/static_files_test.cpp unit/server/stream_encoder_test.cpp
          unit/server/run_hub_test.cpp unit/server/store_test.cpp
          unit/server/http_server_test.cpp unit/server/motion_plan_test.cpp
          unit/server/plan_request_test.cpp unit/server/cpu_affinity_test.cpp
          unit/server/durable_file_test.cpp
          unit/server/multipart_test.cpp unit/server/run_csv_test.cpp
  LIBS tauex_server)

tauex_add_unit_test(server_experiments_test
  SOURCES unit/server/experiment_request_test.cpp unit/server/experiment_manager_test.cpp
          unit/server/experiment_study_test.cpp unit/server/slurm_executor_test.cpp
  LIBS tauex_server)

add_test(NAME cli_smoke COMMAND ${CMAKE_COMMAND}
  -DTAUEX=$<TARGET_FILE:tauex> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_smoke.cmake)
set_tests_properties(cli_smoke PROPERTIES LABELS unit)

# Same seed, any thread count: `tauex run` writes byte-identical traces and maps.
add_test(NAME cli_run_determinism COMMAND ${CMAKE_COMMAND}
  -DTAUEX=$<TARGET_FILE:tauex> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli_run_determinism
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_determinism.cmake)
set_tests_properties(cli_run_determinism PROPERTIES LABELS unit TIMEOUT 120)

# The Slurm job array of docs/cluster.md on a throwaway one-node Slurm cluster (tests/cluster):
# needs root and the slurmctld slurmd slurm-client munge packages (setup.sh installs them);
# reported as skipped (exit code 77) otherwise. Concurrent runs wait for each other (flock).
add_test(NAME cluster COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/cluster_test.sh
                              $<TARGET_FILE:tauex> ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster PROPERTIES LABELS cluster TIMEOUT 420 SKIP_RETURN_CODE 77
                                         RESOURCE_LOCK slurm_cluster)

# Formatting: every tracked C++ file must be clang-format-14 clean.
find_program(CLANG_FORMAT NAMES clang-format-14 clang-format)
if(CLANG_FORMAT)
  add_test(NAME format_check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lint/format_check.sh
                                     ${CLANG_FORMAT} ${PROJECT_SOURCE_DIR})
  set_tests_properties(format_check PROPERTIES LABELS lint)
endif()

# Layering: an engine module includes only the headers of the modules it links.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME module_layers COMMAND ${Python3_EXECUTABLE}
                                      ${CMAKE_CURRENT_SOURCE_DIR}/lint/module_layers.py
                                      ${PROJECT_SOURCE_DIR})
  set_tests_properties(module_layers PROPERTIES LABELS lint)
endif()

# Browser client unit tests (web/test, Node's built-in runner; they read api/openapi.yaml with
# the yaml package of web/, which setup.sh installs with npm ci there).
find_program(NPM_EXECUTABLE npm)
if(NPM_EXECUTABLE)
  add_test(NAME web_unit COMMAND ${NPM_EXECUTABLE} test --silent
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/web)
  set_tests_properties(web_unit PROPERTIES LABELS unit)
endif()

# API contract tests (tests/contract, Node's runner + ajv): the real `tauex serve` against
# api/openapi.yaml. They need the npm packages of tests/contract (setup.sh runs npm ci there).
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  add_test(NAME contract COMMAND ${NODE_EXECUTABLE} --test --test-concurrency=1
           ${CMAKE_CURRENT_SOURCE_DIR}/contract/
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/contract)
  # slurm.test.mjs starts the one-node Slurm cluster of tests/cluster (when root): one at a time.
  set_tests_properties(contract PROPERTIES LABELS contract TIMEOUT 420 RESOURCE_LOCK slurm_cluster
                       ENVIRONMENT "TAUEX_BIN=$<TARGET_FILE:tauex>;TAUEX_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# End-to-end test of the browser client (tests/e2e): the client built from web/ and served by
# the real `tauex serve`, driven by Debian's Chromium headless through playwright-core. Needs
# the npm packages of web/ and tests/e2e and the chromium package (setup.sh installs them);
# reported as skipped (exit code 77) when one is missing. Screenshots: e2e-artifacts/.
if(NODE_EXECUTABLE)
  add_test(NAME e2e COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/e2e/client.test.mjs
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/e2e)
  set_tests_properties(e2e PROPERTIES LABELS e2e TIMEOUT 420 SKIP_RETURN_CODE 77
                       ENVIRONMENT "TAUEX_BIN=$<TARGET_FILE:tauex>;TAUEX_E2E_SKIP_CODE=77;TAUEX_E2E_ARTIFACTS=${CMAKE_BINARY_DIR}/e2e-artifacts")
endif()

# Fault tests (tests/faults, Node's runner, no npm packages): the real `tauex serve` with a
# data directory that fills up (a small tmpfs when root, and always through the write-failure
# shim below), kill -9 at seeded random moments, 2000 dripping connections (the descriptor
# limit is raised for them), oversized requests, DNS rebinding, path spellings and damaged
# stream files. About a minute.
if(NODE_EXECUTABLE)
  # LD_PRELOAD library that makes a directory full while a trigger file exists
  # (tests/faults/write_fail_shim.c): the full-disk test without root. Not sanitized (it is
  # preloaded before the sanitizer runtime).
  enable_language(C)
  add_library(tauex_write_fail_shim MODULE faults/write_fail_shim.c)
  set_target_properties(tauex_write_fail_shim PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
                        C_EXTENSIONS ON)
  target_compile_options(tauex_write_fail_shim PRIVATE -Wall -Wextra
                         $<$<BOOL:${TAUEX_WARNINGS_AS_ERRORS}>:-Werror>)
  target_link_libraries(tauex_write_fail_shim PRIVATE ${CMAKE_DL_LIBS} Threads::Threads)
  add_test(NAME faults
           COMMAND bash -c "ulimit -n 65536 2>/dev/null || ulimit -n \$(ulimit -Hn); exec \"$0\" --test --test-concurrency=1 faults.test.mjs"
                   ${NODE_EXECUTABLE}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/faults)
  set_tests_properties(faults PROPERTIES LABELS faults TIMEOUT 300
                       ENVIRONMENT "TAUEX_BIN=$<TARGET_FILE:tauex>;TAUEX_SOURCE_DIR=${PROJECT_SOURCE_DIR};TAUEX_WRITE_FAIL_SHIM=$<TARGET_FILE:tauex_write_fail_shim>")
endif()

# The Python client (api/python) and its examples against the real `tauex serve`, with
# Debian's python3 and its python3-requests, -websockets, -pandas and -matplotlib.
find_program(TAUEX_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TAUEX_PYTHON3)
  add_test(NAME python_client COMMAND ${TAUEX_PYTHON3} -m unittest -v test_client
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/api/python/tests)
  set_tests_properties(python_client PROPERTIES LABELS python TIMEOUT 300
                       ENVIRONMENT "TAUEX_BIN=$<TARGET_FILE:tauex>;MPLBACKEND=Agg")
endif()

# The installed layout: cmake --install into a temporary prefix, `tauex scenes list` and
# `tauex serve` from there, and the .deb of cpack.
add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh
                              ${CMAKE_BINARY_DIR})
set_tests_properties(install PROPERTIES LABELS install TIMEOUT 300)

if(TAUEX_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
