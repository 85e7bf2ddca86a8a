#pragma once
/// The controller sizes the product runs, instantiated once each in control/ (controller_h*.cpp,
/// compiled in parallel) instead of in every file that names them.
#include "controller/controller_settings.hpp"
#include "controller/follower_controller.hpp"
#include "controller/leader_controller.hpp"

namespace usv::ctl {

extern template class LeaderController<kArticleHorizon, kArticleHorizon>;
extern template class FollowerController<kArticleHorizon, kArticleHorizon>;
extern template class LeaderController<kOursHorizon, kOursHorizon>;
extern template class FollowerController<kOursHorizon, kOursHorizon>;
extern template class LeaderController<kFineHorizon, kFineControlHorizon>;
extern template class FollowerController<kFineHorizon, kFineControlHorizon>;

}  // namespace usv::ctl
