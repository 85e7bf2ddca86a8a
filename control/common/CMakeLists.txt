target_sources(usv_control PRIVATE angles.cpp)
