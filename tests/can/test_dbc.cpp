// hal/can/usv.dbc against the codec: a minimal DBC reader (BO_, SG_, VAL_; Intel byte order only)
// decodes frames the codec encodes, so the DBC's ids, factors, offsets, bit layout and the
// not-available value tables are checked by the codec itself (issue 16).
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "can/codec.hpp"
#include "can/identifier.hpp"
#include "can/pgn.hpp"

namespace usv::can::dbc_test {
namespace {

struct DbcSignal {
  std::string name;
  unsigned start = 0, length = 0;
  bool intel = true, is_signed = false;
  double factor = 1.0, offset = 0.0, min = 0.0, max = 0.0;
};

struct DbcMessage {
  std::uint32_t id = 0;  // as written: decimal, bit 31 = extended
  std::string name;
  unsigned dlc = 0;
  std::vector<DbcSignal> signals;
};

using ValueTable = std::map<std::int64_t, std::string>;

struct Dbc {
  std::vector<DbcMessage> messages;
  std::map<std::pair<std::uint32_t, std::string>, ValueTable> values;
  std::vector<std::string> errors;  // lines the reader could not take

  const DbcMessage* message(const std::string& name) const {
    for (const DbcMessage& m : messages) {
      if (m.name == name) return &m;
    }
    return nullptr;
  }
};

// Whitespace-separated tokens; a "quoted string" is one token (without the quotes).
std::vector<std::string> tokens_of(const std::string& line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    if (line[i] == ' ' || line[i] == '\t' || line[i] == '\r') {
      ++i;
    } else if (line[i] == '"') {
      const std::size_t end = line.find('"', i + 1);
      out.push_back(line.substr(i + 1, end == std::string::npos ? std::string::npos : end - i - 1));
      i = end == std::string::npos ? line.size() : end + 1;
    } else {
      std::size_t end = i;
      while (end < line.size() && line[end] != ' ' && line[end] != '\t' && line[end] != '"') ++end;
      out.push_back(line.substr(i, end - i));
      i = end;
    }
  }
  return out;
}

bool to_number(const std::string& text, double& out) {
  std::istringstream in(text);
  in >> out;
  return !in.fail() && in.peek() == std::char_traits<char>::eof();
}

Dbc read_dbc(const std::string& path) {
  Dbc dbc;
  std::ifstream in(path);
  if (!in) {
    dbc.errors.push_back("cannot read " + path);
    return dbc;
  }
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("BO_ ", 0) == 0) {
      // BO_ <id> <name>: <dlc> <sender>
      const std::vector<std::string> t = tokens_of(line);
      double id = 0, dlc = 0;
      if (t.size() < 4 || t[2].empty() || t[2].back() != ':' || !to_number(t[1], id) || !to_number(t[3], dlc)) {
        dbc.errors.push_back(line);
        continue;
      }
      DbcMessage m;
      m.id = static_cast<std::uint32_t>(id);
      m.name = t[2].substr(0, t[2].size() - 1);
      m.dlc = static_cast<unsigned>(dlc);
      dbc.messages.push_back(m);
    } else if (line.rfind(" SG_ ", 0) == 0) {
      // SG_ <name> : <start>|<length>@<1 intel|0 motorola><+|-> (<factor>,<offset>) [<min>|<max>] "unit" rx
      std::string spaced = line;
      for (char& c : spaced) {
        if (c == '|' || c == '@' || c == '(' || c == ')' || c == ',' || c == '[' || c == ']' || c == ':') c = ' ';
      }
      const std::vector<std::string> t = tokens_of(spaced);
      DbcSignal s;
      double start = 0, length = 0;
      if (dbc.messages.empty() || t.size() < 10 || t[4].size() != 2 || !to_number(t[2], start) ||
          !to_number(t[3], length) || !to_number(t[5], s.factor) || !to_number(t[6], s.offset) ||
          !to_number(t[7], s.min) || !to_number(t[8], s.max)) {
        dbc.errors.push_back(line);
        continue;
      }
      s.name = t[1];
      s.start = static_cast<unsigned>(start);
      s.length = static_cast<unsigned>(length);
      s.intel = t[4][0] == '1';
      s.is_signed = t[4][1] == '-';
      dbc.messages.back().signals.push_back(s);
    } else if (line.rfind("VAL_ ", 0) == 0) {
      // VAL_ <id> <signal> (<raw> "<text>")* ;   one VAL_ per signal
      const std::vector<std::string> t = tokens_of(line);
      double id = 0;
      if (t.size() < 4 || t.back() != ";" || (t.size() - 4) % 2 != 0 || !to_number(t[1], id)) {
        dbc.errors.push_back(line);
        continue;
      }
      const auto key = std::make_pair(static_cast<std::uint32_t>(id), t[2]);
      if (dbc.values.contains(key)) dbc.errors.push_back("second VAL_ for " + t[2] + ": " + line);
      ValueTable& table = dbc.values[key];
      for (std::size_t i = 3; i + 1 < t.size(); i += 2) {
        double raw = 0;
        if (!to_number(t[i], raw)) dbc.errors.push_back(line);
        table[static_cast<std::int64_t>(raw)] = t[i + 1];
      }
    }
  }
  return dbc;
}

