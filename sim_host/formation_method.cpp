#include "formation_method.hpp"

#include "nmpc_method.hpp"
#include "pid_method.hpp"

namespace usv::sim {

std::array<const char*, 2> available_methods() { return {"nmpc", "pid"}; }

std::unique_ptr<FormationMethod> make_method(const std::string& name) {
  if (name == "nmpc") {
    return std::make_unique<NmpcMethod>();
  }
  if (name == "pid") {
    return std::make_unique<PidMethod>();
  }
  return nullptr;
}

}  // namespace usv::sim
