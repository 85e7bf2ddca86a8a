# libFuzzer targets for the parsers, decoders and the QP solver (docs/quality.md, "Fuzzing").
# Configured only with -DUSV_FUZZ=ON (preset `fuzz`) and Clang. The targets link fuzz-local copies
# of the project libraries they need, built from the same sources with coverage instrumentation
# and the sanitizers, so the rest of the build tree stays uninstrumented.
option(USV_FUZZ "Build the libFuzzer targets (Clang only)" OFF)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "USV_FUZZ=ON needs Clang (libFuzzer); ${CMAKE_CXX_COMPILER_ID} cannot build tests/fuzz")
  return()
endif()

set(USV_FUZZ_SECONDS 8 CACHE STRING "Seconds each CTest fuzz test (label fuzz) fuzzes its target")

# vptr: the vessel-side sources are built without RTTI (as in the asan preset). No recovery: any
# UBSan report aborts, so libFuzzer sees it as a crash.
set(USV_FUZZ_COMMON_FLAGS -fno-sanitize=vptr -fno-sanitize-recover=all -fno-omit-frame-pointer)
set(USV_FUZZ_LIB_FLAGS -fsanitize=fuzzer-no-link,address,undefined ${USV_FUZZ_COMMON_FLAGS})
set(USV_FUZZ_TARGET_FLAGS -fsanitize=fuzzer,address,undefined ${USV_FUZZ_COMMON_FLAGS})

# usv_fuzz_sources_of(<target> <var>): the .cpp sources of a project library, as absolute paths.
function(usv_fuzz_sources_of target var)
  get_target_property(sources ${target} SOURCES)
  get_target_property(dir ${target} SOURCE_DIR)
  set(result "")
  foreach(source IN LISTS sources)
    if(source MATCHES "\\.cpp$")
      if(NOT IS_ABSOLUTE "${source}")
        set(source "${dir}/${source}")
      endif()
      list(APPEND result "${source}")
    endif()
  endforeach()
  set(${var} ${result} PARENT_SCOPE)
endfunction()

# usv_fuzz_library(<name> <sources>...): an instrumented static library, not built by `all`.
function(usv_fuzz_library name)
  add_library(${name} STATIC EXCLUDE_FROM_ALL ${ARGN})
  target_compile_options(${name} PRIVATE ${USV_FUZZ_LIB_FLAGS})
endfunction()

# The method (usv_control): the QP solver is header-only, the parsers need the leader path.
usv_fuzz_sources_of(usv_control control_sources)
# The MPC's terminal ingredients (a fifth of the compile time of control/) are not reached.
list(FILTER control_sources EXCLUDE REGEX "/mpc/terminal_ingredients\\.cpp$")
# Nor the product sizes of QihMpc and QpSolver (instances/): the targets have their own.
list(FILTER control_sources EXCLUDE REGEX "/instances/[^/]*\\.cpp$")
usv_fuzz_library(usv_fuzz_control ${control_sources})
target_include_directories(usv_fuzz_control PUBLIC ${PROJECT_SOURCE_DIR}/control)
target_compile_definitions(usv_fuzz_control PUBLIC EIGEN_NO_AUTOMATIC_RESIZING)
target_link_libraries(usv_fuzz_control PUBLIC Eigen3::Eigen PRIVATE usv_warnings usv_embedded_flags)

# The NMEA 2000 codec (usv_can) and the HAL interfaces it includes (usv_hal_core).
usv_fuzz_sources_of(usv_can can_sources)
usv_fuzz_sources_of(usv_hal_core hal_core_sources)
usv_fuzz_library(usv_fuzz_can ${can_sources} ${hal_core_sources})
target_include_directories(usv_fuzz_can PUBLIC ${PROJECT_SOURCE_DIR}/hal/can/include
                                               ${PROJECT_SOURCE_DIR}/hal/core/include)
target_link_libraries(usv_fuzz_can PRIVATE usv_warnings usv_embedded_flags)

# The fleet link (usv_link: datagrams, tag, receiver; libsodium itself is the system's, not
# instrumented).
usv_fuzz_sources_of(usv_link link_sources)
usv_fuzz_library(usv_fuzz_link ${link_sources})
target_include_directories(usv_fuzz_link PUBLIC ${PROJECT_SOURCE_DIR}/hal/link/include)
target_link_libraries(usv_fuzz_link PUBLIC usv::sodium PRIVATE usv_warnings usv_embedded_flags)