// Bits [start, start + length) of an Intel (little-endian) signal, sign-extended when signed.
std::int64_t raw_of(const DbcSignal& s, const hal::CanFrame& f) {
  std::uint64_t raw = 0;
  for (unsigned i = 0; i < s.length; ++i) {
    const unsigned bit = s.start + i;
    if (((f.data[bit / 8] >> (bit % 8)) & 1u) != 0) raw |= std::uint64_t{1} << i;
  }
  if (s.is_signed && ((raw >> (s.length - 1)) & 1u) != 0) raw |= ~std::uint64_t{0} << s.length;
  return static_cast<std::int64_t>(raw);
}

void set_raw(const DbcSignal& s, std::int64_t value, hal::CanFrame& f) {
  const auto raw = static_cast<std::uint64_t>(value);
  for (unsigned i = 0; i < s.length; ++i) {
    const unsigned bit = s.start + i;
    const auto mask = static_cast<std::uint8_t>(1u << (bit % 8));
    f.data[bit / 8] = static_cast<std::uint8_t>(((raw >> i) & 1u) != 0 ? f.data[bit / 8] | mask : f.data[bit / 8] & ~mask);
  }
}

// The not-available raw value under docs/can.md's rule: all ones, or the most positive value.
std::int64_t top_raw(const DbcSignal& s) {
  return s.is_signed ? (std::int64_t{1} << (s.length - 1)) - 1 : (std::int64_t{1} << s.length) - 1;
}
std::int64_t bottom_raw(const DbcSignal& s) { return s.is_signed ? -(std::int64_t{1} << (s.length - 1)) : 0; }

// Every DBC signal of a message, as the codec's struct holds it (lookups as their raw numbers).
using Fields = std::map<std::string, std::optional<double>>;
std::optional<double> num(double v) { return v; }

