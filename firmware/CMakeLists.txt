# The vessel application usv-fw (fixed-rate loop behind the HAL): issue 5.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/CMakeLists.txt)
  add_subdirectory(fleet)
  add_subdirectory(src)
  add_subdirectory(plant)
endif()
