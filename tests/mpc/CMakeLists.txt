usv_add_gtest(test_mpc test_riccati.cpp test_qih_mpc.cpp test_condensing.cpp test_terminal_weight.cpp
              test_mpc_paths.cpp test_prediction_reuse.cpp)
target_link_libraries(test_mpc PRIVATE usv_control usv_alloc_counter usv_test_linalg)
# Eigen asserts on any heap use inside the instantiated MPC while set_is_malloc_allowed(false).
target_compile_definitions(test_mpc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
# Separation rows (docs/separation.md): geometry, KKT, exact penalty, closed loops, no heap.
usv_add_gtest(test_separation test_separation.cpp LABEL mpc)
target_link_libraries(test_separation PRIVATE usv_control usv_alloc_counter)
target_compile_definitions(test_separation PRIVATE EIGEN_RUNTIME_NO_MALLOC)
