#include "hal/can_fault.hpp"

#include "hal/sim_pgn.hpp"

namespace usv::hal {
namespace {

// Written so that NaN fails too.
bool is_probability(double p) { return p >= 0.0 && p <= 1.0; }

}  // namespace

bool fault_rule_valid(const FaultRule& rule) {
  const FaultSettings& s = rule.settings;
  return is_probability(s.drop_probability) && is_probability(s.duplicate_probability) &&
         is_probability(s.corrupt_probability) && is_probability(s.reorder_probability) &&
         s.delay_ns >= 0 && rule.filter.start_ns < rule.filter.end_ns;
}

bool fault_filter_matches(const FaultFilter& filter, const CanFrame& frame,
                          std::size_t destination, std::int64_t send_time_ns) {
  if ((frame.id & filter.id_mask) != filter.id_value) return false;
  if (filter.pgn != kAnyPgn && sim::pgn_of(frame.id) != filter.pgn) return false;
  if (send_time_ns < filter.start_ns || send_time_ns >= filter.end_ns) return false;
  if (destination >= 32 || ((filter.destination_mask >> destination) & 1U) == 0) return false;
  return filter.predicate == nullptr || filter.predicate(frame, filter.predicate_context);
}

}  // namespace usv::hal
