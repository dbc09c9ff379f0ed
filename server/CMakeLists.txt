# The `tauex` executable: command-line interface (and, later, the HTTP/WebSocket server).

# The server, one static library per layer; each links only the layers below it, so the link
# graph is the architecture (docs/architecture.md):
#   http, stream, storage, pool, plan  <  library  <  jobs  <  api  <  net  <  cli
# tauex_server joins them for the CLI and the tests.
function(tauex_server_layer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(tauex_server_${name} STATIC ${ARG_SOURCES})
  target_include_directories(tauex_server_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(tauex_server_${name} PUBLIC ${ARG_DEPENDS})
  tauex_apply_options(tauex_server_${name})
endfunction()

# Routing, RFC 9457 problems, static files, multipart bodies.
tauex_server_layer(http
  SOURCES src/http/problem.cpp src/http/router.cpp src/http/static_files.cpp
          src/http/multipart.cpp
  DEPENDS tauex::core nlohmann_json::nlohmann_json Boost::headers)
# A hub per run: snapshot, ordered frames, bounded viewer queues.
tauex_server_layer(stream
  SOURCES src/stream/stream_encoder.cpp src/stream/run_hub.cpp
  DEPENDS tauex::io Threads::Threads)
# SQLite records, durable files, trace CSV.
tauex_server_layer(storage
  SOURCES src/storage/store.cpp src/storage/run_store.cpp src/storage/experiment_store.cpp
          src/storage/sqlite.cpp src/storage/durable_file.cpp src/storage/run_csv.cpp
  DEPENDS tauex::core nlohmann_json::nlohmann_json SQLite::SQLite3)
# Worker pools placed on CPUs.
tauex_server_layer(pool
  SOURCES src/pool/cpu_affinity.cpp src/pool/job_pool.cpp
  DEPENDS tauex::core Threads::Threads)
# Motion plans (POST /plans, tauex plan).
tauex_server_layer(plan
  SOURCES src/plan/motion_plan.cpp
  DEPENDS tauex::io tauex::planning tauex::cost)
# The robots and scenes the server offers, built in and uploaded.
tauex_server_layer(library
  SOURCES src/library/scene_library.cpp
  DEPENDS tauex_server_http tauex_server_pool tauex_server_storage tauex::io)
# Runs and experiments: managers, executors (engine, Slurm), the study of an experiment.
tauex_server_layer(jobs
  SOURCES src/jobs/run_metrics.cpp src/jobs/run_manager.cpp
          src/jobs/experiment_study.cpp src/jobs/experiment_manager.cpp
          src/jobs/experiment_request.cpp src/jobs/slurm_executor.cpp src/jobs/plan_manager.cpp
  DEPENDS tauex_server_library tauex_server_stream tauex::runs tauex::experiments)
# The REST routes, one file per resource, and the request checks.
tauex_server_layer(api
  SOURCES src/api/api.cpp src/api/responses.cpp src/api/library_routes.cpp
          src/api/run_routes.cpp src/api/experiment_routes.cpp
          src/api/plan_request.cpp
  DEPENDS tauex_server_jobs tauex_server_plan SQLite::SQLite3)
target_compile_definitions(tauex_server_api PRIVATE TAUEX_SOURCE_ROOT="${PROJECT_SOURCE_DIR}"
                                                    TAUEX_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# Beast sessions, WebSocket streams, access log.
tauex_server_layer(net
  SOURCES src/net/http_server.cpp src/net/access_log.cpp
  DEPENDS tauex_server_api)

add_library(tauex_server INTERFACE)
target_link_libraries(tauex_server INTERFACE tauex_server_net)

add_library(tauex_cli STATIC
  src/cli/cmd_serve.cpp
  src/cli/args.cpp
  src/cli/output.cpp
  src/cli/cmd_robots.cpp
  src/cli/cmd_scenes.cpp
  src/cli/cmd_run.cpp)
target_include_directories(tauex_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tauex_cli PUBLIC tauex::io tauex_server tauex::runs)
tauex_apply_options(tauex_cli)
target_sources(tauex_cli PRIVATE src/cli/cmd_energy.cpp)
target_link_libraries(tauex_cli PUBLIC tauex::cost)
target_sources(tauex_cli PRIVATE src/cli/cmd_plan.cpp)
target_link_libraries(tauex_cli PUBLIC tauex::planning)
target_sources(tauex_cli PRIVATE src/cli/cmd_experiment.cpp)
target_sources(tauex_cli PRIVATE src/cli/exploration_study_cli.cpp src/cli/study_report_cli.cpp)
target_link_libraries(tauex_cli PUBLIC tauex::experiments)
target_link_libraries(tauex_cli PUBLIC tauex::coverage)

add_executable(tauex src/main.cpp)
target_link_libraries(tauex PRIVATE tauex_cli)
tauex_apply_options(tauex)
