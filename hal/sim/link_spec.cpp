#include "hal/link_spec.hpp"

#include "hal/text.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string_view>

namespace usv::hal {
namespace {

constexpr std::size_t kMaxShownBytes = 40;
constexpr std::size_t kMaxItems = 64;  // bounds the loop; more items than keys is an error anyway

std::string printable(std::string_view text) { return hal::printable(text, kMaxShownBytes); }

std::string number_text(double x) {
  std::array<char, 32> buf{};
  (void)std::snprintf(buf.data(), buf.size(), "%.6g", x);
  return buf.data();
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

struct Key {
  const char* name;
  double lo, hi;
  const char* unit;  // appended to the range in messages ("" for probabilities)
};

constexpr std::size_t kKeyCount = 8;
constexpr std::array<Key, kKeyCount> kKeys = {{
    {"delay", 0.0, kMaxLinkDelayS, " s"},
    {"jitter", 0.0, kMaxLinkDelayS, " s"},
    {"loss", 0.0, 1.0, ""},
    {"burst", 1.0, kMaxBurstLength, " datagrams"},
    {"dup", 0.0, 1.0, ""},
    {"reorder", 0.0, 1.0, ""},
    {"corrupt", 0.0, 1.0, ""},
    {"blackout", 0.0, kMaxBlackoutTimeS, " s"},
}};
constexpr std::size_t kBlackoutKey = kKeyCount - 1;

std::string item_text(std::string_view key, std::string_view value) {
  return printable(std::string(key) + "=" + std::string(value));
}

bool fail(std::string& error, const std::string& what) {
  error = "link spec: " + what;
  return false;
}

// A number of `key` within its range, or false with the error.
bool value_of(const Key& key, std::string_view value, double& out, std::string& error) {
  if (!parse_number(value, out)) return fail(error, item_text(key.name, value) + " is not a number");
  if (!(out >= key.lo && out <= key.hi)) {
    return fail(error, item_text(key.name, value) + " is out of range [" + number_text(key.lo) +
                           ", " + number_text(key.hi) + "]" + key.unit);
  }
  return true;
}

bool blackout_of(std::string_view value, BlackoutWindow& out, std::string& error) {
  const Key& key = kKeys[kBlackoutKey];
  const std::size_t colon = value.find(':');
  if (colon == std::string_view::npos) {
    return fail(error, item_text(key.name, value) + " is not START:END (seconds)");
  }
  const std::string_view start = trim(value.substr(0, colon));
  const std::string_view end = trim(value.substr(colon + 1));
  if (!parse_number(start, out.start_s) || !parse_number(end, out.end_s)) {
    return fail(error, item_text(key.name, value) + " is not START:END (seconds)");
  }
  if (!(out.start_s >= 0.0 && out.end_s <= kMaxBlackoutTimeS)) {
    return fail(error, item_text(key.name, value) + " is out of range [0, " +
                           number_text(kMaxBlackoutTimeS) + "] s");
  }
  if (!(out.start_s < out.end_s)) {
    return fail(error, item_text(key.name, value) + ": END must be after START");
  }
  return true;
}

}  // namespace

std::optional<LinkImpairment> parse_link_spec(const std::string& spec, std::string& error) {
  const std::string_view whole = trim(spec);
  if (whole.empty()) {
    fail(error, "empty (give 'ideal' or key=value,... with keys delay, jitter, loss, burst, dup, "
                "reorder, corrupt, blackout)");
    return std::nullopt;
  }
  if (whole == "ideal") return LinkImpairment{};

  LinkImpairment result;
  std::array<bool, kKeyCount> seen{};
  std::array<double, kKeyCount> values{};
  std::string_view rest = whole;
  for (std::size_t n = 0; n <= kMaxItems; ++n) {
    if (n == kMaxItems) {
      fail(error, "more than " + std::to_string(kMaxItems) + " items");
      return std::nullopt;
    }
    const std::size_t comma = rest.find(',');
    const std::string_view item = trim(rest.substr(0, comma));
    const std::size_t equals = item.find('=');
    const std::string_view name = trim(item.substr(0, equals));
    const std::string_view value = equals == std::string_view::npos ? "" : trim(item.substr(equals + 1));
    std::size_t k = 0;
    while (k < kKeyCount && name != kKeys[k].name) ++k;
    if (item.empty()) {
      fail(error, "empty item in '" + printable(whole) + "'");
      return std::nullopt;
    }
    if (item == "ideal") {
      fail(error, "'ideal' is the whole spec, not an item beside others");
      return std::nullopt;
    }
    if (k == kKeyCount) {
      fail(error, "unknown key '" + printable(name) + "' (keys: delay, jitter, loss, burst, dup, "
                  "reorder, corrupt, blackout; or 'ideal' alone)");
      return std::nullopt;
    }
    if (equals == std::string_view::npos || value.empty()) {
      fail(error, "'" + std::string(kKeys[k].name) + "' needs a value (" + kKeys[k].name + "=...)");
      return std::nullopt;
    }
    if (k == kBlackoutKey) {
      if (result.blackout_count == kMaxBlackouts) {
        fail(error, item_text(name, value) + ": more than " + std::to_string(kMaxBlackouts) +
                        " blackout windows");
        return std::nullopt;
      }
      if (!blackout_of(value, result.blackouts[result.blackout_count], error)) return std::nullopt;
      ++result.blackout_count;
    } else {
      if (seen[k]) {
        fail(error, "'" + std::string(kKeys[k].name) + "' given twice");
        return std::nullopt;
      }
      if (!value_of(kKeys[k], value, values[k], error)) return std::nullopt;
    }
    seen[k] = true;
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }

  enum : std::size_t { kDelay, kJitter, kLoss, kBurst, kDup, kReorder, kCorrupt };
  result.delay_s = values[kDelay];
  result.jitter_s = values[kJitter];
  result.duplicate_probability = values[kDup];
  result.reorder_probability = values[kReorder];
  result.corrupt_probability = values[kCorrupt];
  if (!seen[kBurst]) {
    result.loss_probability = values[kLoss];
    return result;
  }
  const double loss = values[kLoss];
  const double burst = values[kBurst];
  if (!seen[kLoss]) {
    fail(error, "burst=" + number_text(burst) + " without loss: give the mean loss too (e.g. loss=0.1,burst=" +
                    number_text(burst) + ")");
    return std::nullopt;
  }
  const std::optional<GilbertElliott> chain = gilbert_elliott_from(loss, burst);
  if (!chain) {
    fail(error, "loss=" + number_text(loss) + " with burst=" + number_text(burst) +
                    " is not possible: bursts of mean length " + number_text(burst) + " lose at most burst/(1+burst) = " +
                    number_text(burst / (1.0 + burst)));
    return std::nullopt;
  }
  result.burst = *chain;
  return result;
}

}  // namespace usv::hal
