# In-memory HAL for lock-step simulation and tests: simulated clock, CAN network with faults,
# the fleet link with impairments and its --link spec parser.
add_library(usv_hal_sim STATIC simulated_clock.cpp can_fault.cpp memory_can_network.cpp
            link_impairment.cpp memory_fleet_link.cpp link_spec.cpp)
target_include_directories(usv_hal_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_hal_sim PUBLIC usv_hal_core PRIVATE usv_warnings usv_embedded_flags)
# The library is built without RTTI, so its vtables carry no type_info; UBSan's vptr check in a
# consumer compiled with RTTI would then fail to link or report false errors. Turn that one
# check off for whoever uses the library.
if(USV_SANITIZE)
  target_compile_options(usv_hal_sim INTERFACE -fno-sanitize=vptr)
endif()
