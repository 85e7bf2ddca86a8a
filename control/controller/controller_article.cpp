// The article horizon's controllers (kArticleHorizon, kArticleHorizon), instantiated once (controller_instances.hpp).
#include "controller/follower_controller.hpp"
#include "controller/leader_controller.hpp"

namespace usv::ctl {

template class LeaderController<kArticleHorizon, kArticleHorizon>;
template class FollowerController<kArticleHorizon, kArticleHorizon>;

}  // namespace usv::ctl
