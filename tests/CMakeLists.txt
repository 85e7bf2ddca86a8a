# Cross builds (toolchain/, docs/cross.md): every test carries the label `cross`, test programs
# run under CMAKE_CROSSCOMPILING_EMULATOR (qemu), and a test that starts one of our programs by
# path puts USV_TEST_LAUNCHER ("" natively, "qemu-<arch> -L <sysroot> " when cross) in front.
set(USV_TEST_LAUNCHER "")
if(CMAKE_CROSSCOMPILING)
  set_property(DIRECTORY PROPERTY LABELS cross)
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " USV_TEST_LAUNCHER)
    string(APPEND USV_TEST_LAUNCHER " ")
  endif()
endif()

option(USV_UNITY_TESTS "Compile each test program as one translation unit" ON)

# Every test program's label (its folder, or LABEL) says what kind it is. Unit tests (a part of
# the code against an independent truth) build and run in `./run.sh test` under asan, and in CI
# also under qemu-aarch64 (GCC -O2: ./run.sh test-aarch64); the release stage of `./run.sh test`
# builds the programs, the integration tests (whole runs, the command-line programs, HIL) and
# nothing else: the target usv-suite-release and the test preset release-suite (docs/quality.md,
# "Suite time"). `ctest --preset release` after a full build runs both kinds.
set(USV_UNIT_TEST_LABELS model formation observer estimation controller qp mpc can link hal firmware pid)
set(USV_INTEGRATION_TEST_LABELS sim lockstep cli qp_io)

# usv_add_gtest(<target> [LABEL <label>] [UNITY_BATCH <n>] <sources>...): one GoogleTest
# executable, registered with CTest, its tests labelled with the folder they come from (model, qp,
# mpc, ...) or <label>. UNITY_BATCH: at most n files per translation unit, for a program whose
# files are heavy enough to be worth compiling on both cores.
function(usv_add_gtest target)
  cmake_parse_arguments(arg "" "LABEL;UNITY_BATCH" "" ${ARGN})
  add_executable(${target} ${arg_UNPARSED_ARGUMENTS})
  # One translation unit per test program: the test files of a program share most of their
  # headers (GoogleTest, Eigen) and template instances (solver shapes, the MPC), which otherwise
  # compile once per file; the suite is compile-bound (docs/quality.md, "Suite time").
  set_target_properties(${target} PROPERTIES UNITY_BUILD ${USV_UNITY_TESTS})
  if(arg_UNITY_BATCH)
    set_target_properties(${target} PROPERTIES UNITY_BUILD_BATCH_SIZE ${arg_UNITY_BATCH})
  endif()
  target_link_libraries(${target} PRIVATE GTest::gtest GTest::gtest_main usv_warnings)
  get_filename_component(part ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  if(arg_LABEL)
    set(part ${arg_LABEL})
  endif()
  if(part IN_LIST USV_INTEGRATION_TEST_LABELS)
    set_property(GLOBAL APPEND PROPERTY USV_INTEGRATION_TEST_PROGRAMS ${target})
  elseif(NOT part IN_LIST USV_UNIT_TEST_LABELS)
    message(FATAL_ERROR "test program ${target}: its label '${part}' is in neither USV_UNIT_TEST_LABELS nor "
                        "USV_INTEGRATION_TEST_LABELS (tests/CMakeLists.txt; the test presets' filters follow them)")
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 120
                       PROPERTIES TIMEOUT 600 LABELS ${part})
endfunction()

# Google Benchmark is not built for the target: usv-bench is host-only (docs/cross.md).
set(USV_TEST_PARTS support model formation pid sim qp mpc observer estimation controller hal can link firmware bench cross hil)
# The sanitizer preset skips them too: timings under ASan mean nothing, and they are heavy to compile.
option(USV_BUILD_BENCH "Build usv-bench and its drivers" ON)
if(CMAKE_CROSSCOMPILING OR NOT USV_BUILD_BENCH)
  list(REMOVE_ITEM USV_TEST_PARTS bench)
endif()
foreach(part ${USV_TEST_PARTS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
if(USV_FUZZ)
  add_subdirectory(fuzz)
endif()

# usv-unit-tests: usv-fw and the unit-test programs the aarch64-unit presets build and run (the
# compare test's usv-trace-case3 included). One make goal, so that its targets build in parallel:
# the Makefile generator builds the goals of `--target a b c` one after another.
set(USV_UNIT_TEST_TARGETS usv-fw test_vessel_model test_formation test_observer test_controller usv_qp_tests
    usv_qp_alloc_tests test_mpc test_can test_link test_link_linux test_hal_sim test_hal_sim_alloc test_firmware
    usv-trace-case3)
add_custom_target(usv-unit-tests)
add_dependencies(usv-unit-tests ${USV_UNIT_TEST_TARGETS})

# usv-suite-release: what the release stage of `./run.sh test` builds (above): the programs (usv-fw
# and usv-sim also go into the HIL VM), the integration test programs and the helpers of the
# compare and HIL tests. One make goal, so that its targets build in parallel.
get_property(usv_integration_programs GLOBAL PROPERTY USV_INTEGRATION_TEST_PROGRAMS)
add_custom_target(usv-suite-release)
add_dependencies(usv-suite-release usv-fw usv-sim usv-qp ${usv_integration_programs})
foreach(helper usv-trace-case3 hil_can_sample)
  if(TARGET ${helper})
    add_dependencies(usv-suite-release ${helper})
  endif()
endforeach()
