# The onboard estimator (control/estimation/, docs/estimation.md). estimation_sim.* is the test
# bench: the article's case 1 truth, the sensors and the chi-square helpers.
usv_add_gtest(test_estimation estimation_sim.cpp test_measurement_model.cpp test_scalar_update.cpp
              test_time_ordered_buffer.cpp test_process_model.cpp test_chi_square.cpp test_consistency.cpp test_vessel_ekf.cpp test_filter_consistency.cpp
              test_filter_robustness.cpp)
target_link_libraries(test_estimation PRIVATE usv_control usv_alloc_counter usv_test_linalg)
# Eigen asserts on any heap use inside the filter while set_is_malloc_allowed(false).
target_compile_definitions(test_estimation PRIVATE EIGEN_RUNTIME_NO_MALLOC)
