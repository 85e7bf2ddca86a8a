usv_add_gtest(test_controller test_leader_broadcast.cpp test_leader_controller.cpp test_vessel_controller.cpp
              test_vessel_controller_estimator.cpp
              test_hold_course.cpp test_leader_transition.cpp)
target_link_libraries(test_controller PRIVATE usv_control usv_alloc_counter)
