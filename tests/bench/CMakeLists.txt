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
  LIBS tauex::runs tauex::io)
tauex_add_benchmark(bench_coverage SOURCES bench_coverage.cpp LIBS tauex::coverage)
if(TAUEX_HAVE_OMPL)
  # libompl.so carries its own Boost dependencies, so link it alone: Debian's omplConfig also
  # lists Boost's development symlinks (libboost_filesystem.so), which need not be installed.
  find_library(TAUEX_OMPL_LIBRARY NAMES ompl HINTS ${OMPL_LIBRARY_DIRS})
  tauex_add_benchmark(bench_planners SOURCES bench_planners.cpp
    LIBS tauex::planning tauex::io ${TAUEX_OMPL_LIBRARY})
  target_include_directories(bench_planners SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
endif()
