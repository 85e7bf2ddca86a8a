# The host simulator: plant integration, scenarios, disturbances, metrics, result files, usv-sim.
add_library(usv_sim STATIC
  scenario.cpp disturbance.cpp metrics.cpp separation_metrics.cpp simulation.cpp formation_method.cpp pid_method.cpp nmpc_method.cpp

  article_reference.cpp result_files.cpp plotting.cpp pid_tuning.cpp sweep.cpp scenario_file.cpp cli.cpp
  cli_common.cpp cli_lockstep.cpp firmware_configs.cpp lockstep_faults.cpp lockstep_method.cpp lockstep_soak.cpp
  hil_runner.cpp status_records.cpp link_metrics.cpp link_attacker.cpp link_sweep.cpp
  hil_cli.cpp sensing.cpp sample_publisher.cpp)
target_include_directories(usv_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(usv_sim PUBLIC usv_control usv_firmware usv_fleet usv_plant usv_can usv_hal_sim Threads::Threads PRIVATE usv_hal_linux usv_qp_io usv_warnings)
target_compile_definitions(usv_sim PRIVATE USV_SOURCE_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_results.py")

add_executable(usv-sim usv_sim_main.cpp)
target_link_libraries(usv-sim PRIVATE usv_sim usv_warnings)
# With the tests built, usv-sim counts heap allocations (tests/support/alloc_counter) so that
# `usv-sim lockstep` can report the loops' allocations after start-up.
target_link_libraries(usv-sim PRIVATE $<TARGET_NAME_IF_EXISTS:usv_alloc_counter>)
target_compile_definitions(usv-sim PRIVATE $<$<TARGET_EXISTS:usv_alloc_counter>:USV_COUNT_ALLOCATIONS>)

# The plot script beside the binaries: build/<preset>/share/usv-formation/plot_results.py.
configure_file(plot_results.py ${CMAKE_BINARY_DIR}/share/usv-formation/plot_results.py COPYONLY)

foreach(part qp_tool)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
