#include "hal/fleet_link.hpp"

namespace usv::hal {

const char* to_string(LinkStatus status) {
  switch (status) {
    case LinkStatus::kOk: return "ok";
    case LinkStatus::kEmpty: return "empty";
    case LinkStatus::kBusy: return "busy";
    case LinkStatus::kDown: return "down";
    case LinkStatus::kTooLong: return "too_long";
    case LinkStatus::kError: return "error";
  }
  return "unknown";
}

}  // namespace usv::hal
