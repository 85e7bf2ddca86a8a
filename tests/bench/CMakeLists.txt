# usv-bench: one Google Benchmark executable for the whole project (docs/benchmarks.md);
# benchmark_main provides main(). usv-bench-driver: the deterministic instruction counts
# (callgrind) and the memory figures of ./run.sh bench.
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)

# The closed-loop run of case 3 the MPC and formation benchmarks replay.
# Not part of `all` (EXCLUDE_FROM_ALL): the test suite never runs them, and they are a tenth of
# the release build. ./run.sh bench builds them by name.
add_library(usv_bench_harness STATIC EXCLUDE_FROM_ALL bench_harness.cpp)
target_include_directories(usv_bench_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(usv_bench_harness PUBLIC usv_sim usv_control PRIVATE usv_warnings)

set(USV_BENCH_SOURCES
  bench_qp.cpp
  bench_mpc.cpp
  bench_horizon.cpp  # QihMpc<Np, Np> for five horizons: slow to compile, kept apart
  bench_can.cpp
  bench_estimation.cpp
  ${CMAKE_SOURCE_DIR}/tests/estimation/estimation_sim.cpp  # the estimator's case 1 bench, replayed
)

add_executable(usv-bench EXCLUDE_FROM_ALL ${USV_BENCH_SOURCES})
# QihMpc<30, 30>'s QP with separation rows has a 210 x 91 row matrix (153 KB): above Eigen's
# 128 KB check for fixed-size objects, which is for objects on the stack; the benchmark keeps the
# controller on the heap (make_unique), as the product keeps it static.
set_source_files_properties(bench_horizon.cpp PROPERTIES COMPILE_DEFINITIONS EIGEN_STACK_ALLOCATION_LIMIT=262144)
target_link_libraries(usv-bench PRIVATE benchmark::benchmark_main usv_qp_io usv_control usv_bench_harness usv_fw_rig
                                        usv_can usv_warnings)
target_include_directories(usv-bench PRIVATE ${CMAKE_SOURCE_DIR}/tests/estimation)
target_compile_definitions(usv-bench PRIVATE USV_QP_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data/qp")

add_executable(usv-bench-driver EXCLUDE_FROM_ALL bench_driver.cpp)
target_link_libraries(usv-bench-driver PRIVATE usv_bench_harness usv_fw_rig usv_alloc_counter Threads::Threads
                                               usv_warnings)

# usv-bench-separation: the MPC step with 0, 2 and 8 neighbours' separation rows on a closed
# loop of its own (docs/separation.md); links usv_control only, so it builds in minutes.
add_executable(usv-bench-separation EXCLUDE_FROM_ALL bench_separation.cpp)
target_link_libraries(usv-bench-separation PRIVATE benchmark::benchmark_main usv_control usv_warnings)
