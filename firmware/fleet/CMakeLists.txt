# usv_fleet: one vessel's end of the fleet link (docs/link.md, "The vessel's end"), used by the
# vessel application and by the simulator's runs so that both hold and age trajectories alike.
add_library(usv_fleet STATIC fleet_link_client.cpp neighbour_set.cpp)
target_include_directories(usv_fleet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(usv_fleet PUBLIC usv_control usv_link usv_hal_core PRIVATE usv_warnings usv_embedded_flags)
