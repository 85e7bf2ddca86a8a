# usv_firmware: the vessel application's logic (configuration, loop cycle, sensor checks,
# failsafe, allocation), linked by usv-fw and by the simulator's lock-step harness.
add_library(usv_firmware STATIC key_value_file.cpp shared_keys.cpp firmware_config.cpp sensor_inputs.cpp sensor_measurements.cpp
                                failsafe_monitor.cpp allocation.cpp vessel_app.cpp gnss_clock.cpp)
target_include_directories(usv_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(usv_firmware PUBLIC usv_control usv_can usv_hal_core usv_fleet PRIVATE usv_warnings usv_embedded_flags)

if(TARGET usv_hal_linux)
  add_executable(usv-fw main.cpp bench_loop.cpp)
  target_link_libraries(usv-fw PRIVATE usv_firmware usv_fw_rig usv_hal_linux usv_link_linux usv_warnings usv_embedded_flags)
endif()
