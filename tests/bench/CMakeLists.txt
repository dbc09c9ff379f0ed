# Benchmarks: Google Benchmark binaries in bin/, run by hand or by `tests/bench/run_all.sh`,
# never as part of the default test suite.

function(tauex_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  tauex_apply_options(${name})
endfunction()

tauex_add_benchmark(bench_core SOURCES bench_core.cpp LIBS tauex::io)
tauex_add_benchmark(bench_dynamics SOURCES bench_dynamics.cpp LIBS tauex::cost tauex::io)
set_source_files_properties(bench_dynamics.cpp PROPERTIES COMPILE_OPTIONS -UNDEBUG)
tauex_add_benchmark(bench_exploration SOURCES bench_exploration.cpp
  LIBS tauex::exploration tauex::io)
tauex_add_benchmark(bench_coverage SOURCES bench_coverage.cpp LIBS tauex::coverage)
