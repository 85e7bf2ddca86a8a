#include "lockstep_faults.hpp"

#include <cmath>
#include <sstream>
#include <vector>

#include "common/input_bounds.hpp"
#include "key_value_file.hpp"

namespace usv::sim {

namespace {

struct KindInfo {
  const char* name;
  FaultKind kind;
  bool has_percent;
  bool has_vessel;
};

constexpr KindInfo kKinds[] = {
    {"drop", FaultKind::kDrop, true, false},
    {"corrupt", FaultKind::kCorrupt, true, false},
    {"duplicate-fast", FaultKind::kDuplicateFast, true, false},
    {"gnss-outage", FaultKind::kGnssOutage, false, true},
    {"attitude-outage", FaultKind::kAttitudeOutage, false, true},
    {"leader-outage", FaultKind::kLeaderOutage, false, false},
    {"unknown-source", FaultKind::kUnknownSource, false, false},
    {"nan", FaultKind::kNan, false, true},
    {"link-forge", FaultKind::kLinkForge, false, false},
    {"link-replay", FaultKind::kLinkReplay, false, false},
    {"link-blackout", FaultKind::kLinkBlackout, false, false},
};

}  // namespace

const char* to_string(FaultKind kind) {
  for (const KindInfo& k : kKinds) {
    if (k.kind == kind) return k.name;
  }
  return "unknown";
}

std::optional<LockstepFault> parse_fault(const std::string& spec, std::string& error) {
  const std::string shown = cfg::quoted(spec);
  std::vector<std::string> parts;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ':')) parts.push_back(item);
  const KindInfo* info = nullptr;
  for (const KindInfo& k : kKinds) {
    if (!parts.empty() && parts[0] == k.name) info = &k;
  }
  if (info == nullptr) {
    error = "--fault " + shown + ": unknown kind (expected drop, corrupt, duplicate-fast, gnss-outage, "
            "attitude-outage, leader-outage, unknown-source, nan, link-forge, link-replay or link-blackout)";
    return std::nullopt;
  }
  LockstepFault f;
  f.kind = info->kind;
  std::size_t next = 1;
  std::vector<double> v;
  for (std::size_t i = 1; i < parts.size(); ++i) {
    double x = 0.0;
    if (!cfg::parse_number(parts[i], x)) {
      error = "--fault " + shown + ": " + cfg::quoted(parts[i]) + " is not a number";
      return std::nullopt;
    }
    v.push_back(x);
  }
  const std::size_t n = v.size();
  const std::string form = info->has_percent ? std::string(info->name) + ":PERCENT[:START:DURATION]"
                                             : std::string(info->name) + ":START:DURATION" +
                                                   (info->has_vessel ? "[:VESSEL]" : "");
  const bool ok_count = info->has_percent ? (n == 1 || n == 3) : (n == 2 || (info->has_vessel && n == 3));
  if (!ok_count) {
    error = "--fault " + shown + ": expected " + form;
    return std::nullopt;
  }
  next = 0;
  if (info->has_percent) {
    f.percent = v[next++];
    if (!(f.percent > 0.0 && f.percent <= 100.0)) {
      error = "--fault " + shown + ": PERCENT must be in (0, 100]";
      return std::nullopt;
    }
  }
  if (next < n) {
    f.start_s = v[next++];
    f.duration_s = v[next++];
    // No run is longer than bounds::kDurationS: a fault starting or lasting longer is a typo.
    const bounds::Range start{0.0, bounds::kDurationS.max};
    if (bounds::check(f.start_s, start) != bounds::Check::kOk ||
        bounds::check(f.duration_s, bounds::kDurationS) != bounds::Check::kOk) {
      error = "--fault " + shown + ": START must be in " + cfg::range_text(start) + " and DURATION in " +
              cfg::range_text(bounds::kDurationS);
      return std::nullopt;
    }
  }
  if (next < n) {
    const double vessel = v[next++];
    if (vessel != std::floor(vessel) || vessel < 0.0 || vessel > 2.0) {
      error = "--fault " + shown + ": VESSEL must be 0, 1 or 2";
      return std::nullopt;
    }
    f.vessel = static_cast<int>(vessel);
  }
  return f;
}

}  // namespace usv::sim