Fields fields_of(const PositionRapid& m) { return {{"Latitude", m.latitude_deg}, {"Longitude", m.longitude_deg}}; }
Fields fields_of(const Attitude& m) {
  return {{"SID", num(m.sid)}, {"Yaw", m.yaw_rad}, {"Pitch", m.pitch_rad}, {"Roll", m.roll_rad}};
}
Fields fields_of(const RateOfTurn& m) { return {{"SID", num(m.sid)}, {"Rate", m.rate_radps}}; }
Fields fields_of(const RudderOrder& m) {
  return {{"Instance", num(m.instance)},
          {"DirectionOrder", num(m.direction_order)},
          {"AngleOrder", m.angle_order_rad},
          {"Position", m.position_rad}};
}
Fields fields_of(const ThrusterControl& m) {
  return {{"SID", num(m.sid)},
          {"Identifier", num(m.identifier)},
          {"DirectionControl", num(m.direction)},
          {"PowerEnabled", num(m.power_enable ? 1 : 0)},
          {"RetractControl", num(m.retract ? 2 : 0)},
          {"SpeedControl", m.speed_percent},
          {"ControlEvents", num(m.events)},
          {"CommandTimeout", m.command_timeout_s},
          {"AzimuthControl", m.azimuth_rad}};
}
Fields fields_of(const SystemTime& m) {
  std::optional<double> date;
  if (m.date_days) date = *m.date_days;
  return {{"SID", num(m.sid)}, {"Source", num(m.source)}, {"Date", date}, {"Time", m.time_s}};
}
Fields fields_of(const VesselHeading& m) {
  return {{"SID", num(m.sid)},
          {"Heading", m.heading_rad},
          {"Deviation", m.deviation_rad},
          {"Variation", m.variation_rad},
          {"Reference", num(m.reference)}};
}
Fields fields_of(const CogSogRapid& m) {
  return {{"SID", num(m.sid)}, {"COGReference", num(m.cog_reference)}, {"COG", m.cog_rad}, {"SOG", m.sog_mps}};
}
Fields fields_of(const Speed& m) {
  return {{"SID", num(m.sid)},
          {"SpeedWaterReferenced", m.water_mps},
          {"SpeedGroundReferenced", m.ground_mps},
          {"SpeedWaterReferencedType", num(m.water_reference_type)}};
}
Fields fields_of(const RollRate& m) {
  return {{"ProprietaryHeader", num(kProprietaryHeader)}, {"SID", num(m.sid)}, {"RollRate", m.roll_rate_radps}};
}
Fields fields_of(const ForceCommand& m) {
  return {{"ProprietaryHeader", num(kProprietaryHeader)},
          {"Sequence", num(m.sequence % 64)},
          {"TauU", m.tau_u_n},
          {"TauP", m.tau_p_nm},
          {"TauR", m.tau_r_nm}};
}
Fields fields_of(const ControllerStatus& m) {
  return {{"ProprietaryHeader", num(kProprietaryHeader)},
          {"Mode", num(static_cast<int>(m.mode))},
          {"FailsafeReason", num(static_cast<int>(m.reason))},
          {"Fallback", num(m.fallback ? 1 : 0)},
          {"SolverStatus", num(m.solver_status)},
          {"SolverIterations", num(m.solver_iterations)},
          {"StepTime", m.step_time_s},
          {"OverrunCount", num(m.overrun_count % 256)}};
}

// One DBC message and the codec's view of it: a sample with a distinct value in every field, the
// same message with every optional field not available (SIDs 255), and the codec's decoder.
struct Case {
  std::string name;
  std::uint32_t pgn = 0;
  hal::CanFrame sample, not_available;
  Fields sample_fields;
  std::function<std::optional<Fields>(const hal::CanFrame&)> decoded;
};

template <typename Msg>
Case make_case(const char* name, std::uint32_t pgn, const Msg& sample, const Msg& not_available) {
  Case c;
  c.name = name;
  c.pgn = pgn;
  EXPECT_EQ(encode(sample, Identifier{}, c.sample), CodecStatus::kOk) << name;
  EXPECT_EQ(encode(not_available, Identifier{}, c.not_available), CodecStatus::kOk) << name;
  c.sample_fields = fields_of(sample);
  c.decoded = [](const hal::CanFrame& f) -> std::optional<Fields> {
    Msg m;
    if (decode(f.data.data(), f.length, m) != CodecStatus::kOk) return std::nullopt;
    return fields_of(m);
  };
  return c;
}

std::vector<Case> cases() {
  ThrusterControl thr;
  thr.sid = 7;
  thr.identifier = 2;
  thr.direction = 3;
  thr.power_enable = true;
  thr.retract = true;
  thr.speed_percent = 64.0;
  thr.events = 0xA5;
  thr.command_timeout_s = 0.5;
  thr.azimuth_rad = 1.5;
  ControllerStatus st;
  st.mode = ControllerMode::kFailsafe;
  st.reason = FailsafeReason::kLeaderStale;
  st.fallback = true;
  st.solver_status = 2;
  st.solver_iterations = 14;
  st.step_time_s = 0.0021;
  st.overrun_count = 44;
  return {make_case("PositionRapid", kPgnPositionRapid, PositionRapid{59.8123456, -10.6123456}, PositionRapid{}),
          make_case("Attitude", kPgnAttitude, Attitude{7, 0.5, -0.01, 0.1}, Attitude{}),
          make_case("RateOfTurn", kPgnRateOfTurn, RateOfTurn{9, -0.05}, RateOfTurn{}),
          make_case("Rudder", kPgnRudder, RudderOrder{3, 5, 0.3, -0.2}, RudderOrder{}),
          make_case("ThrusterControlStatus", kPgnThrusterControl, thr, ThrusterControl{}),
          make_case("SystemTime", kPgnSystemTime, SystemTime{5, kTimeSourceGlonass, 19783, 45296.789}, SystemTime{}),
          make_case("VesselHeading", kPgnVesselHeading, VesselHeading{4, 5.5, -0.05, 0.12, kHeadingReferenceMagnetic},
                    VesselHeading{}),
          make_case("CogSogRapid", kPgnCogSogRapid, CogSogRapid{6, kHeadingReferenceMagnetic, 2.25, 3.75}, CogSogRapid{}),
          make_case("Speed", kPgnSpeedWater, Speed{8, 2.5, 2.75, kWaterReferenceDoppler}, Speed{}),
          make_case("UsvRollRate", kPgnRollRate, RollRate{3, -0.3}, RollRate{}),
          make_case("UsvForceCommand", kPgnForceCommand, ForceCommand{17, 25.0, -1.5, 3.25}, ForceCommand{}),
          make_case("UsvControllerStatus", kPgnControllerStatus, st, ControllerStatus{})};
}

