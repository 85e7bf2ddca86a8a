#include "lockstep_faults.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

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
};

bool number(const std::string& text, double& out) {
  errno = 0;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return !text.empty() && end != nullptr && *end == '\0' && errno != ERANGE && std::isfinite(out);
}

}  // namespace

const char* to_string(FaultKind kind) {
  for (const KindInfo& k : kKinds) {
    if (k.kind == kind) return k.name;
  }
  return "unknown";
}

std::optional<LockstepFault> parse_fault(const std::string& spec, std::string& error) {
  std::vector<std::string> parts;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ':')) parts.push_back(item);
  const KindInfo* info = nullptr;
  for (const KindInfo& k : kKinds) {
    if (!parts.empty() && parts[0] == k.name) info = &k;
  }
  if (info == nullptr) {
    error = "--fault '" + spec + "': unknown kind (expected drop, corrupt, duplicate-fast, gnss-outage, "
            "attitude-outage, leader-outage, unknown-source or nan)";
    return std::nullopt;
  }
  LockstepFault f;
  f.kind = info->kind;
  std::size_t next = 1;
  std::vector<double> v;
  for (std::size_t i = 1; i < parts.size(); ++i) {
    double x = 0.0;
    if (!number(parts[i], x)) {
      error = "--fault '" + spec + "': '" + parts[i] + "' is not a number";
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
    error = "--fault '" + spec + "': expected " + form;
    return std::nullopt;
  }
  next = 0;
  if (info->has_percent) {
    f.percent = v[next++];
    if (!(f.percent > 0.0 && f.percent <= 100.0)) {
      error = "--fault '" + spec + "': PERCENT must be in (0, 100]";
      return std::nullopt;
    }
  }
  if (next < n) {
    f.start_s = v[next++];
    f.duration_s = v[next++];
    if (f.start_s < 0.0 || !(f.duration_s > 0.0)) {
      error = "--fault '" + spec + "': START must be >= 0 and DURATION > 0";
      return std::nullopt;
    }
  }
  if (next < n) {
    const double vessel = v[next++];
    if (vessel != std::floor(vessel) || vessel < 0.0 || vessel > 2.0) {
      error = "--fault '" + spec + "': VESSEL must be 0, 1 or 2";
      return std::nullopt;
    }
    f.vessel = static_cast<int>(vessel);
  }
  return f;
}

}  // namespace usv::sim
