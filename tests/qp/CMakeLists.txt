# QP solver tests (control/qp). See docs/qp.md for what each proves.
set(USV_QP_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data/qp")

usv_add_gtest(usv_qp_tests test_qp_kkt.cpp test_qp_brute_force.cpp test_qp_edge_cases.cpp test_qp_paths.cpp
              test_qp_kernels.cpp test_hessian_factor.cpp test_row_structure.cpp test_working_set_factor.cpp
              test_qp_conditioning.cpp)
target_link_libraries(usv_qp_tests PRIVATE usv_control usv_alloc_counter usv_test_linalg)

# Zero-allocation proof: Eigen's runtime malloc guard plus the counting new/malloc hooks.
usv_add_gtest(usv_qp_alloc_tests test_qp_alloc.cpp)
target_link_libraries(usv_qp_alloc_tests PRIVATE usv_control usv_alloc_counter usv_test_linalg)
target_compile_definitions(usv_qp_alloc_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)

# Reference sequences, file formats and the usv-qp command (black box).
usv_add_gtest(usv_qp_io_tests LABEL qp_io test_qp_reference.cpp test_qp_io.cpp test_qp_tool.cpp)
target_link_libraries(usv_qp_io_tests PRIVATE usv_qp_io usv_control usv_test_linalg)
target_compile_definitions(usv_qp_io_tests PRIVATE USV_QP_DATA_DIR="${USV_QP_DATA_DIR}"
                                                   USV_QP_TOOL="${USV_TEST_LAUNCHER}$<TARGET_FILE:usv-qp>")
add_dependencies(usv_qp_io_tests usv-qp)

