#pragma once
/// The fleet's radio link in memory, for lock-step simulation and tests: a datagram sent by one
/// endpoint goes to every other endpoint, each delivery impaired independently (LinkImpairment per
/// directed pair: delay, jitter, independent and Gilbert-Elliott loss, duplication, reordering,
/// corruption, blackouts) and receivable once the network clock reaches its arrival time. Random
/// numbers come from one splitmix64 generator, so a seed gives the same run on every platform.
/// All storage is inside the object (about 390 KiB: give it static storage or a long-lived heap
/// owner, not a thread stack); nothing allocates after construction, nothing blocks, every loop is
/// bounded by a capacity. Single-threaded (lock-step).
#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/clock.hpp"
#include "hal/fixed_queue.hpp"
#include "hal/fleet_link.hpp"
#include "hal/link_impairment.hpp"
#include "hal/sim_random.hpp"

namespace usv::hal {

/// Per endpoint: `sent` counts what it sent, the rest what happened to deliveries *to* it.
struct LinkNetworkCounters {
  std::uint64_t sent = 0;              ///< datagrams accepted by send()
  std::uint64_t delivered = 0;         ///< placed in the receive queue (copies included)
  std::uint64_t lost_independent = 0;  ///< lost to loss_probability
  std::uint64_t lost_burst = 0;        ///< lost to the Gilbert-Elliott chain
  std::uint64_t lost_blackout = 0;     ///< sent during a blackout window
  std::uint64_t duplicated = 0;        ///< extra copies placed in the receive queue
  std::uint64_t reordered = 0;         ///< swaps with the following datagram (not jitter's)
  std::uint64_t corrupted = 0;         ///< deliveries with one payload bit flipped
  std::uint64_t overflowed = 0;        ///< lost to a full receive queue, pending buffer or store
};

class MemoryLinkNetwork {
 public:
  static constexpr std::size_t kMaxEndpoints = 10;        ///< a leader and nine followers
  static constexpr std::size_t kQueueDatagrams = 256;     ///< receive queue, per endpoint
  static constexpr std::size_t kPendingDeliveries = 2048; ///< in flight (delayed), whole network
  static constexpr std::size_t kStoredDatagrams = 512;    ///< payloads in flight or queued, whole
                                                          ///< network (one per send, shared)

  /// endpoints is clamped to [1, kMaxEndpoints]; every pair starts ideal, every chain good.
  MemoryLinkNetwork(const Clock& clock, std::size_t endpoints, std::uint64_t seed);
  ~MemoryLinkNetwork() = default;
  MemoryLinkNetwork(const MemoryLinkNetwork&) = delete;  // endpoints point back at the network
  MemoryLinkNetwork& operator=(const MemoryLinkNetwork&) = delete;
  MemoryLinkNetwork(MemoryLinkNetwork&&) = delete;
  MemoryLinkNetwork& operator=(MemoryLinkNetwork&&) = delete;

  std::size_t endpoint_count() const { return endpoint_count_; }
  /// Out of range: a link that answers kDown to everything.
  FleetLink& endpoint(std::size_t index);

  /// Impairment of deliveries from `from` to `to`; false (nothing changed) when an index is out
  /// of range, from == to, or the settings are not link_impairment_valid. Resets that pair's
  /// Gilbert-Elliott chain to the good state.
  bool set_impairment(std::size_t from, std::size_t to, const LinkImpairment& impairment);
  /// The same impairment on every directed pair (false, nothing changed, when invalid).
  bool set_impairment_all(const LinkImpairment& impairment);
  /// Out of range or from == to: the ideal link.
  const LinkImpairment& impairment(std::size_t from, std::size_t to) const;
  /// True while the pair's Gilbert-Elliott chain is in the bad state.
  bool in_burst(std::size_t from, std::size_t to) const;
  /// Restarts the random sequence and puts every chain back in the good state.
  void set_seed(std::uint64_t seed);

