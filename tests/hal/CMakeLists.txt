# HAL tests: in-memory implementations (hal/sim: CAN network, fleet link, --link spec), the loop timer, and the Linux clock and
# real-time start-up (hal/linux). See docs/hal.md.
usv_add_gtest(test_hal_sim test_fixed_queue.cpp test_simulated_clock.cpp test_loop_timer.cpp
              test_memory_can_network.cpp test_can_faults.cpp test_can_status.cpp
              test_memory_fleet_link.cpp test_link_spec.cpp)
target_link_libraries(test_hal_sim PRIVATE usv_hal_sim)

# Its own executable: the counting operator new / malloc hooks replace the global ones.
usv_add_gtest(test_hal_sim_alloc test_memory_can_network_alloc.cpp test_memory_fleet_link_alloc.cpp)
target_link_libraries(test_hal_sim_alloc PRIVATE usv_hal_sim usv_alloc_counter)

usv_add_gtest(test_hal_linux test_monotonic_clock.cpp)
target_link_libraries(test_hal_linux PRIVATE usv_hal_linux)

# Its own executable: it may change the process's scheduling, affinity and memory locking.
usv_add_gtest(test_hal_realtime test_realtime.cpp)
target_link_libraries(test_hal_realtime PRIVATE usv_hal_linux)

# The UDP fleet link on 127.0.0.1 only; its own executable for the counting allocator.
usv_add_gtest(test_hal_udp test_udp_fleet_link.cpp)
target_link_libraries(test_hal_udp PRIVATE usv_hal_linux usv_alloc_counter)
