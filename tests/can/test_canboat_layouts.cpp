// 127250, 129026, 128259 and 129029 against canboat's PGN database: the layouts pinned here
// (canboatjs 3.20.0, @canboat/ts-pgns canboat.json 6.2.0) are where our encoders put every field,
// the codec's domains end at the pinned RangeMin / RangeMax (the last whole step inside is sent,
// the next one is kOutOfRange), and, when tests/hil/install_decoder.sh has installed canboat.json,
// the pinned layouts, priorities, transports and lookups are canboat's own.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "can/codec.hpp"
#include "can/identifier.hpp"
#include "can/pgn.hpp"
#include "mini_json.hpp"

namespace usv::can::canboat_test {
namespace {

using usv::test::json::Value;
constexpr double kNoRange = std::numeric_limits<double>::quiet_NaN();  // reserved fields

struct PinnedField {
  const char* id;
  unsigned bit_offset, bit_length;
  double resolution;
  bool is_signed;
  double range_min, range_max;
  const char* lookup;  // canboat's LookupEnumeration, "" for none; "RESERVED" for reserved bits
};

// Encodes a message whose one field is set to a value (the others as default-constructed).
using EncodeWith = std::function<CodecStatus(double)>;

struct Layout {
  std::uint32_t pgn;
  const char* type;  // "Single" or "Fast"
  double length;     // canboat's Length (single) or MinLength (fast)
  std::vector<PinnedField> fields;
  std::vector<std::uint8_t> sample;          // a payload our encoder made
  std::vector<std::uint64_t> sample_raw;     // the raw value of every pinned field in it
  std::vector<std::pair<const char*, EncodeWith>> numeric;  // fields whose domain the codec checks
};

std::uint64_t bits_of(const std::vector<std::uint8_t>& data, unsigned offset, unsigned length) {
  std::uint64_t raw = 0;
  for (unsigned i = 0; i < length; ++i) {
    const unsigned bit = offset + i;
    if (((data[bit / 8] >> (bit % 8)) & 1u) != 0) raw |= std::uint64_t{1} << i;
  }
  return raw;
}

std::uint64_t bits(std::int64_t raw, unsigned length) {
  return length == 64 ? static_cast<std::uint64_t>(raw) : static_cast<std::uint64_t>(raw) & ((std::uint64_t{1} << length) - 1);
}

template <class Msg>
std::vector<std::uint8_t> single_payload(const Msg& m) {
  hal::CanFrame f;
  EXPECT_EQ(encode(m, Identifier{}, f), CodecStatus::kOk);
  return {f.data.begin(), f.data.begin() + f.length};
}

template <class Msg>
CodecStatus status_of(const Msg& m) {
  hal::CanFrame f;
  return encode(m, Identifier{}, f);
}
CodecStatus status_of(const GnssPositionData& m) {
  std::array<std::uint8_t, kFastPacketMaxBytes> payload{};
  std::size_t length = 0;
  return encode_payload(m, payload.data(), length);
}

template <class Msg>
EncodeWith with(void (*set)(Msg&, double)) {
  return [set](double v) {
    Msg m;
    set(m, v);
    return status_of(m);
  };
}

Layout vessel_heading() {
  Layout l{kPgnVesselHeading, "Single", 8, {}, {}, {}, {}};
  l.fields = {{"sid", 0, 8, 1, false, 0, 252, ""},
              {"heading", 8, 16, 0.0001, false, 0, 6.2831852, ""},
              {"deviation", 24, 16, 0.0001, true, -3.1415926, 3.1415926, ""},
              {"variation", 40, 16, 0.0001, true, -3.1415926, 3.1415926, ""},
              {"reference", 56, 2, 1, false, 0, 2, "DIRECTION_REFERENCE"},
              {"reserved", 58, 6, 1, false, kNoRange, kNoRange, "RESERVED"}};
  l.sample = single_payload(VesselHeading{9, 4.25, -0.0123, 0.2345, kHeadingReferenceMagnetic});
  l.sample_raw = {9, 42500, bits(-123, 16), 2345, 1, 0x3F};
  l.numeric = {{"heading", with<VesselHeading>([](VesselHeading& m, double v) { m.heading_rad = v; })},
               {"deviation", with<VesselHeading>([](VesselHeading& m, double v) { m.deviation_rad = v; })},
               {"variation", with<VesselHeading>([](VesselHeading& m, double v) { m.variation_rad = v; })}};
  return l;
}

Layout cog_sog_rapid() {
  Layout l{kPgnCogSogRapid, "Single", 8, {}, {}, {}, {}};
  l.fields = {{"sid", 0, 8, 1, false, 0, 252, ""},
              {"cogReference", 8, 2, 1, false, 0, 2, "DIRECTION_REFERENCE"},
              {"reserved", 10, 6, 1, false, kNoRange, kNoRange, "RESERVED"},
              {"cog", 16, 16, 0.0001, false, 0, 6.2831852, ""},
              {"sog", 32, 16, 0.01, false, 0, 655.32, ""},
              {"reserved6", 48, 16, 1, false, kNoRange, kNoRange, "RESERVED"}};
  l.sample = single_payload(CogSogRapid{10, kHeadingReferenceMagnetic, 5.5, 12.34});
  l.sample_raw = {10, 1, 0x3F, 55000, 1234, 0xFFFF};
  l.numeric = {{"cog", with<CogSogRapid>([](CogSogRapid& m, double v) { m.cog_rad = v; })},
               {"sog", with<CogSogRapid>([](CogSogRapid& m, double v) { m.sog_mps = v; })}};
  return l;
}

Layout speed() {
  Layout l{kPgnSpeedWater, "Single", 8, {}, {}, {}, {}};
  l.fields = {{"sid", 0, 8, 1, false, 0, 252, ""},
              {"speedWaterReferenced", 8, 16, 0.01, false, 0, 655.32, ""},
              {"speedGroundReferenced", 24, 16, 0.01, false, 0, 655.32, ""},
              {"speedWaterReferencedType", 40, 8, 1, false, 0, 252, "WATER_REFERENCE"},
              {"speedDirection", 48, 4, 1, false, 0, 13, ""},
              {"reserved", 52, 12, 1, false, kNoRange, kNoRange, "RESERVED"}};
  l.sample = single_payload(Speed{11, 1.23, 4.56, kWaterReferenceElectroMagnetic});
  l.sample_raw = {11, 123, 456, 4, 0xF /* not available: not in our struct */, 0xFFF};
  l.numeric = {{"speedWaterReferenced", with<Speed>([](Speed& m, double v) { m.water_mps = v; })},
               {"speedGroundReferenced", with<Speed>([](Speed& m, double v) { m.ground_mps = v; })}};
  return l;
}

Layout gnss_position_data() {
  Layout l{kPgnGnssPositionData, "Fast", 43, {}, {}, {}, {}};
  l.fields = {{"sid", 0, 8, 1, false, 0, 252, ""},
              {"date", 8, 16, 1, false, 0, 65532, ""},
              {"time", 24, 32, 0.0001, false, 0, 86401, ""},
              {"latitude", 56, 64, 1e-16, true, -90, 90, ""},
              {"longitude", 120, 64, 1e-16, true, -180, 180, ""},
              {"altitude", 184, 64, 1e-06, true, -9223372036854.78, 9223372036854.78, ""},
              {"gnssType", 248, 4, 1, false, 0, 13, "GNS"},
              {"method", 252, 4, 1, false, 0, 13, "GNS_METHOD"},
              {"integrity", 256, 2, 1, false, 0, 3, "GNS_INTEGRITY"},
              {"reserved", 258, 6, 1, false, kNoRange, kNoRange, "RESERVED"},
              {"numberOfSvs", 264, 8, 1, false, 0, 252, ""},
              {"hdop", 272, 16, 0.01, true, -327.67, 327.64, ""},
              {"pdop", 288, 16, 0.01, true, -327.67, 327.64, ""},
              {"geoidalSeparation", 304, 32, 0.01, true, -21474836.47, 21474836.44, ""},
              {"referenceStations", 336, 8, 1, false, 0, 252, ""},
              // The repeating set (one per reference station), after the 43 bytes; not sent.
              {"referenceStationType", 344, 4, 1, false, 0, 13, "GNS"},
              {"referenceStationId", 348, 12, 1, false, 0, 4092, ""},
              {"ageOfDgnssCorrections", 360, 16, 0.01, false, 0, 655.32, ""}};
  GnssPositionData m;
  m.sid = 12;
  m.date_days = 20000;
  m.time_s = 3600.5;
  m.latitude_deg = -33.8567844;
  m.longitude_deg = 151.2152967;
  m.altitude_m = -0.5;
  m.gnss_type = kGnssTypeGalileo;
  m.method = GnssMethod::kDgnssFix;
  m.integrity = kGnssIntegrityCaution;
  m.satellites = 21;
  m.hdop = 0.7;
  m.pdop = 1.1;
  m.geoidal_separation_m = -22.5;
  std::array<std::uint8_t, kFastPacketMaxBytes> payload{};
  std::size_t length = 0;
  EXPECT_EQ(encode_payload(m, payload.data(), length), CodecStatus::kOk);
  l.sample.assign(payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(length));
  l.sample_raw = {12,  20000, 36005000, bits(-338567844000000000, 64), 1512152967000000000, bits(-500000, 64),
                  8,   2,     2,        0x3F,                          21,                  70,
                  110, bits(-2250, 32), 0};
  l.numeric = {
      {"date", with<GnssPositionData>([](GnssPositionData& g, double v) { g.date_days = static_cast<std::uint16_t>(v); })},
      {"time", with<GnssPositionData>([](GnssPositionData& g, double v) { g.time_s = v; })},
      {"latitude", with<GnssPositionData>([](GnssPositionData& g, double v) { g.latitude_deg = v; })},
      {"longitude", with<GnssPositionData>([](GnssPositionData& g, double v) { g.longitude_deg = v; })},
      {"altitude", with<GnssPositionData>([](GnssPositionData& g, double v) { g.altitude_m = v; })},
      {"numberOfSvs", with<GnssPositionData>([](GnssPositionData& g, double v) { g.satellites = static_cast<std::uint8_t>(v); })},
      {"hdop", with<GnssPositionData>([](GnssPositionData& g, double v) { g.hdop = v; })},
      {"pdop", with<GnssPositionData>([](GnssPositionData& g, double v) { g.pdop = v; })},
      {"geoidalSeparation", with<GnssPositionData>([](GnssPositionData& g, double v) { g.geoidal_separation_m = v; })}};
  return l;
}

std::vector<Layout> layouts() { return {vessel_heading(), cog_sog_rapid(), speed(), gnss_position_data()}; }

const PinnedField* pinned(const Layout& l, const std::string& id) {
  for (const PinnedField& f : l.fields) {
    if (f.id == id) return &f;
  }
  return nullptr;
}

TEST(CanboatLayouts, OurEncodersPutEveryFieldWhereThePinnedLayoutHasIt) {
  for (const Layout& l : layouts()) {
    std::size_t checked = 0;
    for (std::size_t i = 0; i < l.fields.size(); ++i) {
      const PinnedField& f = l.fields[i];
      if (f.bit_offset + f.bit_length > 8 * l.sample.size()) continue;  // the stations we do not send
      ASSERT_LT(i, l.sample_raw.size()) << l.pgn << " " << f.id;
      EXPECT_EQ(bits_of(l.sample, f.bit_offset, f.bit_length), l.sample_raw[i]) << l.pgn << " " << f.id;
      ++checked;
    }
    EXPECT_EQ(checked, l.sample_raw.size()) << l.pgn;
    EXPECT_EQ(static_cast<double>(l.sample.size()), l.length) << l.pgn;
    EXPECT_EQ(is_fast_packet(l.pgn), std::string(l.type) == "Fast") << l.pgn;
  }
}

// The last whole step inside [RangeMin, RangeMax] is sent, the next step is kOutOfRange; where a
// step is below a double's spacing (the 64-bit fields) the next double beyond the bound is used.
TEST(CanboatLayouts, TheCodecsDomainsEndAtThePinnedRanges) {
  for (const Layout& l : layouts()) {
    for (const auto& [id, encode_with] : l.numeric) {
      const PinnedField* f = pinned(l, id);
      ASSERT_NE(f, nullptr) << l.pgn << " " << id;
      const double hi_steps = std::floor(f->range_max / f->resolution + 1e-6);
      const double lo_steps = std::ceil(f->range_min / f->resolution - 1e-6);
      if (hi_steps > 0x1p53) {  // 64-bit: no double holds every step
        if (std::abs(f->range_max) <= 180.0) {
          EXPECT_EQ(encode_with(f->range_max), CodecStatus::kOk) << l.pgn << " " << id;
          EXPECT_EQ(encode_with(f->range_min), CodecStatus::kOk) << l.pgn << " " << id;
        } else {
          EXPECT_EQ(encode_with(f->range_max / 1.001), CodecStatus::kOk) << l.pgn << " " << id;
          EXPECT_EQ(encode_with(f->range_min / 1.001), CodecStatus::kOk) << l.pgn << " " << id;
        }
        EXPECT_EQ(encode_with(std::nextafter(f->range_max, 1e300)), CodecStatus::kOutOfRange) << l.pgn << " " << id;
        EXPECT_EQ(encode_with(std::nextafter(f->range_min, -1e300)), CodecStatus::kOutOfRange) << l.pgn << " " << id;
        continue;
      }
      EXPECT_EQ(encode_with(hi_steps * f->resolution), CodecStatus::kOk) << l.pgn << " " << id;
      EXPECT_EQ(encode_with(lo_steps * f->resolution), CodecStatus::kOk) << l.pgn << " " << id;
      EXPECT_EQ(encode_with((hi_steps + 1) * f->resolution), CodecStatus::kOutOfRange) << l.pgn << " " << id;
      if (f->resolution == 1.0) continue;  // an unsigned integer (date, SVs): nothing below 0 to give
      EXPECT_EQ(encode_with((lo_steps - 1) * f->resolution), CodecStatus::kOutOfRange) << l.pgn << " " << id;
    }
  }
}

std::string text_of(const Value& v, const char* key) {
  const Value* m = v.get(key);
  return m == nullptr ? "" : m->text;
}
double number_of(const Value& v, const char* key) {
  const Value* m = v.get(key);
  return m == nullptr ? std::numeric_limits<double>::quiet_NaN() : m->number;
}

const std::optional<Value>& canboat_json() {
  static const std::optional<Value> doc = []() -> std::optional<Value> {
    std::ifstream in(USV_CANBOAT_JSON);
    if (!in) return std::nullopt;
    std::stringstream text;
    text << in.rdbuf();
    const std::string content = text.str();
    return usv::test::json::Reader(content).document();
  }();
  return doc;
}

TEST(CanboatLayouts, PinnedLayoutsAreCanboatJsons) {
  if (!std::ifstream(USV_CANBOAT_JSON)) GTEST_SKIP() << USV_CANBOAT_JSON << " missing: run tests/hil/install_decoder.sh";
  const std::optional<Value>& doc = canboat_json();
  ASSERT_TRUE(doc.has_value()) << "cannot read " << USV_CANBOAT_JSON;
  const Value* pgns = doc->get("PGNs");
  ASSERT_NE(pgns, nullptr);
  for (const Layout& l : layouts()) {
    const Value* pgn = nullptr;
    for (const Value& p : pgns->items) {
      const Value* number = p.get("PGN");
      if (number != nullptr && number->number == l.pgn) {
        ASSERT_EQ(pgn, nullptr) << l.pgn << " defined twice";
        pgn = &p;
      }
    }
    ASSERT_NE(pgn, nullptr) << l.pgn;
    EXPECT_EQ(text_of(*pgn, "Type"), l.type) << l.pgn;
    EXPECT_EQ(number_of(*pgn, "Priority"), static_cast<double>(default_priority(l.pgn))) << l.pgn;
    EXPECT_EQ(number_of(*pgn, std::string(l.type) == "Fast" ? "MinLength" : "Length"), l.length) << l.pgn;
    const Value* fields = pgn->get("Fields");
    ASSERT_NE(fields, nullptr) << l.pgn;
    ASSERT_EQ(fields->items.size(), l.fields.size()) << l.pgn;
    for (std::size_t i = 0; i < l.fields.size(); ++i) {
      const Value& f = fields->items[i];
      const PinnedField& want = l.fields[i];
      const std::string where = std::to_string(l.pgn) + " " + want.id;
      EXPECT_EQ(text_of(f, "Id"), want.id) << where;
      EXPECT_EQ(number_of(f, "BitOffset"), want.bit_offset) << where;
      EXPECT_EQ(number_of(f, "BitLength"), want.bit_length) << where;
      EXPECT_DOUBLE_EQ(number_of(f, "Resolution"), want.resolution) << where;
      const Value* sign = f.get("Signed");
      EXPECT_EQ(sign != nullptr && sign->boolean, want.is_signed) << where;
      if (std::string(want.lookup) == "RESERVED") {
        EXPECT_EQ(text_of(f, "FieldType"), "RESERVED") << where;
        continue;
      }
      EXPECT_DOUBLE_EQ(number_of(f, "RangeMin"), want.range_min) << where;
      EXPECT_DOUBLE_EQ(number_of(f, "RangeMax"), want.range_max) << where;
      EXPECT_EQ(text_of(f, "LookupEnumeration"), want.lookup) << where;
    }
    if (l.pgn == kPgnGnssPositionData) {  // the reference stations: 3 fields from field 16, counted by 15
      EXPECT_EQ(number_of(*pgn, "RepeatingFieldSet1Size"), 3.0);
      EXPECT_EQ(number_of(*pgn, "RepeatingFieldSet1StartField"), 16.0);
      EXPECT_EQ(number_of(*pgn, "RepeatingFieldSet1CountField"), 15.0);
      EXPECT_EQ(l.fields[15].bit_offset / 8, kGnssPositionFixedBytes);
      EXPECT_EQ((l.fields[17].bit_offset + l.fields[17].bit_length - l.fields[15].bit_offset) / 8,
                kGnssReferenceStationBytes);
    }
  }
}

TEST(CanboatLayouts, OurLookupConstantsAreCanboats) {
  if (!std::ifstream(USV_CANBOAT_JSON)) GTEST_SKIP() << USV_CANBOAT_JSON << " missing: run tests/hil/install_decoder.sh";
  const std::optional<Value>& doc = canboat_json();
  ASSERT_TRUE(doc.has_value());
  const Value* lookups = doc->get("LookupEnumerations");
  ASSERT_NE(lookups, nullptr);
  struct Ours {
    const char* lookup;
    const char* name;
    int value;
  };
  const Ours ours[] = {
      {"DIRECTION_REFERENCE", "True", kHeadingReferenceTrue},
      {"DIRECTION_REFERENCE", "Magnetic", kHeadingReferenceMagnetic},
      {"DIRECTION_REFERENCE", "Error", kHeadingReferenceError},
      {"WATER_REFERENCE", "Paddle wheel", kWaterReferencePaddleWheel},
      {"WATER_REFERENCE", "Pitot tube", kWaterReferencePitotTube},
      {"WATER_REFERENCE", "Doppler", kWaterReferenceDoppler},
      {"WATER_REFERENCE", "Correlation (ultra sound)", kWaterReferenceCorrelation},
      {"WATER_REFERENCE", "Electro Magnetic", kWaterReferenceElectroMagnetic},
      {"GNS", "GPS", kGnssTypeGps},
      {"GNS", "GLONASS", kGnssTypeGlonass},
      {"GNS", "GPS+GLONASS", kGnssTypeGpsGlonass},
      {"GNS", "GPS+SBAS/WAAS", kGnssTypeGpsSbas},
      {"GNS", "GPS+SBAS/WAAS+GLONASS", kGnssTypeGpsSbasGlonass},
      {"GNS", "Chayka", kGnssTypeChayka},
      {"GNS", "integrated", kGnssTypeIntegrated},
      {"GNS", "surveyed", kGnssTypeSurveyed},
      {"GNS", "Galileo", kGnssTypeGalileo},
      {"GNS_METHOD", "no GNSS", static_cast<int>(GnssMethod::kNoGnss)},
      {"GNS_METHOD", "GNSS fix", static_cast<int>(GnssMethod::kGnssFix)},
      {"GNS_METHOD", "DGNSS fix", static_cast<int>(GnssMethod::kDgnssFix)},
      {"GNS_METHOD", "Precise GNSS", static_cast<int>(GnssMethod::kPreciseGnss)},
      {"GNS_METHOD", "RTK Fixed Integer", static_cast<int>(GnssMethod::kRtkFixedInteger)},
      {"GNS_METHOD", "RTK float", static_cast<int>(GnssMethod::kRtkFloat)},
      {"GNS_METHOD", "Estimated (DR) mode", static_cast<int>(GnssMethod::kEstimated)},
      {"GNS_METHOD", "Manual Input", static_cast<int>(GnssMethod::kManualInput)},
      {"GNS_METHOD", "Simulate mode", static_cast<int>(GnssMethod::kSimulate)},
      {"GNS_INTEGRITY", "No integrity checking", kGnssIntegrityNoChecking},
      {"GNS_INTEGRITY", "Safe", kGnssIntegritySafe},
      {"GNS_INTEGRITY", "Caution", kGnssIntegrityCaution},
      {"GNS_INTEGRITY", "Unsafe", kGnssIntegrityUnsafe},
  };
  std::size_t checked = 0;
  for (const Ours& o : ours) {
    std::size_t found = 0;
    for (const Value& l : lookups->items) {
      const Value* values = l.get("EnumValues");
      if (text_of(l, "Name") != o.lookup || values == nullptr) continue;
      for (const Value& e : values->items) {
        if (text_of(e, "Name") != o.name) continue;
        EXPECT_EQ(number_of(e, "Value"), o.value) << o.lookup << " " << o.name;
        ++found;
      }
    }
    EXPECT_EQ(found, 1u) << o.lookup << " " << o.name;
    checked += found;
  }
  EXPECT_EQ(checked, std::size(ours));
}

}  // namespace
}  // namespace usv::can::canboat_test
