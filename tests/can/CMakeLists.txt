usv_add_gtest(test_can
  test_identifier.cpp
  test_sensor_codec.cpp
  test_command_codec.cpp
  test_status_codec.cpp
  test_trajectory_codec.cpp
  test_time_codec.cpp
  test_gnss_codec.cpp
  test_canboat_layouts.cpp
  test_fast_packet.cpp
  test_reassembler.cpp
  test_geodetic.cpp
  test_can_alloc.cpp
  test_codec_errors.cpp
  test_dbc.cpp)
target_link_libraries(test_can PRIVATE usv_can usv_alloc_counter)
target_compile_definitions(test_can PRIVATE USV_DBC_PATH="${PROJECT_SOURCE_DIR}/hal/can/usv.dbc"
  # canboat's PGN database, installed (not committed) by tests/hil/install_decoder.sh; the test
  # that reads it skips when it is missing.
  USV_CANBOAT_JSON="${PROJECT_SOURCE_DIR}/tests/hil/node_modules/@canboat/ts-pgns/canboat.json")
