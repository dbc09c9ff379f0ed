# libFuzzer targets (configure preset `fuzz`: clang 14, ASan + UBSan, TAUEX_BUILD_FUZZERS=ON).
# Not part of the test suite; tests/fuzz/run.sh builds the seed corpora and runs them.

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TAUEX_BUILD_FUZZERS needs clang (cmake --preset fuzz uses clang++-14)")
endif()

# tauex_add_fuzzer(NAME SOURCES ... LIBS ...): one libFuzzer binary in bin/.
function(tauex_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE TAUEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  tauex_apply_options(${name})
endfunction()

tauex_add_fuzzer(fuzz_scenario
  SOURCES scenario_fuzzer.cpp
  LIBS tauex::io tauex::exploration tauex::coverage)

tauex_add_fuzzer(fuzz_http
  SOURCES http_fuzzer.cpp
  LIBS tauex_server)
