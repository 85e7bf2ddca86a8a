# CTest driver of one fuzz target (tests/fuzz/CMakeLists.txt): fuzz SECONDS from a fresh copy of
# the seed corpus (the checked-in corpus never grows), fail on any crash, leak, timeout or OOM.
#   cmake -DFUZZER=<exe> -DCORPUS=<dir> -DWORK=<dir> -DSECONDS=<s> [-DSEED=<n>] [-DDICT=<file>] -P run_fuzz_test.cmake
foreach(var FUZZER CORPUS WORK SECONDS)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_fuzz_test.cmake: -D${var}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/corpus" "${WORK}/artifacts")
file(COPY "${CORPUS}/" DESTINATION "${WORK}/corpus")

set(args -max_total_time=${SECONDS} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
         "-artifact_prefix=${WORK}/artifacts/")
if(SEED)
  list(APPEND args "-seed=${SEED}")
endif()
if(DICT)
  list(APPEND args "-dict=${DICT}")
endif()
execute_process(COMMAND "${FUZZER}" ${args} "${WORK}/corpus" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(GLOB found "${WORK}/artifacts/*")
  message(FATAL_ERROR "${FUZZER} exited with ${rc}; saved inputs: ${found}")
endif()
file(REMOVE_RECURSE "${WORK}")
