# Hardware abstraction layer (clock, CAN bus, real-time setup), the CAN codec (issue 5) and the
# fleet link's datagrams (issue 18).
foreach(part core can linux sim link)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
