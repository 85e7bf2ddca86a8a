usv_add_gtest(test_sim test_metrics.cpp test_pid_runs.cpp test_result_files.cpp test_nmpc_runs.cpp test_fleet_runs.cpp
              test_link_runs.cpp test_separation_metrics.cpp test_separation_runs.cpp
              test_scenario_file.cpp test_sensing_runs.cpp)
target_link_libraries(test_sim PRIVATE usv_sim usv_alloc_counter)
target_compile_definitions(test_sim PRIVATE USV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sim_host/scenarios")

usv_add_gtest(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE usv_test_support)
target_compile_definitions(test_cli PRIVATE USV_SIM_BINARY="${USV_TEST_LAUNCHER}$<TARGET_FILE:usv-sim>"
                                            USV_QP_BINARY="${USV_TEST_LAUNCHER}$<TARGET_FILE:usv-qp>")
add_dependencies(test_cli usv-sim usv-qp)

# control/ is pure computation: no hal/ and no operating-system header may be included there.
add_test(NAME control_has_no_os_or_hal_includes
         COMMAND ${CMAKE_COMMAND} -DCONTROL_DIR=${PROJECT_SOURCE_DIR}/control
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_control_includes.cmake)

# The sweep's worker threads; also the whole of the tsan preset (ThreadSanitizer).
usv_add_gtest(test_sweep_threads test_sweep_threads.cpp)
target_link_libraries(test_sweep_threads PRIVATE usv_sim)

# Issue 16: every input outside its bounds is refused (one line, exit 2, no folder), both programs.
if(TARGET usv-fw)
  usv_add_gtest(test_input_refusals LABEL cli test_input_refusals.cpp)
  target_link_libraries(test_input_refusals PRIVATE usv_test_support)
  target_compile_definitions(test_input_refusals PRIVATE USV_SIM_BINARY="${USV_TEST_LAUNCHER}$<TARGET_FILE:usv-sim>"
                                                         USV_FW_BINARY="${USV_TEST_LAUNCHER}$<TARGET_FILE:usv-fw>"
                                                         USV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sim_host/scenarios"
                                                         USV_SENSORS_DIR="${PROJECT_SOURCE_DIR}/sim_host/sensors"
                                                         USV_FIRMWARE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/firmware/config")
  add_dependencies(test_input_refusals usv-sim usv-fw)
endif()
