# usv_alloc_counter: counting global operator new/delete (+ glibc malloc interposition outside
# ASan) for zero-allocation tests. Link it into a test executable; see alloc_counter.hpp.
add_library(usv_alloc_counter STATIC alloc_counter.cpp)
target_include_directories(usv_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(usv_alloc_counter PRIVATE usv_warnings)
# Its operator new throws std::bad_alloc, also in the coverage build, which compiles everything
# else with -fno-exceptions (CMakePresets.json, docs/quality.md "Coverage").
target_compile_options(usv_alloc_counter PRIVATE -fexceptions)

# usv_test_support: header-only helpers (subprocess.hpp for CLI tests).
add_library(usv_test_support INTERFACE)
target_include_directories(usv_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# usv_test_linalg: the tests' dynamic-size linear algebra truths (test_linalg.hpp), compiled once.
add_library(usv_test_linalg STATIC test_linalg.cpp)
target_include_directories(usv_test_linalg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(usv_test_linalg PUBLIC Eigen3::Eigen PRIVATE usv_warnings)
# Checking like the tests that forbid heap use while they measure, so that every copy of the
# inline Eigen allocation functions the linker may pick is the checking one.
target_compile_definitions(usv_test_linalg PRIVATE EIGEN_RUNTIME_NO_MALLOC)
