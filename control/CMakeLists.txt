# The method: pure computation on fixed-size Eigen types. Links Eigen only, by design:
# no hal/, no OS headers (checked by the test `control_has_no_os_or_hal_includes`).
add_library(usv_control STATIC)
target_include_directories(usv_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(usv_control PUBLIC Eigen3::Eigen PRIVATE usv_warnings usv_embedded_flags)
# Fixed-size Eigen storage must never fall back to the heap.
target_compile_definitions(usv_control PUBLIC EIGEN_NO_AUTOMATIC_RESIZING)

add_subdirectory(common)
add_subdirectory(model)
add_subdirectory(formation)
add_subdirectory(pid)
foreach(optional_part qp mpc observer estimation controller)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${optional_part}/CMakeLists.txt)
    add_subdirectory(${optional_part})
  endif()
endforeach()
add_subdirectory(instances)
