// 126992 System Time: canboat's layout (pinned here and checked against canboat.json when the
// decoder is installed), a frame canboatjs decoded, the not-available values, refusals that never
// clamp, and the conversion to and from nanoseconds since the Unix epoch.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "can/codec.hpp"
#include "can/identifier.hpp"
#include "can/pgn.hpp"
#include "can_test_support.hpp"
#include "mini_json.hpp"

namespace usv::can::time_test {
namespace {

using test::frame;

constexpr std::int64_t kNsPerDay = 86'400'000'000'000;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// canboat's definition of 126992 (canboatjs 3.20.0, @canboat/ts-pgns canboat.json 6.2.0):
// order, id, bit offset, bit length, resolution, RangeMax.
struct CanboatField {
  const char* id;
  unsigned bit_offset, bit_length;
  double resolution, range_max;
};
constexpr CanboatField kCanboat126992[] = {
    {"sid", 0, 8, 1.0, 252.0},
    {"source", 8, 4, 1.0, 13.0},
    {"reserved", 12, 4, 1.0, 0.0},
    {"date", 16, 16, 1.0, 65532.0},
    {"time", 32, 32, 0.0001, 86401.0},
};

// A member's text or number, "" / NaN when it is missing (a failed expectation, not a crash).
std::string text_of(const usv::test::json::Value& v, const char* key) {
  const usv::test::json::Value* m = v.get(key);
  return m == nullptr ? "" : m->text;
}
double number_of(const usv::test::json::Value& v, const char* key) {
  const usv::test::json::Value* m = v.get(key);
  return m == nullptr ? std::numeric_limits<double>::quiet_NaN() : m->number;
}

std::uint64_t bits_of(const hal::CanFrame& f, unsigned offset, unsigned length) {
  std::uint64_t raw = 0;
  for (unsigned i = 0; i < length; ++i) {
    const unsigned bit = offset + i;
    if (((f.data[bit / 8] >> (bit % 8)) & 1u) != 0) raw |= std::uint64_t{1} << i;
  }
  return raw;
}

SystemTime message(std::uint8_t sid, std::uint8_t source, std::optional<std::uint16_t> days,
                   std::optional<double> time_s) {
  SystemTime m;
  m.sid = sid;
  m.source = source;
  m.date_days = days;
  m.time_s = time_s;
  return m;
}

TEST(CanSystemTime, KnownFrameAsCanboatDecodesIt) {
  // canboatjs 3.20 analyzerjs on this frame: {"SID":7,"Source":"GPS","Date":"2024.03.01",
  // "Time":"12:34:56.78900"}, prio 3, src 35.
  const hal::CanFrame known = frame(0x0DF01023, {0x07, 0xF0, 0x47, 0x4D, 0xD2, 0xBD, 0xFF, 0x1A});
  const Identifier id = unpack_identifier(known.id);
  EXPECT_EQ(id.pgn, kPgnSystemTime);
  EXPECT_EQ(id.priority, default_priority(kPgnSystemTime));
  SystemTime m;
  ASSERT_EQ(decode(known.data.data(), known.length, m), CodecStatus::kOk);
  EXPECT_EQ(m.sid, 7);
  EXPECT_EQ(m.source, kTimeSourceGps);
  ASSERT_TRUE(m.date_days.has_value());
  EXPECT_EQ(*m.date_days, 19783);  // 2024-03-01
  test::expect_near(m.time_s, 12 * 3600 + 34 * 60 + 56.789, 1e-9);
  std::int64_t unix_ns = 0;
  ASSERT_EQ(system_time_to_unix_ns(m, unix_ns), CodecStatus::kOk);
  EXPECT_EQ(unix_ns, 1'709'296'496'789'000'000);  // date -u -d @1709296496.789
  hal::CanFrame back;
  ASSERT_EQ(encode(m, {3, 0, 0x23, 255}, back), CodecStatus::kOk);
  EXPECT_EQ(back, known);  // and it re-encodes byte for byte
}

TEST(CanSystemTime, RoundTripsEveryFieldAtItsEnds) {
  for (std::uint16_t days : {std::uint16_t{0}, std::uint16_t{1}, std::uint16_t{19783}, kSystemTimeMaxDays}) {
    for (double t : {0.0, 0.0001, 45296.789, 86399.9999, 86400.5, kSystemTimeMaxS}) {
      for (std::uint8_t source : {kTimeSourceGps, kTimeSourceLocalCrystal, std::uint8_t{15}}) {
        const SystemTime m = message(252, source, days, t);
        hal::CanFrame f;
        ASSERT_EQ(encode(m, {}, f), CodecStatus::kOk) << days << " " << t;
        EXPECT_EQ(f.length, 8);
        EXPECT_EQ(f.data[1] & 0xF0, 0xF0) << "reserved bits are 1";
        SystemTime back;
        ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
        EXPECT_EQ(back.sid, 252);
        EXPECT_EQ(back.source, source);
        EXPECT_EQ(back.date_days, days);
        test::expect_near(back.time_s, t, 1e-9);
      }
    }
  }
}

TEST(CanSystemTime, LayoutIsCanboats) {
  const SystemTime m = message(0x5A, kTimeSourceRadioStation, 0x1234, 0x0ABCDEF * 1e-4);
  hal::CanFrame f;
  ASSERT_EQ(encode(m, {}, f), CodecStatus::kOk);
  const std::uint64_t want[] = {0x5A, kTimeSourceRadioStation, 0xF /* reserved: all 1 */, 0x1234, 0x0ABCDEF};
  for (std::size_t i = 0; i < 5; ++i) {
    const CanboatField& c = kCanboat126992[i];
    EXPECT_EQ(bits_of(f, c.bit_offset, c.bit_length), want[i]) << c.id;
  }
  EXPECT_DOUBLE_EQ(kSystemTimeResolutionS, kCanboat126992[4].resolution);
  EXPECT_DOUBLE_EQ(kSystemTimeMaxS, kCanboat126992[4].range_max);
  EXPECT_DOUBLE_EQ(double{kSystemTimeMaxDays}, kCanboat126992[3].range_max);
  EXPECT_EQ(default_priority(kPgnSystemTime), 3);
  EXPECT_FALSE(is_fast_packet(kPgnSystemTime));
}

TEST(CanSystemTime, NotAvailableBothWays) {
  hal::CanFrame f;
  ASSERT_EQ(encode(SystemTime{}, {}, f), CodecStatus::kOk);
  // SID 255, source GPS with its reserved bits, date 0xFFFF, time 0xFFFFFFFF (canboatjs leaves
  // SID, Date and Time out of such a frame).
  EXPECT_EQ(f, frame(f.id, {0xFF, 0xF0, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  // Not available, error and reserved all decode to nullopt; the SID passes through as it is.
  for (std::uint32_t top : {0u, 1u, 2u}) {
    hal::CanFrame g = f;
    g.data[0] = static_cast<std::uint8_t>(0xFF - top);
    g.data[2] = static_cast<std::uint8_t>(0xFF - top);
    g.data[4] = static_cast<std::uint8_t>(0xFF - top);
    SystemTime back;
    ASSERT_EQ(decode(g.data.data(), g.length, back), CodecStatus::kOk);
    EXPECT_EQ(back.sid, 0xFF - top);
    EXPECT_FALSE(back.date_days.has_value()) << top;
    EXPECT_FALSE(back.time_s.has_value()) << top;
    std::int64_t unix_ns = 7;
    EXPECT_EQ(system_time_to_unix_ns(back, unix_ns), CodecStatus::kOutOfRange);
    EXPECT_EQ(unix_ns, 7);
  }
  // The last usable raw values are values.
  hal::CanFrame last = frame(f.id, {1, 0xF0, 0xFC, 0xFF, 0xFC, 0xFF, 0xFF, 0xFF});
  SystemTime back;
  ASSERT_EQ(decode(last.data.data(), last.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.date_days, kSystemTimeMaxDays);
  test::expect_near(back.time_s, 0xFFFFFFFC * 1e-4, 1e-6);  // decoded as is; beyond a day
  std::int64_t unix_ns = 0;
  EXPECT_EQ(system_time_to_unix_ns(back, unix_ns), CodecStatus::kOutOfRange);
}

TEST(CanSystemTime, OutOfRangeIsRefusedNeverClamped) {
  hal::CanFrame f = frame(0x1, {1, 2, 3, 4, 5, 6, 7, 8});
  const hal::CanFrame untouched = f;
  const SystemTime good = message(1, kTimeSourceGps, 100, 10.0);
  SystemTime bad = good;
  for (std::uint16_t days : {std::uint16_t{65533}, std::uint16_t{65534}, std::uint16_t{65535}}) {
    bad.date_days = days;
    EXPECT_EQ(encode(bad, {}, f), CodecStatus::kOutOfRange) << days;
  }
  bad = good;
  for (double t : {-0.0001, -1.0, 86401.0001, 86402.0, 1e12}) {
    bad.time_s = t;
    EXPECT_EQ(encode(bad, {}, f), CodecStatus::kOutOfRange) << t;
  }
  for (double t : {kNaN, std::numeric_limits<double>::infinity()}) {
    bad.time_s = t;
    EXPECT_EQ(encode(bad, {}, f), CodecStatus::kNotFinite);
  }
  bad = good;
  bad.source = 16;
  EXPECT_EQ(encode(bad, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(f, untouched);  // nothing written on any refusal
  Identifier other;
  other.pgn = kPgnPositionRapid;
  EXPECT_EQ(encode(good, other, f), CodecStatus::kWrongPgn);
  EXPECT_EQ(f, untouched);
  SystemTime back;
  EXPECT_EQ(decode(f.data.data(), 7, back), CodecStatus::kBadLength);
  EXPECT_EQ(decode(nullptr, 8, back), CodecStatus::kBadLength);
}

TEST(CanSystemTime, UnixNanosecondsBothWays) {
  SystemTime m = message(3, kTimeSourceGps, std::nullopt, std::nullopt);
  ASSERT_EQ(system_time_from_unix_ns(0, m), CodecStatus::kOk);
  EXPECT_EQ(m.date_days, 0);
  test::expect_near(m.time_s, 0.0, 0.0);
  EXPECT_EQ(m.sid, 3);  // untouched
  // Floored to the 100 us tick: 12 345 ns past .789 s is still .7890.
  ASSERT_EQ(system_time_from_unix_ns(1'709'296'496'789'012'345, m), CodecStatus::kOk);
  EXPECT_EQ(m.date_days, 19783);
  test::expect_near(m.time_s, 45296.789, 1e-9);
  std::int64_t unix_ns = 0;
  ASSERT_EQ(system_time_to_unix_ns(m, unix_ns), CodecStatus::kOk);
  EXPECT_EQ(unix_ns, 1'709'296'496'789'000'000);
  // The last nanosecond of a day stays in it.
  ASSERT_EQ(system_time_from_unix_ns(kNsPerDay - 1, m), CodecStatus::kOk);
  EXPECT_EQ(m.date_days, 0);
  test::expect_near(m.time_s, 86399.9999, 1e-9);
  // The last representable day, then one nanosecond too late; before 1970.
  ASSERT_EQ(system_time_from_unix_ns((std::int64_t{kSystemTimeMaxDays} + 1) * kNsPerDay - 1, m), CodecStatus::kOk);
  EXPECT_EQ(m.date_days, kSystemTimeMaxDays);
  const SystemTime kept = m;
  EXPECT_EQ(system_time_from_unix_ns((std::int64_t{kSystemTimeMaxDays} + 1) * kNsPerDay, m), CodecStatus::kOutOfRange);
  EXPECT_EQ(system_time_from_unix_ns(-1, m), CodecStatus::kOutOfRange);
  EXPECT_EQ(m.date_days, kept.date_days);
  // A leap second (23:59:60.5) is the next day's first half second, as in POSIX time.
  ASSERT_EQ(system_time_to_unix_ns(message(0, 0, 10, 86400.5), unix_ns), CodecStatus::kOk);
  EXPECT_EQ(unix_ns, 11 * kNsPerDay + 500'000'000);
  EXPECT_EQ(system_time_to_unix_ns(message(0, 0, 10, kNaN), unix_ns), CodecStatus::kNotFinite);
  EXPECT_EQ(system_time_to_unix_ns(message(0, 0, 10, -0.5), unix_ns), CodecStatus::kOutOfRange);
  EXPECT_EQ(system_time_to_unix_ns(message(0, 0, 65533, 1.0), unix_ns), CodecStatus::kOutOfRange);
  EXPECT_EQ(system_time_to_unix_ns(message(0, 0, std::nullopt, 1.0), unix_ns), CodecStatus::kOutOfRange);

  // Through the bus: any time in range comes back floored to its tick (seeded sweep).
  std::uint64_t state = 126992;
  for (int i = 0; i < 10'000; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const auto t_ns = static_cast<std::int64_t>((state >> 2) % static_cast<std::uint64_t>((kSystemTimeMaxDays + 1) * kNsPerDay));
    SystemTime s;
    ASSERT_EQ(system_time_from_unix_ns(t_ns, s), CodecStatus::kOk);
    hal::CanFrame f;
    ASSERT_EQ(encode(s, {}, f), CodecStatus::kOk);
    SystemTime back;
    ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
    std::int64_t got_ns = 0;
    ASSERT_EQ(system_time_to_unix_ns(back, got_ns), CodecStatus::kOk);
    ASSERT_EQ(got_ns, t_ns - t_ns % 100'000) << t_ns;
  }
}

// The pinned layout above against canboat's own database, when tests/hil/install_decoder.sh has
// installed it (it is not in the repository; ./run.sh installs it before the HIL tests).
TEST(CanSystemTime, PinnedLayoutIsCanboatJsons) {
  std::ifstream in(USV_CANBOAT_JSON);
  if (!in) GTEST_SKIP() << USV_CANBOAT_JSON << " missing: run tests/hil/install_decoder.sh";
  std::stringstream text;
  text << in.rdbuf();
  const std::string content = text.str();
  const std::optional<usv::test::json::Value> doc = usv::test::json::Reader(content).document();
  ASSERT_TRUE(doc.has_value()) << "cannot read " << USV_CANBOAT_JSON;
  const usv::test::json::Value* pgns = doc->get("PGNs");
  ASSERT_NE(pgns, nullptr);
  const usv::test::json::Value* pgn = nullptr;
  for (const auto& p : pgns->items) {
    const auto* number = p.get("PGN");
    if (number != nullptr && number->number == kPgnSystemTime) {
      ASSERT_EQ(pgn, nullptr) << "126992 defined twice";
      pgn = &p;
    }
  }
  ASSERT_NE(pgn, nullptr);
  EXPECT_EQ(text_of(*pgn, "Type"), "Single");
  EXPECT_EQ(number_of(*pgn, "Length"), 8.0);
  EXPECT_EQ(number_of(*pgn, "Priority"), static_cast<double>(default_priority(kPgnSystemTime)));
  const usv::test::json::Value* fields = pgn->get("Fields");
  ASSERT_NE(fields, nullptr);
  ASSERT_EQ(fields->items.size(), std::size(kCanboat126992));
  for (std::size_t i = 0; i < fields->items.size(); ++i) {
    const usv::test::json::Value& f = fields->items[i];
    const CanboatField& want = kCanboat126992[i];
    EXPECT_EQ(text_of(f, "Id"), want.id);
    EXPECT_EQ(number_of(f, "BitOffset"), want.bit_offset) << want.id;
    EXPECT_EQ(number_of(f, "BitLength"), want.bit_length) << want.id;
    EXPECT_DOUBLE_EQ(number_of(f, "Resolution"), want.resolution) << want.id;
    if (const auto* max = f.get("RangeMax")) {
      EXPECT_DOUBLE_EQ(max->number, want.range_max) << want.id;
    }
    if (const auto* sign = f.get("Signed")) {
      EXPECT_FALSE(sign->boolean) << want.id;
    }
  }
  EXPECT_EQ(text_of(fields->items[1], "LookupEnumeration"), "SYSTEM_TIME");
  EXPECT_EQ(text_of(fields->items[2], "FieldType"), "RESERVED");
  // Our source constants are canboat's SYSTEM_TIME lookup.
  const usv::test::json::Value* lookups = doc->get("LookupEnumerations");
  ASSERT_NE(lookups, nullptr);
  int checked = 0;
  for (const auto& l : lookups->items) {
    const usv::test::json::Value* values = l.get("EnumValues");
    if (text_of(l, "Name") != "SYSTEM_TIME" || values == nullptr) continue;
    for (const auto& e : values->items) {
      const std::string name = text_of(e, "Name");
      const double value = number_of(e, "Value");
      const std::pair<const char*, std::uint8_t> ours[] = {
          {"GPS", kTimeSourceGps}, {"GLONASS", kTimeSourceGlonass}, {"Radio Station", kTimeSourceRadioStation},
          {"Local Cesium clock", kTimeSourceLocalCesium}, {"Local Rubidium clock", kTimeSourceLocalRubidium},
          {"Local Crystal clock", kTimeSourceLocalCrystal}};
      for (const auto& [our_name, our_value] : ours) {
        if (name == our_name) {
          EXPECT_EQ(value, our_value) << name;
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 6);
}

}  // namespace
}  // namespace usv::can::time_test
