target_sources(usv_control PRIVATE pid_tracker.cpp)
