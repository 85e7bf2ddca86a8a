#pragma once
// A CAN bus in memory, like vcan: a frame sent from one endpoint reaches every other endpoint's
// receive queue (and its own when receive_own is set, like CAN_RAW_RECV_OWN_MSGS), stamped with
// the network clock when it arrives. Fault rules drop, duplicate, corrupt, reorder or delay
// deliveries, deterministically for a given seed. All storage is inside the object (about
// 106 KiB: give it static storage or a long-lived owner, not a small thread stack); nothing
// allocates, nothing blocks, every loop is bounded by a capacity. Single-threaded (lock-step).
#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can_bus.hpp"
#include "hal/can_fault.hpp"
#include "hal/clock.hpp"
#include "hal/fixed_queue.hpp"
#include "hal/sim_random.hpp"

namespace usv::hal {

// Per endpoint: `sent` counts what it sent, the rest what happened to deliveries *to* it.
struct CanNetworkCounters {
  std::uint64_t sent = 0;            // frames accepted by send()
  std::uint64_t delivered = 0;       // frames placed in the receive queue (copies included)
  std::uint64_t dropped = 0;         // deliveries removed by a drop fault
  std::uint64_t duplicated = 0;      // extra copies placed in the receive queue
  std::uint64_t corrupted = 0;       // deliveries with one data bit flipped
  std::uint64_t reordered = 0;       // swaps with the following frame
  std::uint64_t delayed = 0;         // deliveries held for a delay fault
  std::uint64_t overflowed = 0;      // deliveries lost to a full receive queue or pending buffer
  std::uint64_t down_discarded = 0;  // deliveries not made because the endpoint was down
};

class MemoryCanNetwork {
 public:
  static constexpr std::size_t kMaxEndpoints = 10;  // a plant and nine vessels (lock-step, one bus)
  static constexpr std::size_t kQueueFrames = 1024;   // receive queue, per endpoint
  static constexpr std::size_t kPendingFrames = 256;  // delayed deliveries, whole network
  static constexpr std::size_t kMaxFaultRules = 8;

  // endpoint_count is clamped to [1, kMaxEndpoints]; unused endpoints would only fill up.
  explicit MemoryCanNetwork(const Clock& clock, std::size_t endpoint_count = kMaxEndpoints,
                            std::uint64_t seed = 1);
  ~MemoryCanNetwork() = default;
  MemoryCanNetwork(const MemoryCanNetwork&) = delete;  // endpoints point back at the network
  MemoryCanNetwork& operator=(const MemoryCanNetwork&) = delete;
  MemoryCanNetwork(MemoryCanNetwork&&) = delete;
  MemoryCanNetwork& operator=(MemoryCanNetwork&&) = delete;

  std::size_t endpoint_count() const { return endpoint_count_; }
  // Out of range: a bus that answers kDown to everything.
  CanBus& endpoint(std::size_t index);

  // False when the index is out of range.
  bool set_down(std::size_t index, bool down);
  bool is_down(std::size_t index) const;
  bool set_receive_own(std::size_t index, bool enabled);

  // Handle >= 0, or -1 when the rule is invalid (fault_rule_valid) or the table is full.
  int add_fault_rule(const FaultRule& rule);
  bool remove_fault_rule(int handle);
  void clear_fault_rules();
  // Restarts the fault random sequence.
  void set_seed(std::uint64_t seed) { random_.seed(seed); }

  // Out of range: all zeros.
  const CanNetworkCounters& counters(std::size_t index) const;
  CanNetworkCounters totals() const;
  std::size_t queued(std::size_t index) const;  // frames waiting in a receive queue
  std::size_t pending() const { return pending_count_; }  // delayed deliveries not yet due

  // What the endpoints call. send: kError for an invalid frame (id > 29 bits, length > 8).
  CanStatus send_from(std::size_t index, const CanFrame& frame);
  CanStatus receive_at(std::size_t index, ReceivedFrame& out);

 private:
  class Endpoint final : public CanBus {
   public:
    void bind(MemoryCanNetwork* network, std::size_t index) {
      network_ = network;
      index_ = index;
    }
    CanStatus send(const CanFrame& frame) override;
    CanStatus receive(ReceivedFrame& out) override;

   private:
    MemoryCanNetwork* network_ = nullptr;  // nullptr: the out-of-range bus
    std::size_t index_ = 0;
  };

  // The fate of one delivery, rolled at send time.
  struct Fate {
    bool drop = false;
    bool duplicate = false;
    bool corrupt = false;
    bool reorder = false;
    std::int64_t delay_ns = 0;
  };

  struct Delivery {
    ReceivedFrame received;  // receive_time_ns: when it arrives (send time + delay)
    std::uint8_t destination = 0;
    bool duplicate = false;
    bool reorder = false;
  };

  struct Slot {
    bool active = false;
    FaultRule rule;
  };

  struct EndpointState {
    FixedQueue<ReceivedFrame, kQueueFrames> queue;
    Delivery held;  // a frame waiting for the next one to be swapped with
    bool has_held = false;
    bool down = false;
    bool receive_own = false;
    CanNetworkCounters counters;
  };

  Fate roll_fate(const CanFrame& frame, std::size_t destination, std::int64_t now_ns);
  void corrupt(CanFrame& frame);
  void hold_for_delay(const Delivery& delivery);
  void release_due(std::int64_t now_ns);
  void arrive(const Delivery& delivery);
  void enqueue(const Delivery& delivery);

  const Clock& clock_;
  std::size_t endpoint_count_;
  sim::SplitMix64 random_;
  std::array<Endpoint, kMaxEndpoints> endpoints_;
  Endpoint dead_endpoint_;
  std::array<EndpointState, kMaxEndpoints> states_;
  std::array<Slot, kMaxFaultRules> rules_;
  // Sorted by arrival time; equal times keep send order (insertion is stable).
  std::array<Delivery, kPendingFrames> pending_;
  std::size_t pending_count_ = 0;
  CanNetworkCounters zero_counters_;
};

}  // namespace usv::hal
