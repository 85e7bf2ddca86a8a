# One vessel's formation controller (leader or follower) and the leader's broadcast trajectory;
# shared by the simulator and the firmware so both compute the same thing.
target_sources(usv_control PRIVATE leader_broadcast.cpp)
