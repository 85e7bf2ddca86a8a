#include "formation_method.hpp"

#include "pid_method.hpp"

namespace usv::sim {

std::array<const char*, 1> available_methods() { return {"pid"}; }

std::unique_ptr<FormationMethod> make_method(const std::string& name) {
  if (name == "pid") {
    return std::make_unique<PidMethod>();
  }
  return nullptr;
}

}  // namespace usv::sim
