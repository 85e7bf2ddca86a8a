# usv-bench: one Google Benchmark executable for the whole project. Add new benchmark sources
# to USV_BENCH_SOURCES (bench_qp.cpp first); benchmark_main provides main().
find_package(benchmark REQUIRED)

set(USV_BENCH_SOURCES
  bench_qp.cpp
)

add_executable(usv-bench ${USV_BENCH_SOURCES})
target_link_libraries(usv-bench PRIVATE benchmark::benchmark_main usv_qp_io usv_control usv_warnings)
target_compile_definitions(usv-bench PRIVATE USV_QP_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data/qp")
