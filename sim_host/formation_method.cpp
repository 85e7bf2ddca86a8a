#include "formation_method.hpp"

#include "nmpc_method.hpp"
#include "pid_method.hpp"

namespace usv::sim {

std::array<const char*, 2> available_methods() { return {"nmpc", "pid"}; }

std::unique_ptr<FormationMethod> make_method(const std::string& name, const MethodOptions& options) {
  if (name == "nmpc") {
    NmpcOptions nmpc;
    nmpc.variant = options.nmpc_variant == 0 ? NmpcVariant::kOurs : NmpcVariant::kArticle;
    nmpc.use_observer = options.use_observer;
    nmpc.observer_gains =
        ctl::observer_gains_scaled(options.observer_gain_scale.value_or(
        ctl::default_observer_gain_scale(nmpc.variant, options.sensing.has_value())));
    nmpc.qp_dump = options.qp_dump;
    nmpc.link = options.link;
    nmpc.link_spec = options.link_spec;
    nmpc.link_seed = options.link_seed;
    nmpc.sensing = options.sensing;
    return std::make_unique<NmpcMethod>(nmpc);
  }
  if (name == "pid") {
    return std::make_unique<PidMethod>();
  }
  return nullptr;
}

}  // namespace usv::sim
