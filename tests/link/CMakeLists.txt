# Fleet link (hal/link, docs/link.md): the datagram codec, the replay window, the receiver and the
# sender, 100 000 datagrams from an adversary, no heap; and the key file (Linux part).
usv_add_gtest(test_link test_datagram_codec.cpp test_replay_window.cpp test_link_receiver.cpp
              test_link_adversary.cpp test_link_alloc.cpp)
target_link_libraries(test_link PRIVATE usv_link usv_alloc_counter)

usv_add_gtest(test_link_linux test_key_file.cpp)
target_link_libraries(test_link_linux PRIVATE usv_link_linux)
