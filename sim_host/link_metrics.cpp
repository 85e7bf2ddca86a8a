#include "link_metrics.hpp"

#include <cstdio>

namespace usv::sim {

std::string link_metrics_json(const std::array<const fleet::FleetLinkClient*, kMaxVessels>& clients, int vessels,
                              const std::array<std::string, kMaxVessels>& names,
                              const hal::MemoryLinkNetwork& network, const std::string& spec) {
  std::string out = ", \"link\": {\"spec\": \"" + spec + "\", \"vessels\": {";
  char buf[768];
  for (int i = 0; i < vessels; ++i) {
    const fleet::FleetLinkClient* c = clients[static_cast<std::size_t>(i)];
    const link::ReceiverCounters r = c != nullptr ? c->receiver_counters() : link::ReceiverCounters{};
    const fleet::FleetLinkCounters f = c != nullptr ? c->counters() : fleet::FleetLinkCounters{};
    std::snprintf(buf, sizeof buf,
                  "%s\"%s\": {\"sent\": %llu, \"received\": %llu, \"accepted\": %llu, \"bad_mac\": %llu, "
                  "\"replayed\": %llu, \"too_old\": %llu, \"from_the_future\": %llu, \"unknown_sender\": %llu, "
                  "\"own_id\": %llu, \"wrong_role\": %llu, \"malformed\": %llu, \"trajectories_taken\": %llu, "
                  "\"leader_discontinuities\": %llu}",
                  i == 0 ? "" : ", ", names[static_cast<std::size_t>(i)].c_str(),
                  static_cast<unsigned long long>(f.sent), static_cast<unsigned long long>(f.received),
                  static_cast<unsigned long long>(r.accepted), static_cast<unsigned long long>(r.bad_mac),
                  static_cast<unsigned long long>(r.replayed), static_cast<unsigned long long>(r.too_old),
                  static_cast<unsigned long long>(r.from_the_future), static_cast<unsigned long long>(r.unknown_sender),
                  static_cast<unsigned long long>(r.own_id), static_cast<unsigned long long>(r.wrong_role),
                  static_cast<unsigned long long>(r.malformed), static_cast<unsigned long long>(f.trajectories_taken),
                  static_cast<unsigned long long>(f.leader_discontinuities));
    out += buf;
  }
  const hal::LinkNetworkCounters t = network.totals();
  std::snprintf(buf, sizeof buf,
                "}, \"network\": {\"sent\": %llu, \"delivered\": %llu, \"lost_independent\": %llu, \"lost_burst\": %llu, "
                "\"lost_blackout\": %llu, \"duplicated\": %llu, \"reordered\": %llu, \"corrupted\": %llu, "
                "\"overflowed\": %llu}}",
                static_cast<unsigned long long>(t.sent), static_cast<unsigned long long>(t.delivered),
                static_cast<unsigned long long>(t.lost_independent), static_cast<unsigned long long>(t.lost_burst),
                static_cast<unsigned long long>(t.lost_blackout), static_cast<unsigned long long>(t.duplicated),
                static_cast<unsigned long long>(t.reordered), static_cast<unsigned long long>(t.corrupted),
                static_cast<unsigned long long>(t.overflowed));
  return out + buf;
}

}  // namespace usv::sim
