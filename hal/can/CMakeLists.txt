# usv_can: the pure NMEA 2000 codec (identifiers, messages, fast-packet, local frame); no I/O.
add_library(usv_can STATIC
  src/codec_status.cpp
  src/identifier.cpp
  src/sensor_codec.cpp
  src/command_codec.cpp
  src/status_codec.cpp
  src/trajectory_codec.cpp
  src/time_codec.cpp
  src/gnss_codec.cpp
  src/fast_packet.cpp
  src/reassembler.cpp
  src/geodetic.cpp)
target_include_directories(usv_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_can PUBLIC usv_hal_core PRIVATE usv_warnings usv_embedded_flags)
