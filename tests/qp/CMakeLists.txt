# QP solver tests (control/qp). All link usv_control; see docs/qp.md for what each proves.
usv_add_gtest(usv_qp_tests test_qp_kkt.cpp)
target_link_libraries(usv_qp_tests PRIVATE usv_control)
