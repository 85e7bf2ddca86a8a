usv_add_gtest(test_firmware test_firmware_config.cpp test_failsafe_monitor.cpp test_sensor_inputs.cpp
              test_vessel_loop.cpp test_wire_values.cpp test_fleet_link_client.cpp test_neighbour_set.cpp
              test_sensor_model.cpp)
target_link_libraries(test_firmware PRIVATE usv_firmware usv_sim usv_hal_sim usv_alloc_counter)
target_compile_definitions(test_firmware PRIVATE USV_FIRMWARE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/firmware/config"
                                            USV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sim_host/scenarios"
                                            USV_DBC_FILE="${PROJECT_SOURCE_DIR}/hal/can/usv.dbc")

# Label lockstep, not firmware: whole simulated missions, not unit tests (the aarch64-unit preset).
usv_add_gtest(test_lockstep LABEL lockstep test_lockstep.cpp test_lockstep_soak.cpp test_hil_native.cpp
              test_lockstep_sensors.cpp
              test_lockstep_fleet.cpp)
target_compile_definitions(test_lockstep PRIVATE USV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sim_host/scenarios")
target_link_libraries(test_lockstep PRIVATE usv_sim usv_alloc_counter)

usv_add_gtest(test_usv_fw_cli LABEL cli test_usv_fw_cli.cpp)
target_link_libraries(test_usv_fw_cli PRIVATE usv_test_support)
target_compile_definitions(test_usv_fw_cli PRIVATE USV_FW_BINARY="${USV_TEST_LAUNCHER}$<TARGET_FILE:usv-fw>"
                                                   USV_FIRMWARE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/firmware/config")
add_dependencies(test_usv_fw_cli usv-fw)
