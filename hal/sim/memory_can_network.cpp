#include "hal/memory_can_network.hpp"

namespace usv::hal {
namespace {

constexpr std::uint32_t kMaxCanId = 0x1FFFFFFFU;

// Rolls only for a non-zero probability, so that adding a zero field to a rule does not shift
// the random sequence of the others.
bool roll(sim::SplitMix64& random, double probability) {
  return probability > 0.0 && random.uniform01() < probability;
}

}  // namespace

CanStatus MemoryCanNetwork::Endpoint::send(const CanFrame& frame) {
  return network_ == nullptr ? CanStatus::kDown : network_->send_from(index_, frame);
}

CanStatus MemoryCanNetwork::Endpoint::receive(ReceivedFrame& out) {
  return network_ == nullptr ? CanStatus::kDown : network_->receive_at(index_, out);
}

MemoryCanNetwork::MemoryCanNetwork(const Clock& clock, std::size_t endpoint_count,
                                   std::uint64_t seed)
    : clock_(clock),
      endpoint_count_(endpoint_count < 1               ? 1
                      : endpoint_count > kMaxEndpoints ? kMaxEndpoints
                                                       : endpoint_count),
      random_(seed) {
  for (std::size_t i = 0; i < kMaxEndpoints; ++i) endpoints_[i].bind(this, i);
}

CanBus& MemoryCanNetwork::endpoint(std::size_t index) {
  if (index < endpoint_count_) return endpoints_[index];
  return dead_endpoint_;
}

bool MemoryCanNetwork::set_down(std::size_t index, bool down) {
  if (index >= endpoint_count_) return false;
  states_[index].down = down;
  return true;
}

bool MemoryCanNetwork::is_down(std::size_t index) const {
  return index >= endpoint_count_ || states_[index].down;
}

bool MemoryCanNetwork::set_receive_own(std::size_t index, bool enabled) {
  if (index >= endpoint_count_) return false;
  states_[index].receive_own = enabled;
  return true;
}

int MemoryCanNetwork::add_fault_rule(const FaultRule& rule) {
  if (!fault_rule_valid(rule)) return -1;
  for (std::size_t i = 0; i < kMaxFaultRules; ++i) {
    if (!rules_[i].active) {
      rules_[i].active = true;
      rules_[i].rule = rule;
      return static_cast<int>(i);
    }
  }
  return -1;
}

bool MemoryCanNetwork::remove_fault_rule(int handle) {
  if (handle < 0 || static_cast<std::size_t>(handle) >= kMaxFaultRules) return false;
  Slot& slot = rules_[static_cast<std::size_t>(handle)];
  const bool was_active = slot.active;
  slot.active = false;
  return was_active;
}

void MemoryCanNetwork::clear_fault_rules() {
  for (Slot& slot : rules_) slot.active = false;
}

const CanNetworkCounters& MemoryCanNetwork::counters(std::size_t index) const {
  return index < endpoint_count_ ? states_[index].counters : zero_counters_;
}

CanNetworkCounters MemoryCanNetwork::totals() const {
  CanNetworkCounters sum;
  for (std::size_t i = 0; i < endpoint_count_; ++i) {
    const CanNetworkCounters& c = states_[i].counters;
    sum.sent += c.sent;
    sum.delivered += c.delivered;
    sum.dropped += c.dropped;
    sum.duplicated += c.duplicated;
    sum.corrupted += c.corrupted;
    sum.reordered += c.reordered;
    sum.delayed += c.delayed;
    sum.overflowed += c.overflowed;
    sum.down_discarded += c.down_discarded;
  }
  return sum;
}

std::size_t MemoryCanNetwork::queued(std::size_t index) const {
  return index < endpoint_count_ ? states_[index].queue.size() : 0;
}

CanStatus MemoryCanNetwork::send_from(std::size_t index, const CanFrame& frame) {
  if (index >= endpoint_count_) return CanStatus::kError;
  if (states_[index].down) return CanStatus::kDown;
  if (frame.id > kMaxCanId || frame.length > kCanMaxDataBytes) return CanStatus::kError;
  const std::int64_t now_ns = clock_.now_ns();
  // Frames that fell due before this one arrive before it.
  release_due(now_ns);
  ++states_[index].counters.sent;
  for (std::size_t destination = 0; destination < endpoint_count_; ++destination) {
    EndpointState& state = states_[destination];
    if (destination == index && !state.receive_own) continue;
    if (state.down) {
      ++state.counters.down_discarded;
      continue;
    }
    const Fate fate = roll_fate(frame, destination, now_ns);
    if (fate.drop) {
      ++state.counters.dropped;
      continue;
    }
    Delivery delivery;
    delivery.received.frame = frame;
    delivery.received.receive_time_ns = now_ns + fate.delay_ns;
    delivery.destination = static_cast<std::uint8_t>(destination);
    delivery.duplicate = fate.duplicate;
    delivery.reorder = fate.reorder;
    if (fate.corrupt && frame.length > 0) {
      corrupt(delivery.received.frame);
      ++state.counters.corrupted;
    }
    if (fate.delay_ns > 0) {
      hold_for_delay(delivery);
    } else {
      arrive(delivery);
    }
  }
  return CanStatus::kOk;
}

CanStatus MemoryCanNetwork::receive_at(std::size_t index, ReceivedFrame& out) {
  if (index >= endpoint_count_) return CanStatus::kError;
  if (states_[index].down) return CanStatus::kDown;
  release_due(clock_.now_ns());
  return states_[index].queue.pop(out) ? CanStatus::kOk : CanStatus::kEmpty;
}

MemoryCanNetwork::Fate MemoryCanNetwork::roll_fate(const CanFrame& frame, std::size_t destination,
                                                   std::int64_t now_ns) {
  Fate fate;
  for (const Slot& slot : rules_) {
    if (!slot.active || !fault_filter_matches(slot.rule.filter, frame, destination, now_ns)) {
      continue;
    }
    const FaultSettings& s = slot.rule.settings;
    if (roll(random_, s.drop_probability)) {
      fate.drop = true;
      return fate;  // nothing else matters for a lost frame
    }
    fate.duplicate = roll(random_, s.duplicate_probability) || fate.duplicate;
    fate.corrupt = roll(random_, s.corrupt_probability) || fate.corrupt;
    fate.reorder = roll(random_, s.reorder_probability) || fate.reorder;
    if (s.delay_ns > fate.delay_ns) fate.delay_ns = s.delay_ns;
  }
  return fate;
}

void MemoryCanNetwork::corrupt(CanFrame& frame) {
  const std::uint32_t byte = random_.below(frame.length);
  const std::uint32_t bit = random_.below(8);
  frame.data[byte] = static_cast<std::uint8_t>(frame.data[byte] ^ (1U << bit));
}

void MemoryCanNetwork::hold_for_delay(const Delivery& delivery) {
  EndpointState& state = states_[delivery.destination];
  if (pending_count_ == kPendingFrames) {
    ++state.counters.overflowed;
    return;
  }
  ++state.counters.delayed;
  // Insertion from the back: equal delays keep send order, and the scan is short because
  // later sends usually fall due later.
  std::size_t position = pending_count_;
  while (position > 0 &&
         pending_[position - 1].received.receive_time_ns > delivery.received.receive_time_ns) {
    pending_[position] = pending_[position - 1];
    --position;
  }
  pending_[position] = delivery;
  ++pending_count_;
}

void MemoryCanNetwork::release_due(std::int64_t now_ns) {
  std::size_t due = 0;
  while (due < pending_count_ && pending_[due].received.receive_time_ns <= now_ns) {
    arrive(pending_[due]);
    ++due;
  }
  if (due == 0) return;
  for (std::size_t i = due; i < pending_count_; ++i) pending_[i - due] = pending_[i];
  pending_count_ -= due;
}

void MemoryCanNetwork::arrive(const Delivery& delivery) {
  EndpointState& state = states_[delivery.destination];
  if (state.down) {
    ++state.counters.down_discarded;
    return;
  }
  if (state.has_held) {
    // This is the "next frame" the held one waits for: it goes first, and the held one is
    // stamped as arriving with it so that receive times stay in queue order.
    enqueue(delivery);
    state.held.received.receive_time_ns = delivery.received.receive_time_ns;
    enqueue(state.held);
    state.has_held = false;
    ++state.counters.reordered;
    return;
  }
  if (delivery.reorder) {
    state.held = delivery;
    state.has_held = true;
    return;
  }
  enqueue(delivery);
}

void MemoryCanNetwork::enqueue(const Delivery& delivery) {
  EndpointState& state = states_[delivery.destination];
  const int copies = delivery.duplicate ? 2 : 1;
  for (int copy = 0; copy < copies; ++copy) {
    if (!state.queue.push(delivery.received)) {
      ++state.counters.overflowed;
      continue;
    }
    ++state.counters.delivered;
    if (copy > 0) ++state.counters.duplicated;
  }
}

}  // namespace usv::hal
