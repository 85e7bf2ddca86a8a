target_sources(usv_control PRIVATE vessel_model.cpp)
