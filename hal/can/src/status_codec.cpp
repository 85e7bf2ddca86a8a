// Controller status (proprietary single): the 6 bytes after the header hold every field.
#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "field_io.hpp"

namespace usv::can {
namespace {

constexpr detail::FieldSpec kStepTimeS{1e-5, 16, false};

}  // namespace

CodecStatus encode(const ControllerStatus& msg, const Identifier& id, hal::CanFrame& out) {
  detail::SingleFrame f;
  detail::put_proprietary_header(f.data.data());
  detail::FieldWriter w(f.data.data());
  w.put_checked(16, 2, static_cast<std::uint8_t>(msg.mode));
  const auto reason = static_cast<std::uint8_t>(msg.reason);
  if (reason >= kFailsafeReasonCount) w.fail(CodecStatus::kOutOfRange);
  w.put_checked(18, 5, reason);
  w.put_raw(23, 1, msg.fallback ? 1u : 0u);
  w.put_raw(24, 8, msg.solver_status);
  w.put_raw(32, 8, msg.solver_iterations);
  w.put(40, kStepTimeS, msg.step_time_s);
  w.put_raw(56, 8, msg.overrun_count & 0xFFu);  // rolling counter: receivers count increments
  return detail::finish_single(w, f, id, kPgnControllerStatus, out);
}

CodecStatus decode(const std::uint8_t* payload, std::size_t length, ControllerStatus& out) {
  if (const auto s = detail::check_proprietary(payload, length, 8); s != CodecStatus::kOk) return s;
  const auto reason = static_cast<std::uint8_t>(detail::get_bits(payload, 18, 5));
  if (reason >= kFailsafeReasonCount) return CodecStatus::kOutOfRange;
  out.mode = static_cast<ControllerMode>(detail::get_bits(payload, 16, 2));
  out.reason = static_cast<FailsafeReason>(reason);
  out.fallback = detail::get_bits(payload, 23, 1) != 0;
  out.solver_status = payload[3];
  out.solver_iterations = payload[4];
  out.step_time_s = detail::get_field(payload, 40, kStepTimeS);
  out.overrun_count = payload[7];
  return CodecStatus::kOk;
}

}  // namespace usv::can
