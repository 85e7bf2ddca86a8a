# HAL interfaces (CanFrame, CanBus, Clock, FleetLink) shared by the codec, the drivers and the firmware.
add_library(usv_hal_core STATIC can_status.cpp link_status.cpp text.cpp)
target_include_directories(usv_hal_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_hal_core PRIVATE usv_warnings usv_embedded_flags)