const Dbc& usv_dbc() {
  static const Dbc dbc = read_dbc(USV_DBC_PATH);
  return dbc;
}

TEST(UsvDbc, ReadsAndNamesTheCodecsSingleFrameMessages) {
  const Dbc& dbc = usv_dbc();
  EXPECT_TRUE(dbc.errors.empty()) << dbc.errors.front();
  ASSERT_EQ(dbc.messages.size(), 12u);
  std::set<std::uint32_t> pgns;
  for (const Case& c : cases()) {
    const DbcMessage* m = dbc.message(c.name);
    ASSERT_NE(m, nullptr) << c.name;
    EXPECT_NE(m->id & 0x80000000u, 0u) << c.name << ": extended id (bit 31)";
    const Identifier id = unpack_identifier(m->id & 0x1FFFFFFFu);
    EXPECT_EQ(id.pgn, c.pgn) << c.name;
    EXPECT_EQ(id.priority, default_priority(c.pgn)) << c.name;
    EXPECT_EQ(id.source, 0xFE) << c.name;
    EXPECT_EQ(m->dlc, 8u) << c.name;
    pgns.insert(id.pgn);
    for (const DbcSignal& s : m->signals) EXPECT_TRUE(s.intel) << c.name << "." << s.name;
  }
  EXPECT_EQ(pgns.size(), 12u);
  for (const auto& [key, table] : dbc.values) {
    bool found = false;
    for (const DbcMessage& m : dbc.messages) {
      for (const DbcSignal& s : m.signals) found = found || (m.id == key.first && s.name == key.second);
    }
    EXPECT_TRUE(found) << "VAL_ for a signal that is not in the DBC: " << key.first << " " << key.second;
  }
}

// Decoding our encoder's frames with the DBC's factor, offset and bit layout gives the values we
// encoded, for every signal of every message (and every field has a signal).
TEST(UsvDbc, FactorsOffsetsAndBitLayoutAgreeWithTheCodec) {
  const Dbc& dbc = usv_dbc();
  for (const Case& c : cases()) {
    const DbcMessage* m = dbc.message(c.name);
    ASSERT_NE(m, nullptr) << c.name;
    std::set<std::string> seen;
    for (const DbcSignal& s : m->signals) {
      seen.insert(s.name);
      const auto want = c.sample_fields.find(s.name);
      ASSERT_NE(want, c.sample_fields.end()) << c.name << "." << s.name << " has no codec field";
      ASSERT_TRUE(want->second.has_value()) << c.name << "." << s.name;
      const std::int64_t raw = raw_of(s, c.sample);
      if (s.length >= 8) {
        EXPECT_LT(raw, top_raw(s) - 2) << c.name << "." << s.name << ": the sample is a value";
      }
      const double physical = static_cast<double>(raw) * s.factor + s.offset;
      EXPECT_NEAR(physical, *want->second, 0.5 * s.factor + 1e-9) << c.name << "." << s.name;
    }
    EXPECT_EQ(seen.size(), c.sample_fields.size()) << c.name << ": a codec field without a DBC signal";
  }
}

