# `tauex run` on a short E1 exploration, once on one thread and once on three: trace.csv,
# trajectory.csv, events.jsonl and the maps must be byte-identical, summary.json equal apart
# from its wall-clock field (wall_time_s).
# Inputs: TAUEX (the executable), WORK_DIR (scratch directory, recreated).

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
file(WRITE ${WORK_DIR}/scenario.json
     "{\"scene\": \"E1\", \"algorithm\": \"exp_tau_rrt_star\", \"seed\": 7,\n"
     " \"params\": {\"K\": 300, \"max_iterations\": 3}}\n")

foreach(threads 1 3)
  execute_process(COMMAND ${TAUEX} run ${WORK_DIR}/scenario.json --out ${WORK_DIR}/t${threads}
                          --threads ${threads} --quiet
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "tauex run --threads ${threads} failed (${rc}):\n${out}\n${err}")
  endif()
endforeach()

foreach(name trace.csv trajectory.csv events.jsonl map.bt map.ot)
  file(SHA256 ${WORK_DIR}/t1/${name} a)
  file(SHA256 ${WORK_DIR}/t3/${name} b)
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "${name} differs between --threads 1 and --threads 3")
  endif()
endforeach()

file(READ ${WORK_DIR}/t1/trace.csv trace)
string(REGEX MATCHALL "\nscan," scans "${trace}")
list(LENGTH scans n)
if(n LESS 3)
  message(FATAL_ERROR "expected at least 3 scans in trace.csv, got ${n}:\n${trace}")
endif()

foreach(threads 1 3)
  file(READ ${WORK_DIR}/t${threads}/summary.json s)
  string(REGEX REPLACE "\"wall_time_s\": [^,\n]*" "" s "${s}")
  set(summary${threads} "${s}")
endforeach()
if(NOT summary1 STREQUAL summary3)
  message(FATAL_ERROR "summary.json differs beyond wall_time_s:\n${summary1}\n---\n${summary3}")
endif()