  /// Out of range: all zeros.
  const LinkNetworkCounters& counters(std::size_t index) const;
  LinkNetworkCounters totals() const;
  std::size_t queued(std::size_t index) const;  ///< datagrams waiting in a receive queue
  std::size_t pending() const { return pending_count_; }  ///< deliveries not yet arrived
  std::size_t stored() const { return kStoredDatagrams - free_slots_.size(); }  ///< payloads held

  /// What the endpoints call. send: kTooLong above kMaxDatagramBytes, kError for null data with a
  /// length, kDown for an index out of range; otherwise kOk (losses are counted, not reported).
  LinkStatus send_from(std::size_t index, const std::uint8_t* data, std::size_t length);
  /// kEmpty when nothing has arrived by the network clock's now.
  LinkStatus receive_at(std::size_t index, ReceivedDatagram& out);

 private:
  class Endpoint final : public FleetLink {
   public:
    void bind(MemoryLinkNetwork* network, std::size_t index) {
      network_ = network;
      index_ = index;
    }
    LinkStatus send(const std::uint8_t* data, std::size_t length) override;
    LinkStatus receive(ReceivedDatagram& out) override;

   private:
    MemoryLinkNetwork* network_ = nullptr;  // nullptr: the out-of-range link
    std::size_t index_ = 0;
  };

  static constexpr std::uint16_t kNoSlot = 0xFFFF;

  /// One payload, shared by all deliveries of one send (copies and duplicates included).
  struct StoredDatagram {
    std::array<std::uint8_t, kMaxDatagramBytes> data{};
    std::uint16_t length = 0;
    std::uint16_t references = 0;
  };

  /// One delivery to one endpoint, in the pending heap, a receive queue or held for a reorder.
  struct Delivery {
    std::int64_t arrival_ns = 0;  // network clock; also the receive time stamp
    std::uint64_t order = 0;      // network-wide counter: equal arrival times keep send order
    std::uint16_t slot = kNoSlot;
    std::int16_t flipped_bit = -1;  // corruption: bit index into the payload, -1 intact
    std::uint8_t destination = 0;
    bool duplicate = false;
    bool reorder = false;
  };

  /// A pair's settings as given and in nanoseconds, and its chain state.
  struct Pair {
    LinkImpairment settings;
    std::int64_t delay_ns = 0;
    std::int64_t jitter_ns = 0;
    std::array<std::int64_t, kMaxBlackouts> blackout_start_ns{};
    std::array<std::int64_t, kMaxBlackouts> blackout_end_ns{};
    bool bad = false;
  };

  struct EndpointState {
    FixedQueue<Delivery, kQueueDatagrams> queue;
    Delivery held;  // a delivery waiting for the next one to be swapped with
    bool has_held = false;
    LinkNetworkCounters counters;
  };

  static void apply(const LinkImpairment& impairment, Pair& pair);
  /// Rolls one delivery's fate; false when it is lost (and counted).
  bool roll(std::size_t from, std::size_t to, std::size_t length, std::int64_t now_ns,
            Delivery& delivery);
  std::uint16_t take_slot(const std::uint8_t* data, std::size_t length);
  void release(std::uint16_t slot);
  void push_pending(const Delivery& delivery);
  void release_due(std::int64_t now_ns);
  void arrive(const Delivery& delivery);
  void enqueue(const Delivery& delivery);

  const Clock& clock_;
  std::size_t endpoint_count_;
  sim::SplitMix64 random_;
  std::uint64_t next_order_ = 0;
  std::array<Endpoint, kMaxEndpoints> endpoints_;
  Endpoint dead_endpoint_;
  std::array<EndpointState, kMaxEndpoints> states_;
  std::array<std::array<Pair, kMaxEndpoints>, kMaxEndpoints> pairs_;  // [from][to]
  std::array<StoredDatagram, kStoredDatagrams> store_;
  FixedQueue<std::uint16_t, kStoredDatagrams> free_slots_;
  // Binary min-heap on (arrival_ns, order).
  std::array<Delivery, kPendingDeliveries> pending_;
  std::size_t pending_count_ = 0;
  LinkImpairment ideal_;
  LinkNetworkCounters zero_counters_;
};

}  // namespace usv::hal