TEST(UsvDbc, CommandTimeoutIsFiveMillisecondsPerBit) {
  const DbcMessage* m = usv_dbc().message("ThrusterControlStatus");
  ASSERT_NE(m, nullptr);
  const DbcSignal* timeout = nullptr;
  for (const DbcSignal& s : m->signals) {
    if (s.name == "CommandTimeout") timeout = &s;
  }
  ASSERT_NE(timeout, nullptr);
  EXPECT_DOUBLE_EQ(timeout->factor, kThrusterTimeoutResolutionS);
  EXPECT_DOUBLE_EQ(timeout->factor, 0.005);
  EXPECT_DOUBLE_EQ(timeout->offset, 0.0);
  EXPECT_DOUBLE_EQ(timeout->min, 0.0);
  EXPECT_DOUBLE_EQ(timeout->max, kThrusterTimeoutMaxS);
  EXPECT_EQ(timeout->start, 40u);
  EXPECT_EQ(timeout->length, 8u);
  // Issue 16's frame: 0.500 s in canboat, and now in the DBC.
  hal::CanFrame issue;
  issue.id = 0x09F40610;
  issue.length = 8;
  issue.data = {0x07, 0x00, 0x11, 0x40, 0x00, 0x64, 0x98, 0x3A};
  EXPECT_NEAR(static_cast<double>(raw_of(*timeout, issue)) * timeout->factor, 0.5, 1e-12);
}

// docs/can.md: a field reserves its three top raw values. Every signal the codec encodes as not
// available lists them in its VAL_ (merged with any other entries), no other signal does, the
// codec decodes error and reserved as not available too (the SIDs pass through), and the DBC's
// physical range stays inside the usable raw range [min, max - 3].
TEST(UsvDbc, NotAvailableValuesAreListedForEverySignalThatHasThem) {
  const Dbc& dbc = usv_dbc();
  int reserving = 0;
  for (const Case& c : cases()) {
    const DbcMessage* m = dbc.message(c.name);
    ASSERT_NE(m, nullptr) << c.name;
    for (const DbcSignal& s : m->signals) {
      const std::string what = c.name + "." + s.name;
      const auto it = dbc.values.find({m->id, s.name});
      const ValueTable empty;
      const ValueTable& table = it == dbc.values.end() ? empty : it->second;
      const std::int64_t top = top_raw(s);
      if (raw_of(s, c.not_available) != top) {
        for (const auto& [raw, text] : table) {
          EXPECT_TRUE(text != "NotAvailable" && text != "Error" && text != "Reserved") << what << " " << raw;
        }
        continue;
      }
      ++reserving;
      ASSERT_TRUE(table.contains(top) && table.contains(top - 1) && table.contains(top - 2)) << what;
      EXPECT_EQ(table.at(top), "NotAvailable") << what;
      EXPECT_EQ(table.at(top - 1), "Error") << what;
      EXPECT_EQ(table.at(top - 2), "Reserved") << what;
      for (std::int64_t raw : {top - 1, top - 2}) {
        hal::CanFrame f = c.sample;
        set_raw(s, raw, f);
        const std::optional<Fields> back = c.decoded(f);
        ASSERT_TRUE(back.has_value()) << what;
        if (s.name == "SID") {
          ASSERT_TRUE(back->at(s.name).has_value()) << what;
          EXPECT_EQ(*back->at(s.name), static_cast<double>(raw)) << what;  // passed through as is
        } else {
          EXPECT_FALSE(back->at(s.name).has_value()) << what << " raw " << raw;
        }
      }
      EXPECT_LE(s.max, static_cast<double>(top - 3) * s.factor + s.offset + 1e-9) << what;
      EXPECT_GE(s.min, static_cast<double>(bottom_raw(s)) * s.factor + s.offset - 1e-9) << what;
    }
  }
  EXPECT_EQ(reserving, 33);  // the DBC's VAL_ NotAvailable lines, one per such signal
  // The lookups keep their own names in the same VAL_ line.
  const DbcMessage* thr = dbc.message("ThrusterControlStatus");
  ASSERT_NE(thr, nullptr);
  EXPECT_EQ(dbc.values.at({thr->id, "DirectionControl"}).at(1), "Ready");
  EXPECT_EQ(dbc.values.at({thr->id, "CommandTimeout"}).size(), 3u);
}

}  // namespace
}  // namespace usv::can::dbc_test
