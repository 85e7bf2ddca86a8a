usv_add_gtest(test_mpc test_riccati.cpp)
target_link_libraries(test_mpc PRIVATE usv_control)
