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

# Every QP of a closed-loop run (docs/qp.md): the fixture writes the case-1 article-variant dump
# with usv-sim (0.3 s, 22 MB in the build tree), the test solves all 3003 QPs cold and warm; and the
# three QPs of the defects as found (data/, 21 KB).
# Host builds only: under qemu the run and the quadruple-precision check are slow.
if(NOT CMAKE_CROSSCOMPILING)
  set(USV_QP_MPC_DUMP "${CMAKE_CURRENT_BINARY_DIR}/case1_article_qps.txt")
  add_executable(usv_qp_dump_tests test_qp_mpc_dump.cpp)
  target_link_libraries(usv_qp_dump_tests PRIVATE usv_qp_io usv_control GTest::gtest GTest::gtest_main usv_warnings)
  target_compile_definitions(usv_qp_dump_tests PRIVATE USV_QP_MPC_DUMP="${USV_QP_MPC_DUMP}"
                             USV_QP_DEFECT_FILE="${CMAKE_CURRENT_SOURCE_DIR}/data/case1_article_follower2_qp123_125.txt")
  add_dependencies(usv_qp_dump_tests usv-sim)
  add_test(NAME QpMpcDumpGenerate
           COMMAND usv-sim run --case 1 --method nmpc --variant article --dump-qp ${USV_QP_MPC_DUMP}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/case1_article_run)
  set_tests_properties(QpMpcDumpGenerate PROPERTIES FIXTURES_SETUP qp_mpc_dump LABELS qp TIMEOUT 300)
  add_test(NAME QpMpcDump.CaseOneArticle COMMAND usv_qp_dump_tests)
  set_tests_properties(QpMpcDump.CaseOneArticle PROPERTIES FIXTURES_REQUIRED qp_mpc_dump LABELS qp TIMEOUT 300)
endif()
