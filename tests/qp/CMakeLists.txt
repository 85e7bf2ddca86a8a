# QP solver tests (control/qp). All link usv_control; see docs/qp.md for what each proves.
usv_add_gtest(usv_qp_tests test_qp_kkt.cpp test_qp_brute_force.cpp test_qp_edge_cases.cpp)
target_link_libraries(usv_qp_tests PRIVATE usv_control usv_alloc_counter)

# Zero-allocation proof: Eigen's runtime malloc guard plus the counting new/malloc hooks.
usv_add_gtest(usv_qp_alloc_tests test_qp_alloc.cpp)
target_link_libraries(usv_qp_alloc_tests PRIVATE usv_control usv_alloc_counter)
target_compile_definitions(usv_qp_alloc_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
