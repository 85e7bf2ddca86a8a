usv_add_gtest(test_pid test_pid_tracker.cpp)
target_link_libraries(test_pid PRIVATE usv_control)
