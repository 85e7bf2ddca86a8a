# usv_link: the fleet link's datagrams (codec), their authentication (libsodium), the sender and
# the receiver; pure, no I/O, no heap after construction (docs/link.md).
add_library(usv_link STATIC src/datagram.cpp src/fleet_key.cpp src/link_sender.cpp src/link_receiver.cpp)
target_include_directories(usv_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_link PRIVATE usv::sodium usv_warnings usv_embedded_flags)

# usv_link_linux: loading the key file (open, fstat, read): the only Linux headers of the link.
add_library(usv_link_linux STATIC linux/key_file.cpp)
target_include_directories(usv_link_linux PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/linux/include)
target_link_libraries(usv_link_linux PUBLIC usv_link PRIVATE usv::sodium usv_warnings usv_embedded_flags)
