// The fine horizon's controllers (kFineHorizon, kFineControlHorizon), instantiated once (controller_instances.hpp).
#include "controller/follower_controller.hpp"
#include "controller/leader_controller.hpp"

namespace usv::ctl {

template class LeaderController<kFineHorizon, kFineControlHorizon>;
template class FollowerController<kFineHorizon, kFineControlHorizon>;

}  // namespace usv::ctl
