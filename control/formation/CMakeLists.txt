target_sources(usv_control PRIVATE leader_path.cpp formation_geometry.cpp desired_state.cpp
                                   tracking_differentiator.cpp input_limits.cpp
                                   follower_reference.cpp transition_reference.cpp
                                   trapezoid_profile.cpp path_time_shift.cpp)
