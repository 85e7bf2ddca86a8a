#include "hal/memory_fleet_link.hpp"

#include <cmath>
#include <cstring>

namespace usv::hal {
namespace {

// Rolls only for a non-zero probability, so that a zero setting draws nothing and does not shift
// the random sequence of the others.
bool chance(sim::SplitMix64& random, double probability) {
  return probability > 0.0 && random.uniform01() < probability;
}

// Seconds to nanoseconds for the validated ranges (at most kMaxBlackoutTimeS = 1e9 s).
std::int64_t to_ns(double t_s) { return std::llround(t_s * 1e9); }

// Heap order: earlier arrival first, equal arrivals in send order.
template <class D>
bool before(const D& a, const D& b) {
  return a.arrival_ns < b.arrival_ns || (a.arrival_ns == b.arrival_ns && a.order < b.order);
}

}  // namespace

LinkStatus MemoryLinkNetwork::Endpoint::send(const std::uint8_t* data, std::size_t length) {
  return network_ == nullptr ? LinkStatus::kDown : network_->send_from(index_, data, length);
}

LinkStatus MemoryLinkNetwork::Endpoint::receive(ReceivedDatagram& out) {
  return network_ == nullptr ? LinkStatus::kDown : network_->receive_at(index_, out);
}

MemoryLinkNetwork::MemoryLinkNetwork(const Clock& clock, std::size_t endpoints, std::uint64_t seed)
    : clock_(clock),
      endpoint_count_(endpoints < 1               ? 1
                      : endpoints > kMaxEndpoints ? kMaxEndpoints
                                                  : endpoints),
      random_(seed) {
  for (std::size_t i = 0; i < kMaxEndpoints; ++i) endpoints_[i].bind(this, i);
  for (std::size_t i = 0; i < kStoredDatagrams; ++i) free_slots_.push(static_cast<std::uint16_t>(i));
}

FleetLink& MemoryLinkNetwork::endpoint(std::size_t index) {
  if (index < endpoint_count_) return endpoints_[index];
  return dead_endpoint_;
}

void MemoryLinkNetwork::apply(const LinkImpairment& impairment, Pair& pair) {
  pair.settings = impairment;
  pair.delay_ns = to_ns(impairment.delay_s);
  pair.jitter_ns = to_ns(impairment.jitter_s);
  for (std::size_t w = 0; w < kMaxBlackouts; ++w) {
    pair.blackout_start_ns[w] = to_ns(impairment.blackouts[w].start_s);
    pair.blackout_end_ns[w] = to_ns(impairment.blackouts[w].end_s);
  }
  pair.bad = false;
}

bool MemoryLinkNetwork::set_impairment(std::size_t from, std::size_t to,
                                       const LinkImpairment& impairment) {
  if (from >= endpoint_count_ || to >= endpoint_count_ || from == to) return false;
  if (!link_impairment_valid(impairment)) return false;
  apply(impairment, pairs_[from][to]);
  return true;
}

bool MemoryLinkNetwork::set_impairment_all(const LinkImpairment& impairment) {
  if (!link_impairment_valid(impairment)) return false;
  for (std::size_t from = 0; from < endpoint_count_; ++from) {
    for (std::size_t to = 0; to < endpoint_count_; ++to) {
      if (from != to) apply(impairment, pairs_[from][to]);
    }
  }
  return true;
}

const LinkImpairment& MemoryLinkNetwork::impairment(std::size_t from, std::size_t to) const {
  if (from >= endpoint_count_ || to >= endpoint_count_ || from == to) return ideal_;
  return pairs_[from][to].settings;
}

bool MemoryLinkNetwork::in_burst(std::size_t from, std::size_t to) const {
  return from < endpoint_count_ && to < endpoint_count_ && pairs_[from][to].bad;
}

void MemoryLinkNetwork::set_seed(std::uint64_t seed) {
  random_.seed(seed);
  for (auto& row : pairs_) {
    for (Pair& pair : row) pair.bad = false;
  }
}

const LinkNetworkCounters& MemoryLinkNetwork::counters(std::size_t index) const {
  return index < endpoint_count_ ? states_[index].counters : zero_counters_;
}

LinkNetworkCounters MemoryLinkNetwork::totals() const {
  LinkNetworkCounters sum;
  for (std::size_t i = 0; i < endpoint_count_; ++i) {
    const LinkNetworkCounters& c = states_[i].counters;
    sum.sent += c.sent;
    sum.delivered += c.delivered;
    sum.lost_independent += c.lost_independent;
    sum.lost_burst += c.lost_burst;
    sum.lost_blackout += c.lost_blackout;
    sum.duplicated += c.duplicated;
    sum.reordered += c.reordered;
    sum.corrupted += c.corrupted;
    sum.overflowed += c.overflowed;
  }
  return sum;
}

std::size_t MemoryLinkNetwork::queued(std::size_t index) const {
  return index < endpoint_count_ ? states_[index].queue.size() : 0;
}

LinkStatus MemoryLinkNetwork::send_from(std::size_t index, const std::uint8_t* data,
                                        std::size_t length) {
  if (index >= endpoint_count_) return LinkStatus::kDown;
  if (length > kMaxDatagramBytes) return LinkStatus::kTooLong;
  if (data == nullptr && length > 0) return LinkStatus::kError;
  const std::int64_t now_ns = clock_.now_ns();
  // Deliveries that fell due before this send arrive before it.
  release_due(now_ns);
  ++states_[index].counters.sent;
  // One stored payload for every delivery of this send; taken before the fates are rolled, and
  // the fates are rolled whether or not it could be taken, so that a full store does not shift
  // the random sequence.
  const std::uint16_t slot = take_slot(data, length);
  for (std::size_t to = 0; to < endpoint_count_; ++to) {
    if (to == index) continue;
    Delivery delivery;
    if (!roll(index, to, length, now_ns, delivery)) continue;
    if (slot == kNoSlot) {
      ++states_[to].counters.overflowed;
      continue;
    }
    delivery.slot = slot;
    ++store_[slot].references;
    if (delivery.arrival_ns > now_ns) {
      push_pending(delivery);
    } else {
      arrive(delivery);
    }
  }
  if (slot != kNoSlot && store_[slot].references == 0) free_slots_.push(slot);  // every copy lost
  return LinkStatus::kOk;
}

LinkStatus MemoryLinkNetwork::receive_at(std::size_t index, ReceivedDatagram& out) {
  if (index >= endpoint_count_) return LinkStatus::kDown;
  release_due(clock_.now_ns());
  Delivery delivery;
  if (!states_[index].queue.pop(delivery)) return LinkStatus::kEmpty;
  const StoredDatagram& payload = store_[delivery.slot];
  std::memcpy(out.data.data(), payload.data.data(), payload.length);
  out.length = payload.length;
  if (delivery.flipped_bit >= 0) {
    const auto bit = static_cast<std::size_t>(delivery.flipped_bit);
    out.data[bit / 8] = static_cast<std::uint8_t>(out.data[bit / 8] ^ (1U << (bit % 8)));
  }
  out.receive_time_ns = delivery.arrival_ns;
  release(delivery.slot);
  return LinkStatus::kOk;
}

bool MemoryLinkNetwork::roll(std::size_t from, std::size_t to, std::size_t length,
                             std::int64_t now_ns, Delivery& delivery) {
  Pair& pair = pairs_[from][to];
  const LinkImpairment& s = pair.settings;
  LinkNetworkCounters& to_counters = states_[to].counters;
  // The radio is off: nothing is drawn and the chain does not move.
  for (std::size_t w = 0; w < s.blackout_count; ++w) {
    if (now_ns >= pair.blackout_start_ns[w] && now_ns < pair.blackout_end_ns[w]) {
      ++to_counters.lost_blackout;
      return false;
    }
  }
  // Gilbert-Elliott: the state moves first, then the datagram meets the state's loss.
  const GilbertElliott& ge = s.burst;
  if (pair.bad) {
    if (chance(random_, ge.p_bad_to_good)) pair.bad = false;
  } else if (chance(random_, ge.p_good_to_bad)) {
    pair.bad = true;
  }
  if (chance(random_, pair.bad ? ge.loss_bad : ge.loss_good)) {
    ++to_counters.lost_burst;
    return false;
  }
  if (chance(random_, s.loss_probability)) {
    ++to_counters.lost_independent;
    return false;
  }
  delivery.destination = static_cast<std::uint8_t>(to);
  if (chance(random_, s.corrupt_probability) && length > 0) {
    delivery.flipped_bit =
        static_cast<std::int16_t>(random_.below(static_cast<std::uint32_t>(length * 8)));
    ++to_counters.corrupted;
  }
  delivery.duplicate = chance(random_, s.duplicate_probability);
  delivery.reorder = chance(random_, s.reorder_probability);
  std::int64_t delay_ns = pair.delay_ns;
  if (pair.jitter_ns > 0) {
    // Uniform in [-jitter, +jitter]; an arrival before the send is moved to the send time.
    const double offset = (2.0 * random_.uniform01() - 1.0) * static_cast<double>(pair.jitter_ns);
    delay_ns += std::llround(offset);
    if (delay_ns < 0) delay_ns = 0;
  }
  delivery.arrival_ns = now_ns + delay_ns;
  delivery.order = next_order_++;
  return true;
}

std::uint16_t MemoryLinkNetwork::take_slot(const std::uint8_t* data, std::size_t length) {
  std::uint16_t slot = kNoSlot;
  if (endpoint_count_ < 2 || !free_slots_.pop(slot)) return kNoSlot;
  StoredDatagram& payload = store_[slot];
  if (length > 0) std::memcpy(payload.data.data(), data, length);
  payload.length = static_cast<std::uint16_t>(length);
  payload.references = 0;
  return slot;
}

void MemoryLinkNetwork::release(std::uint16_t slot) {
  StoredDatagram& payload = store_[slot];
  if (payload.references == 0) return;  // never happens: every holder took a reference
  --payload.references;
  if (payload.references == 0) free_slots_.push(slot);
}

void MemoryLinkNetwork::push_pending(const Delivery& delivery) {
  if (pending_count_ == kPendingDeliveries) {
    ++states_[delivery.destination].counters.overflowed;
    release(delivery.slot);
    return;
  }
  // Sift up.
  std::size_t child = pending_count_++;
  while (child > 0) {
    const std::size_t parent = (child - 1) / 2;
    if (!before(delivery, pending_[parent])) break;
    pending_[child] = pending_[parent];
    child = parent;
  }
  pending_[child] = delivery;
}

void MemoryLinkNetwork::release_due(std::int64_t now_ns) {
  // At most every pending delivery once.
  while (pending_count_ > 0 && pending_[0].arrival_ns <= now_ns) {
    const Delivery due = pending_[0];
    const Delivery last = pending_[--pending_count_];
    // Sift the last element down from the root.
    std::size_t parent = 0;
    while (true) {
      std::size_t child = 2 * parent + 1;
      if (child >= pending_count_) break;
      if (child + 1 < pending_count_ && before(pending_[child + 1], pending_[child])) ++child;
      if (!before(pending_[child], last)) break;
      pending_[parent] = pending_[child];
      parent = child;
    }
    if (pending_count_ > 0) pending_[parent] = last;
    arrive(due);
  }
}

void MemoryLinkNetwork::arrive(const Delivery& delivery) {
  EndpointState& state = states_[delivery.destination];
  if (state.has_held) {
    // This is the "next datagram" the held one waits for: it goes first, and the held one is
    // stamped as arriving with it so that receive times stay in queue order.
    enqueue(delivery);
    state.held.arrival_ns = delivery.arrival_ns;
    state.has_held = false;
    enqueue(state.held);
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

void MemoryLinkNetwork::enqueue(const Delivery& delivery) {
  EndpointState& state = states_[delivery.destination];
  const int copies = delivery.duplicate ? 2 : 1;
  if (copies == 2) ++store_[delivery.slot].references;  // the copy holds its own reference
  for (int copy = 0; copy < copies; ++copy) {
    if (!state.queue.push(delivery)) {
      ++state.counters.overflowed;
      release(delivery.slot);
      continue;
    }
    ++state.counters.delivered;
    if (copy > 0) ++state.counters.duplicated;
  }
}

}  // namespace usv::hal
