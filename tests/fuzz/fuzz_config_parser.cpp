// Fuzz target: the firmware configuration parser (firmware/src/firmware_config.*, on top of the
// key = value reader key_value_file.* and the keys both files share, shared_keys.*), docs/firmware.md.
//
// Input: the configuration text, any bytes. Checked: parse_firmware_config returns; on failure
// the error is one non-empty line that starts with the file name; on success the values obey the
// documented ranges of common/input_bounds.hpp (vessel 0..2, addresses 0..253 and distinct, period
// 0.01..1 s, timeouts (0, 60] s, origin latitude -89..89, q_diagonal in [1e-3, 1e6], the path's
// speed at most 10 m/s, every number finite, ...); on failure the error is printable ASCII. The
// same text is also read by KeyValueFile alone with every key allowed, and parse_numbers on the
// whole text.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "firmware_config.hpp"
#include "fuzz_support.hpp"
#include "key_value_file.hpp"

namespace {

void check_one_line_error(const std::string& error, const std::string& name) {
  FUZZ_CHECK(!error.empty(), "a failure sets an error");
  FUZZ_CHECK(error.find('\n') == std::string::npos, "the error is one line");
  FUZZ_CHECK(error.compare(0, name.size(), name) == 0, "the error starts with the file name");
  FUZZ_CHECK(std::all_of(error.begin(), error.end(), [](char ch) { return ch >= 0x20 && ch < 0x7F; }),
             "the error is printable ASCII (other bytes as \\xNN)");
}

bool finite(double v) { return std::isfinite(v); }
bool in(double v, double lo, double hi) { return v >= lo && v <= hi; }
bool in(double v, const usv::bounds::Range& r) { return usv::bounds::check(v, r) == usv::bounds::Check::kOk; }

void check_config(const usv::fw::FirmwareConfig& c) {
  FUZZ_CHECK(c.vessel >= 0 && c.vessel <= usv::fw::kMaxVessel, "vessel 0..2");
  FUZZ_CHECK(finite(c.offset_body_m.x()) && finite(c.offset_body_m.y()), "offset finite");
  if (c.is_leader()) FUZZ_CHECK(c.offset_body_m.isZero(), "the leader has no offset");
  for (int k = 0; k < c.control.q_diagonal.size(); ++k) {
    FUZZ_CHECK(in(c.control.q_diagonal[k], usv::bounds::kQWeight), "q_diagonal in [1e-3, 1e6]");
  }
  FUZZ_CHECK(in(c.control.period_s, 0.01, 1.0), "period_s 0.01..1");
  FUZZ_CHECK(in(c.control.td_speed_factor_radps, 1e-3, 100.0), "td_speed_factor_radps");
  FUZZ_CHECK(c.control.td_speed_factor_radps * c.control.period_s <= 1.0, "td alpha h <= 1");
  FUZZ_CHECK(in(c.control.td_trigger_m, 0.0, 100.0), "td_trigger_m");
  FUZZ_CHECK(in(c.offset_body_m.x(), usv::bounds::kOffsetM) && in(c.offset_body_m.y(), usv::bounds::kOffsetM),
             "offset within 1000 m");
  const auto& p = c.control.leader_path;
  FUZZ_CHECK(finite(p.origin_m.x()) && finite(p.origin_m.y()) && finite(p.velocity_mps.x()) &&
                 finite(p.velocity_mps.y()) && finite(p.radius_m) && finite(p.amplitude_m) && finite(p.omega_radps) &&
                 finite(p.phase_rad),
             "leader path finite");
  if (p.kind == usv::PathKind::kCircle) FUZZ_CHECK(p.radius_m > 0.0, "circle radius > 0");
  FUZZ_CHECK(p.origin_m.norm() <= 20000.0, "path origin or centre within 20 km");
  FUZZ_CHECK(usv::path_max_speed_mps(p) <= 10.0, "path speed at most 10 m/s");
  FUZZ_CHECK(std::abs(p.omega_radps) <= 5.0 && std::abs(p.phase_rad) <= usv::bounds::kTwoPi, "omega, phase");
  FUZZ_CHECK(c.can.controller <= 253 && c.can.sensors <= 253 && c.can.leader <= 253, "addresses 0..253");
  FUZZ_CHECK(c.can.controller != c.can.sensors, "controller and sensor addresses differ");
  if (!c.is_leader()) FUZZ_CHECK(c.can.leader != c.can.controller, "leader and controller addresses differ");
  for (double t : {c.timeouts.position_s, c.timeouts.attitude_s, c.timeouts.rate_of_turn_s, c.timeouts.speed_s,
                   c.timeouts.roll_rate_s, c.link.leader.degraded_after_s, c.failsafe_hold_s}) {
    FUZZ_CHECK(in(t, 0.0, 60.0), "timeouts and hold 0..60 s");
  }
  FUZZ_CHECK(c.link.leader.failsafe_after_s > c.link.leader.degraded_after_s &&
                 in(c.link.leader.failsafe_after_s, 0.0, 600.0),
             "link failsafe after the degraded age, at most 600 s");
  FUZZ_CHECK(c.link.leader_id >= 0 && c.link.leader_id < c.link.vessel_count, "leader id within the fleet");
  FUZZ_CHECK(in(c.origin_latitude_deg, -89.0, 89.0), "origin latitude -89..89");
  FUZZ_CHECK(in(c.origin_longitude_deg, -180.0, 180.0), "origin longitude -180..180");
  FUZZ_CHECK(in(c.allocation.max_thrust_n, 1e-3, 1e6), "max_thrust_n");
  FUZZ_CHECK(in(c.allocation.rudder_moment_nm_per_rad, 1e-3, 1e6), "rudder_moment_nm_per_rad");
  FUZZ_CHECK(in(c.allocation.max_rudder_rad, 1e-3, 1.5), "max_rudder_rad");
  FUZZ_CHECK(c.allocation.thruster_identifier <= 252 && c.allocation.rudder_instance <= 252, "identifiers 0..252");
  FUZZ_CHECK(c.realtime.fifo_priority >= 0 && c.realtime.fifo_priority <= 99, "fifo priority 0..99");
  FUZZ_CHECK(c.realtime.cpu >= -1 && c.realtime.cpu <= 1023, "cpu -1..1023");
  FUZZ_CHECK(c.max_frames_per_cycle >= 1 && c.max_frames_per_cycle <= 1024, "max_frames_per_cycle 1..1024");
  for (int k = 0; k < c.observer_gains.lambda1.size(); ++k) {
    FUZZ_CHECK(finite(c.observer_gains.lambda1[k]) && finite(c.observer_gains.lambda2[k]), "observer gains finite");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string name = "fuzz.conf";
  std::string error;
  const std::optional<usv::fw::FirmwareConfig> config = usv::fw::parse_firmware_config(text, name, error);
  if (config) {
    check_config(*config);
  } else {
    check_one_line_error(error, name);
  }

  // The reader alone, with every key of the text allowed: it fails only on a line without '='
  // (or with a repeated key), and then with one line.
  std::set<std::string> keys;
  std::string line;
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    line = text.substr(at, end - at);
    const std::size_t eq = line.substr(0, line.find('#')).find('=');
    if (eq != std::string::npos) {
      const std::string key = line.substr(0, eq);
      const auto b = key.find_first_not_of(" \t\r");
      if (b != std::string::npos) keys.insert(key.substr(b, key.find_last_not_of(" \t\r") - b + 1));
      else keys.insert("");
    }
    at = end + 1;
  }
  error.clear();
  std::optional<usv::cfg::KeyValueFile> file = usv::cfg::KeyValueFile::parse(text, name, keys, error);
  if (!file) {
    check_one_line_error(error, name);
  } else {
    // Every accessor on every key: they record errors, never crash.
    std::vector<double> numbers;
    double number = 0.0;
    long integer = 0;
    std::string word;
    for (const std::string& key : keys) {
      (void)file->numbers(key, 2, false, usv::bounds::Range{0.0, 1e9, true, false}, numbers);
      (void)file->number_in(key, false, usv::bounds::Range{-1e9, 1e9}, number);
      (void)file->integer_in(key, false, usv::bounds::IntRange{-1000, 1000}, integer);
      (void)file->choice(key, false, {"on", "off"}, word);
      if (file->failed()) check_one_line_error(file->error(), name);
    }
  }
  std::vector<double> numbers;
  if (usv::cfg::parse_numbers(text, numbers)) {
    FUZZ_CHECK(!numbers.empty(), "parse_numbers succeeds with at least one number");
    for (double v : numbers) FUZZ_CHECK(std::isfinite(v), "parse_numbers gives finite numbers");
  }
  return 0;
}