# The key = value reader, the path keys and the firmware configuration (from usv_firmware, whose
# other sources are not needed).
set(fw_dir ${PROJECT_SOURCE_DIR}/firmware/src)
usv_fuzz_library(usv_fuzz_config ${fw_dir}/key_value_file.cpp ${fw_dir}/shared_keys.cpp ${fw_dir}/firmware_config.cpp)
target_include_directories(usv_fuzz_config PUBLIC ${fw_dir})
# firmware_config.cpp reads the thruster timeout into can::ThrusterControl (can/command_messages.hpp).
target_link_libraries(usv_fuzz_config PUBLIC usv_fuzz_control usv_fuzz_can PRIVATE usv_warnings usv_embedded_flags)

# QP file readers (usv_qp_io).
usv_fuzz_library(usv_fuzz_qp_io ${PROJECT_SOURCE_DIR}/sim_host/qp_tool/qp_io.cpp)
target_include_directories(usv_fuzz_qp_io PUBLIC ${PROJECT_SOURCE_DIR}/sim_host/qp_tool)
target_link_libraries(usv_fuzz_qp_io PUBLIC usv_fuzz_control PRIVATE usv_warnings)

# The allocation counter of tests/support (under ASan it counts operator new only).
usv_fuzz_library(usv_fuzz_alloc_counter ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp)
target_include_directories(usv_fuzz_alloc_counter PUBLIC ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(usv_fuzz_alloc_counter PRIVATE usv_warnings)

# usv_add_fuzz_target(<name> [SOURCES <extra sources>...] [LIBS <libraries>...]): the executable
# <name> from <name>.cpp, and the CTest test <name> (label fuzz): USV_FUZZ_SECONDS of fuzzing from a
# fresh copy of corpus/<name>/, with dict/<name>.dict when present; fails on any crash, leak,
# timeout (-timeout=10) or out-of-memory (-rss_limit_mb=2048).
function(usv_add_fuzz_target name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp ${arg_SOURCES})
  target_compile_options(${name} PRIVATE ${USV_FUZZ_TARGET_FLAGS})
  target_link_options(${name} PRIVATE ${USV_FUZZ_TARGET_FLAGS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} usv_warnings)
  set(dict "")
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dict/${name}.dict)
    set(dict ${CMAKE_CURRENT_SOURCE_DIR}/dict/${name}.dict)
  endif()
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${name}> -DCORPUS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${name} -DSECONDS=${USV_FUZZ_SECONDS} -DDICT=${dict}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz_test.cmake)
  math(EXPR timeout "${USV_FUZZ_SECONDS} + 300")
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT ${timeout})
endfunction()

usv_add_fuzz_target(fuzz_can_decoders LIBS usv_fuzz_can)
usv_add_fuzz_target(fuzz_reassembler LIBS usv_fuzz_can)
usv_add_fuzz_target(fuzz_config_parser LIBS usv_fuzz_config)
# Only the scenario parser of usv_sim (which links the NMPC, the simulator and the CLI).
usv_add_fuzz_target(fuzz_scenario_parser SOURCES ${PROJECT_SOURCE_DIR}/sim_host/scenario_file.cpp
                    LIBS usv_fuzz_config)
target_include_directories(fuzz_scenario_parser PRIVATE ${PROJECT_SOURCE_DIR}/sim_host)
usv_add_fuzz_target(fuzz_qp_reader LIBS usv_fuzz_qp_io)
usv_add_fuzz_target(fuzz_qp_solver LIBS usv_fuzz_control usv_fuzz_alloc_counter)
# Eigen's own guard: any heap allocation by Eigen inside the guarded solve asserts.
target_compile_definitions(fuzz_qp_solver PRIVATE EIGEN_RUNTIME_NO_MALLOC)
usv_add_fuzz_target(fuzz_link_receiver LIBS usv_fuzz_link)

# The seed generator (not a fuzzer): writes the binary seeds of corpus/ from the real encoders.
add_executable(fuzz_make_seeds EXCLUDE_FROM_ALL make_seeds.cpp)
target_compile_options(fuzz_make_seeds PRIVATE ${USV_FUZZ_LIB_FLAGS})
target_link_options(fuzz_make_seeds PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
target_link_libraries(fuzz_make_seeds PRIVATE usv_fuzz_can usv_fuzz_link usv_warnings)
