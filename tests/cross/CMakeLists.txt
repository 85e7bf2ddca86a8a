# Same numbers on every target (docs/cross.md): usv-trace-case3 writes the first 200 control
# steps of case 3 with Method 1 in exact (hexadecimal) floating point. In a cross build the
# cross-built program writes its trace under emulation, then the native program of the release
# build tree (USV_NATIVE_BUILD_DIR) recomputes the run and compares, to 1e-9 relative.
add_executable(usv-trace-case3 trace_case3.cpp)
target_link_libraries(usv-trace-case3 PRIVATE usv_sim usv_warnings)

if(CMAKE_CROSSCOMPILING)
  set(USV_NATIVE_BUILD_DIR "${PROJECT_SOURCE_DIR}/build/release" CACHE PATH
      "Native build tree whose bin/usv-trace-case3 is the reference of cross_case3_matches_native")
  set(trace_file ${CMAKE_CURRENT_BINARY_DIR}/case3_trace_${CMAKE_SYSTEM_PROCESSOR}.txt)
  set(native_trace_tool ${USV_NATIVE_BUILD_DIR}/bin/usv-trace-case3)
  # COMMAND names a target: CTest runs it through CMAKE_CROSSCOMPILING_EMULATOR.
  add_test(NAME cross_case3_trace COMMAND usv-trace-case3 --write ${trace_file} --steps 200)
  # Label compare: the aarch64-unit test preset of ./run.sh test-aarch64 selects them with the unit tests.
  set_tests_properties(cross_case3_trace PROPERTIES LABELS "sim;compare" TIMEOUT 600
                       FIXTURES_SETUP cross_case3)
  add_test(NAME cross_case3_matches_native COMMAND ${native_trace_tool} --compare ${trace_file} --steps 200)
  set_tests_properties(cross_case3_matches_native PROPERTIES LABELS "sim;compare" TIMEOUT 600
                       FIXTURES_REQUIRED cross_case3 REQUIRED_FILES "${native_trace_tool}")
endif()
