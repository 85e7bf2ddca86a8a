# QP file I/O (text format reader/writer, QPSEQv1 reader) and the usv-qp command.
add_library(usv_qp_io STATIC qp_io.cpp)
target_include_directories(usv_qp_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(usv_qp_io PUBLIC usv_control PRIVATE usv_warnings)

add_executable(usv-qp usv_qp_main.cpp)
target_link_libraries(usv-qp PRIVATE usv_qp_io usv_control usv_warnings)
