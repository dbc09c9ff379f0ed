# The `tauex` executable: command-line interface (and, later, the HTTP/WebSocket server).

add_library(tauex_cli STATIC
  src/cli/args.cpp
  src/cli/commands.cpp
  src/cli/output.cpp
  src/cli/cmd_robots.cpp
  src/cli/cmd_scenes.cpp
  src/cli/cmd_run.cpp
  src/cli/run_recorder.cpp)
target_include_directories(tauex_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tauex_cli PUBLIC tauex::io tauex::exploration)
tauex_apply_options(tauex_cli)
target_sources(tauex_cli PRIVATE src/cli/cmd_energy.cpp)
target_link_libraries(tauex_cli PUBLIC tauex::cost)
target_sources(tauex_cli PRIVATE src/cli/cmd_plan.cpp)
target_link_libraries(tauex_cli PUBLIC tauex::planning)

add_executable(tauex src/main.cpp)
target_link_libraries(tauex PRIVATE tauex_cli)
tauex_apply_options(tauex)
