#include "hal/can_bus.hpp"

namespace usv::hal {

const char* to_string(CanStatus status) {
  switch (status) {
    case CanStatus::kOk: return "ok";
    case CanStatus::kEmpty: return "empty";
    case CanStatus::kBusy: return "busy";
    case CanStatus::kDown: return "down";
    case CanStatus::kError: return "error";
  }
  return "unknown";
}

}  // namespace usv::hal
