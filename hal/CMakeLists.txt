# Hardware abstraction layer (clock, CAN bus, real-time setup) and the CAN codec: issue 5.
foreach(part core can linux sim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
