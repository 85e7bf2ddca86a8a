// The ours horizon's controllers (kOursHorizon, kOursHorizon), instantiated once (controller_instances.hpp).
#include "controller/follower_controller.hpp"
#include "controller/leader_controller.hpp"

namespace usv::ctl {

template class LeaderController<kOursHorizon, kOursHorizon>;
template class FollowerController<kOursHorizon, kOursHorizon>;

}  // namespace usv::ctl
