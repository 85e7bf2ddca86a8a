usv_add_gtest(test_formation test_leader_path.cpp test_formation_geometry.cpp test_desired_state.cpp
              test_tracking_differentiator.cpp test_heading_switch.cpp test_input_limits.cpp test_transition_reference.cpp
              test_path_time_shift.cpp test_angles.cpp)
target_link_libraries(test_formation PRIVATE usv_control)
