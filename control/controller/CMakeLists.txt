# One vessel's formation controller (leader or follower) and the leader's broadcast trajectory;
# shared by the simulator and the firmware so both compute the same thing. The three horizons'
# controllers are instantiated once each, in their own files (compiled in parallel).
target_sources(usv_control PRIVATE leader_broadcast.cpp vessel_controller.cpp hold_course.cpp controller_article.cpp
                                   controller_ours.cpp controller_fine.cpp)
