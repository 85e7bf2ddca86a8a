# Linux HAL: CLOCK_MONOTONIC clock, real-time start-up, the SocketCAN driver and the UDP fleet
# link (the only place with Linux headers).
add_library(usv_hal_linux STATIC monotonic_clock.cpp realtime.cpp socketcan_bus.cpp
            udp_fleet_link.cpp)
target_include_directories(usv_hal_linux PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_hal_linux PUBLIC usv_hal_core PRIVATE usv_warnings usv_embedded_flags)
# Built without RTTI: see hal/sim/CMakeLists.txt for why consumers drop UBSan's vptr check.
if(USV_SANITIZE)
  target_compile_options(usv_hal_linux INTERFACE -fno-sanitize=vptr)
endif()
