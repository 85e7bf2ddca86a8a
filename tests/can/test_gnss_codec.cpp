// 129029 GNSS Position Data: the 7 fast-packet frames of a known fix (bytes computed from canboat's
// layout, decoded so by canboatjs 3.20), reassembly, reference stations, every field's limits,
// not-available and reserved raw values, refusals that leave the output untouched.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>

#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "can/reassembler.hpp"
#include "can_test_support.hpp"

namespace usv::can::gnss_test {
namespace {

using test::expect_near;
using test::frame;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

static_assert(kFastPacketMaxBytes >= kGnssPositionFixedBytes);
static_assert(fast_packet_frame_count(kGnssPositionFixedBytes) == 7);  // 6 + 6 * 7 = 48 >= 43

// SID 5, 2024-03-01 12:34:56.789, 60.1234567 N 24.9876543 E, 12.5 m, GPS+GLONASS, RTK fixed, safe,
// 12 satellites, HDOP 0.85, PDOP 1.52, geoidal separation 17.34 m.
GnssPositionData known_fix() {
  GnssPositionData m;
  m.sid = 5;
  m.date_days = 19783;
  m.time_s = 45296.789;
  m.latitude_deg = 60.1234567;
  m.longitude_deg = 24.9876543;
  m.altitude_m = 12.5;
  m.gnss_type = kGnssTypeGpsGlonass;
  m.method = GnssMethod::kRtkFixedInteger;
  m.integrity = kGnssIntegritySafe;
  m.satellites = 12;
  m.hdop = 0.85;
  m.pdop = 1.52;
  m.geoidal_separation_m = 17.34;
  return m;
}

// Its 43 bytes, little-endian: date 19783 = 0x4D47; time 452967890 = 0x1AFFBDD2; latitude
// 601234567000000000 = 0x0858_03A7_38B8_8600; longitude 249876543000000000 = 0x0377_BD64_5737_B600;
// altitude 12500000 = 0xBEBC20; B31 = type 2 | method 4 << 4; B32 = integrity 1 | reserved 0xFC;
// SVs 12; HDOP 85; PDOP 152; geoidal separation 1734 = 0x06C6; no reference station.
constexpr std::array<std::uint8_t, 43> kKnownPayload = {
    0x05, 0x47, 0x4D, 0xD2, 0xBD, 0xFF, 0x1A,                    // SID, date, time
    0x00, 0x86, 0xB8, 0x38, 0xA7, 0x03, 0x58, 0x08,              // latitude
    0x00, 0xB6, 0x37, 0x57, 0x64, 0xBD, 0x77, 0x03,              // longitude
    0x20, 0xBC, 0xBE, 0x00, 0x00, 0x00, 0x00, 0x00,              // altitude
    0x42, 0xFD, 0x0C, 0x55, 0x00, 0x98, 0x00,                    // type/method, integrity, SVs, HDOP, PDOP
    0xC6, 0x06, 0x00, 0x00, 0x00};                               // geoidal separation, stations

void expect_known_fix(const GnssPositionData& back) {
  EXPECT_EQ(back.sid, 5);
  EXPECT_EQ(back.date_days, 19783);
  expect_near(back.time_s, 45296.789, 1e-9);
  expect_near(back.latitude_deg, 60.1234567, 1e-14);
  expect_near(back.longitude_deg, 24.9876543, 1e-14);
  expect_near(back.altitude_m, 12.5, 1e-12);
  EXPECT_EQ(back.gnss_type, kGnssTypeGpsGlonass);
  EXPECT_EQ(back.method, GnssMethod::kRtkFixedInteger);
  EXPECT_EQ(back.integrity, kGnssIntegritySafe);
  EXPECT_EQ(back.satellites, 12);
  expect_near(back.hdop, 0.85, 1e-12);
  expect_near(back.pdop, 1.52, 1e-12);
  expect_near(back.geoidal_separation_m, 17.34, 1e-9);
}

// canboatjs 3.20 analyzerjs on these frames: {"SID":5,"Date":"2024.03.01","Time":"12:34:56.78900",
// "Latitude":60.1234567,"Longitude":24.9876543,"Altitude":12.5,"GNSS type":"GPS+GLONASS",
// "Method":"RTK Fixed Integer","Integrity":"Safe","Number of SVs":12,"HDOP":0.85,"PDOP":1.52,
// "Geoidal Separation":17.34,"Reference Stations":0}.
TEST(CanGnssPosition, ByteExactSevenFramesAsCanboatDecodesThem) {
  FastPacketFrames frames;
  ASSERT_EQ(encode(known_fix(), {3, 0, 0x23, 255}, 2, frames), CodecStatus::kOk);
  ASSERT_EQ(frames.count, 7);
  const std::uint32_t id = 0x0DF80523;  // prio 3, PGN 0x1F805, source 0x23
  EXPECT_EQ(id, pack_identifier({default_priority(kPgnGnssPositionData), kPgnGnssPositionData, 0x23, 255}));
  EXPECT_EQ(frames.frames[0], frame(id, {0x40, 0x2B, 0x05, 0x47, 0x4D, 0xD2, 0xBD, 0xFF}));
  EXPECT_EQ(frames.frames[1], frame(id, {0x41, 0x1A, 0x00, 0x86, 0xB8, 0x38, 0xA7, 0x03}));
  EXPECT_EQ(frames.frames[2], frame(id, {0x42, 0x58, 0x08, 0x00, 0xB6, 0x37, 0x57, 0x64}));
  EXPECT_EQ(frames.frames[3], frame(id, {0x43, 0xBD, 0x77, 0x03, 0x20, 0xBC, 0xBE, 0x00}));
  EXPECT_EQ(frames.frames[4], frame(id, {0x44, 0x00, 0x00, 0x00, 0x00, 0x42, 0xFD, 0x0C}));
  EXPECT_EQ(frames.frames[5], frame(id, {0x45, 0x55, 0x00, 0x98, 0x00, 0xC6, 0x06, 0x00}));
  EXPECT_EQ(frames.frames[6], frame(id, {0x46, 0x00, 0x00, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));

  std::array<std::uint8_t, kFastPacketMaxBytes> payload{};
  std::size_t length = 0;
  ASSERT_EQ(encode_payload(known_fix(), payload.data(), length), CodecStatus::kOk);
  ASSERT_EQ(length, kGnssPositionFixedBytes);
  EXPECT_EQ(std::memcmp(payload.data(), kKnownPayload.data(), length), 0);
  GnssPositionData back;
  ASSERT_EQ(decode(kKnownPayload.data(), kKnownPayload.size(), back), CodecStatus::kOk);
  expect_known_fix(back);
}

TEST(CanGnssPosition, ReassembledFromItsFramesAndDecoded) {
  FastPacketFrames frames;
  ASSERT_EQ(encode(known_fix(), {3, kPgnGnssPositionData, 0x23, 255}, 7, frames), CodecStatus::kOk);
  FastPacketReassembler r;
  FastPacketReassembler::Completed done{};
  for (int i = 0; i + 1 < frames.count; ++i) ASSERT_EQ(r.push(frames.frames[i], 0, done), CodecStatus::kIncomplete);
  ASSERT_EQ(r.push(frames.frames[frames.count - 1], 1, done), CodecStatus::kOk);
  EXPECT_EQ(done.pgn, kPgnGnssPositionData);
  EXPECT_EQ(done.source, 0x23);
  ASSERT_EQ(done.length, kGnssPositionFixedBytes);
  GnssPositionData back;
  ASSERT_EQ(decode(done.payload, done.length, back), CodecStatus::kOk);
  expect_known_fix(back);
}

// A receiver with DGNSS corrections sends its stations after the fixed part; canboatjs 3.20 reads
// these two as {type GPS, ID 123, age 2.5 s} and {type GLONASS, ID 4000, age 10 s}.
TEST(CanGnssPosition, TwoReferenceStationsDecodeTheFixedPart) {
  std::array<std::uint8_t, 51> payload{};
  std::memcpy(payload.data(), kKnownPayload.data(), kKnownPayload.size());
  payload[42] = 2;
  const std::array<std::uint8_t, 8> stations = {0xB0, 0x07, 0xFA, 0x00,   // 123 << 4 | 0, 250
                                                0x01, 0xFA, 0xE8, 0x03};  // 4000 << 4 | 1, 1000
  std::memcpy(payload.data() + 43, stations.data(), stations.size());
  GnssPositionData back;
  ASSERT_EQ(decode(payload.data(), payload.size(), back), CodecStatus::kOk);
  expect_known_fix(back);
  // Through the bus: 51 bytes are 8 frames.
  FastPacketFrames frames;
  ASSERT_EQ(encode_fast_packet(0x0DF80523, 1, payload.data(), payload.size(), frames), CodecStatus::kOk);
  ASSERT_EQ(frames.count, 8);
  FastPacketReassembler r;
  FastPacketReassembler::Completed done{};
  CodecStatus s = CodecStatus::kIncomplete;
  for (int i = 0; i < frames.count; ++i) s = r.push(frames.frames[i], 0, done);
  ASSERT_EQ(s, CodecStatus::kOk);
  ASSERT_EQ(done.length, 51u);
  GnssPositionData again;
  ASSERT_EQ(decode(done.payload, done.length, again), CodecStatus::kOk);
  expect_known_fix(again);
  // The stations are not read, so a count the payload does not carry is no error either.
  EXPECT_EQ(decode(payload.data(), kGnssPositionFixedBytes, back), CodecStatus::kOk);
  expect_known_fix(back);
}

GnssPositionData with(void (*change)(GnssPositionData&)) {
  GnssPositionData m = known_fix();
  change(m);
  return m;
}

CodecStatus encoded(const GnssPositionData& m, GnssPositionData* back = nullptr) {
  std::array<std::uint8_t, kFastPacketMaxBytes> payload{};
  std::size_t length = 0;
  const CodecStatus s = encode_payload(m, payload.data(), length);
  if (s == CodecStatus::kOk && back != nullptr) {
    EXPECT_EQ(decode(payload.data(), length, *back), CodecStatus::kOk);
  }
  return s;
}

TEST(CanGnssPosition, LargestAndSmallestValuesRoundTrip) {
  GnssPositionData m = known_fix();
  m.sid = 252;
  m.date_days = kSystemTimeMaxDays;
  m.time_s = kSystemTimeMaxS;
  m.latitude_deg = 90.0;
  m.longitude_deg = -180.0;
  m.altitude_m = 9.2e12;  // 2^63 * 1e-6 m = 9.22e12 m is the 64-bit field's end
  m.gnss_type = 15;
  m.method = static_cast<GnssMethod>(15);
  m.integrity = kGnssIntegrityUnsafe;
  m.satellites = kGnssMaxSatellites;
  m.hdop = 327.64;
  m.pdop = -327.67;
  m.geoidal_separation_m = 21474836.44;
  GnssPositionData back;
  ASSERT_EQ(encoded(m, &back), CodecStatus::kOk);
  EXPECT_EQ(back.sid, 252);
  EXPECT_EQ(back.date_days, kSystemTimeMaxDays);
  expect_near(back.time_s, kSystemTimeMaxS, 1e-9);
  expect_near(back.latitude_deg, 90.0, 0.0);
  expect_near(back.longitude_deg, -180.0, 0.0);
  expect_near(back.altitude_m, 9.2e12, 0.0);
  EXPECT_EQ(back.gnss_type, 15);
  EXPECT_EQ(static_cast<int>(back.method), 15);
  EXPECT_EQ(back.integrity, kGnssIntegrityUnsafe);
  EXPECT_EQ(back.satellites, kGnssMaxSatellites);
  expect_near(back.hdop, 327.64, 1e-9);
  expect_near(back.pdop, -327.67, 1e-9);
  expect_near(back.geoidal_separation_m, 21474836.44, 1e-6);

  m.sid = 0;
  m.date_days = 0;
  m.time_s = 0.0;
  m.latitude_deg = -90.0;
  m.longitude_deg = 180.0;
  m.altitude_m = -9.2e12;
  m.gnss_type = kGnssTypeGps;
  m.method = GnssMethod::kNoGnss;
  m.integrity = kGnssIntegrityNoChecking;
  m.satellites = 0;
  m.hdop = -327.67;
  m.pdop = 327.64;
  m.geoidal_separation_m = -21474836.47;
  ASSERT_EQ(encoded(m, &back), CodecStatus::kOk);
  EXPECT_EQ(back.date_days, 0);
  expect_near(back.time_s, 0.0, 0.0);
  expect_near(back.latitude_deg, -90.0, 0.0);
  expect_near(back.longitude_deg, 180.0, 0.0);
  expect_near(back.altitude_m, -9.2e12, 0.0);
  EXPECT_EQ(back.method, GnssMethod::kNoGnss);
  EXPECT_EQ(back.satellites, 0);
  expect_near(back.hdop, -327.67, 1e-9);
  expect_near(back.geoidal_separation_m, -21474836.47, 1e-6);

  // One step is 1e-16 deg; near 60 degrees a double's spacing is 7e-15 deg and the scaled value's
  // 128 steps (1.3e-14 deg, about 1.4 nm): what reaches the bus is within that. Near zero every
  // step is there.
  m.latitude_deg = std::nextafter(60.0, 90.0);
  m.longitude_deg = -1e-16;
  m.altitude_m = -1e-6;
  ASSERT_EQ(encoded(m, &back), CodecStatus::kOk);
  expect_near(back.latitude_deg, *m.latitude_deg, 1.3e-14);
  EXPECT_EQ(back.longitude_deg, -1e-16);
  EXPECT_EQ(back.altitude_m, -1e-6);
}

TEST(CanGnssPosition, OneStepBeyondEveryDomainIsOutOfRange) {
  using Change = void (*)(GnssPositionData&);
  const Change beyond[] = {
      [](GnssPositionData& m) { m.date_days = kSystemTimeMaxDays + 1; },
      [](GnssPositionData& m) { m.time_s = kSystemTimeMaxS + 1e-4; },
      [](GnssPositionData& m) { m.time_s = -1e-4; },
      [](GnssPositionData& m) { m.latitude_deg = std::nextafter(90.0, 91.0); },
      [](GnssPositionData& m) { m.latitude_deg = std::nextafter(-90.0, -91.0); },
      [](GnssPositionData& m) { m.longitude_deg = std::nextafter(180.0, 181.0); },
      [](GnssPositionData& m) { m.longitude_deg = std::nextafter(-180.0, -181.0); },
      // canboat's RangeMax 9223372036854.78 m is beyond 2^63 steps, where no raw value is.
      [](GnssPositionData& m) { m.altitude_m = 9223372036854.78; },
      [](GnssPositionData& m) { m.altitude_m = -9223372036854.78; },
      [](GnssPositionData& m) { m.altitude_m = 1e300; },
      [](GnssPositionData& m) { m.gnss_type = 16; },
      [](GnssPositionData& m) { m.method = static_cast<GnssMethod>(16); },
      [](GnssPositionData& m) { m.integrity = 4; },
      [](GnssPositionData& m) { m.satellites = kGnssMaxSatellites + 1; },
      [](GnssPositionData& m) { m.hdop = 327.65; },
      [](GnssPositionData& m) { m.hdop = -327.68; },  // raw -32768: outside canboat's -327.67
      [](GnssPositionData& m) { m.pdop = 327.65; },
      [](GnssPositionData& m) { m.pdop = -327.68; },
      [](GnssPositionData& m) { m.geoidal_separation_m = 21474836.45; },
      [](GnssPositionData& m) { m.geoidal_separation_m = -21474836.48; },
  };
  int i = 0;
  for (const Change change : beyond) EXPECT_EQ(encoded(with(change)), CodecStatus::kOutOfRange) << "case " << i++;
}

TEST(CanGnssPosition, NotFiniteWrongPgnAndSequenceLeaveTheOutputUntouched) {
  using Change = void (*)(GnssPositionData&);
  const Change not_finite[] = {
      [](GnssPositionData& m) { m.time_s = kNaN; },
      [](GnssPositionData& m) { m.latitude_deg = kNaN; },
      [](GnssPositionData& m) { m.longitude_deg = -kInf; },
      [](GnssPositionData& m) { m.altitude_m = kInf; },
      [](GnssPositionData& m) { m.hdop = kNaN; },
      [](GnssPositionData& m) { m.pdop = kInf; },
      [](GnssPositionData& m) { m.geoidal_separation_m = kNaN; },
  };
  std::array<std::uint8_t, kFastPacketMaxBytes> payload{};
  payload[0] = 0xAB;
  std::size_t length = 77;
  FastPacketFrames frames;
  int i = 0;
  for (const Change change : not_finite) {
    EXPECT_EQ(encode_payload(with(change), payload.data(), length), CodecStatus::kNotFinite) << "case " << i;
    EXPECT_EQ(encode(with(change), {}, 0, frames), CodecStatus::kNotFinite) << "case " << i++;
  }
  EXPECT_EQ(encode(known_fix(), {3, kPgnPositionRapid, 0x23, 255}, 0, frames), CodecStatus::kWrongPgn);
  EXPECT_EQ(encode(known_fix(), {3, kPgnGnssPositionData, 0x23, 255}, 8, frames), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode_payload(with([](GnssPositionData& m) { m.satellites = 255; }), payload.data(), length),
            CodecStatus::kOutOfRange);
  EXPECT_EQ(payload[0], 0xAB);
  EXPECT_EQ(length, 77u);
  EXPECT_EQ(frames.count, 0);
}

TEST(CanGnssPosition, NotAvailableAndReservedValuesDecodeToNullopt) {
  std::array<std::uint8_t, kFastPacketMaxBytes> payload{};
  std::size_t length = 0;
  ASSERT_EQ(encode_payload(GnssPositionData{}, payload.data(), length), CodecStatus::kOk);
  ASSERT_EQ(length, 43u);
  // SID 255, date 0xFFFF, time 0xFFFFFFFF, latitude, longitude and altitude 0x7FFF FFFF FFFF FFFF,
  // GPS / no GNSS (0), no integrity checking with the reserved bits 1, SVs 255, HDOP and PDOP
  // 0x7FFF, geoidal separation 0x7FFFFFFF, no reference station.
  const std::array<std::uint8_t, 43> want = {
      0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,              //
      0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F,        //
      0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F,        //
      0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F,        //
      0x00, 0xFC, 0xFF, 0xFF, 0x7F, 0xFF, 0x7F,              //
      0xFF, 0xFF, 0xFF, 0x7F, 0x00};
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(payload[i], want[i]) << "byte " << i;
  GnssPositionData back = known_fix();
  ASSERT_EQ(decode(payload.data(), length, back), CodecStatus::kOk);
  EXPECT_EQ(back.sid, 255);
  EXPECT_FALSE(back.date_days.has_value());
  EXPECT_FALSE(back.time_s.has_value());
  EXPECT_FALSE(back.latitude_deg.has_value());
  EXPECT_FALSE(back.longitude_deg.has_value());
  EXPECT_FALSE(back.altitude_m.has_value());
  EXPECT_EQ(back.method, GnssMethod::kNoGnss);
  EXPECT_FALSE(back.satellites.has_value());
  EXPECT_FALSE(back.hdop.has_value());
  EXPECT_FALSE(back.pdop.has_value());
  EXPECT_FALSE(back.geoidal_separation_m.has_value());
  // Error (max - 1) and reserved (max - 2) are not numbers either; max - 3 is, decoded as it is
  // (beyond the latitude's domain, as 129025's decoder does too).
  for (std::uint8_t top : {0xFE, 0xFD}) {
    std::array<std::uint8_t, 43> raw = want;
    raw[1] = top;   // date
    raw[3] = top;   // time
    raw[7] = top;   // latitude
    raw[15] = top;  // longitude
    raw[23] = top;  // altitude
    raw[33] = top;  // SVs
    raw[34] = top;  // HDOP
    raw[36] = top;  // PDOP
    raw[38] = top;  // geoidal separation
    ASSERT_EQ(decode(raw.data(), raw.size(), back), CodecStatus::kOk);
    EXPECT_FALSE(back.date_days.has_value()) << int{top};
    EXPECT_FALSE(back.time_s.has_value()) << int{top};
    EXPECT_FALSE(back.latitude_deg.has_value()) << int{top};
    EXPECT_FALSE(back.longitude_deg.has_value()) << int{top};
    EXPECT_FALSE(back.altitude_m.has_value()) << int{top};
    EXPECT_FALSE(back.satellites.has_value()) << int{top};
    EXPECT_FALSE(back.hdop.has_value()) << int{top};
    EXPECT_FALSE(back.pdop.has_value()) << int{top};
    EXPECT_FALSE(back.geoidal_separation_m.has_value()) << int{top};
  }
  std::array<std::uint8_t, 43> last = want;
  last[7] = 0xFC;                                        // latitude 0x7FFF FFFF FFFF FFFC
  std::memset(last.data() + 15, 0x00, 7);                // longitude INT64_MIN, 0x8000 0000 0000 0000
  last[22] = 0x80;
  ASSERT_EQ(decode(last.data(), last.size(), back), CodecStatus::kOk);
  expect_near(back.latitude_deg, 9223372036854775804.0 / 1e16, 1e-3);
  expect_near(back.longitude_deg, -9223372036854775808.0 / 1e16, 1e-3);
}

TEST(CanGnssPosition, ShortOrMissingPayloadIsBadLength) {
  GnssPositionData out;
  out.sid = 77;
  EXPECT_EQ(decode(nullptr, 43, out), CodecStatus::kBadLength);
  EXPECT_EQ(decode(kKnownPayload.data(), 42, out), CodecStatus::kBadLength);
  EXPECT_EQ(out.sid, 77);
  EXPECT_FALSE(out.latitude_deg.has_value());
  EXPECT_EQ(decode(kKnownPayload.data(), 43, out), CodecStatus::kOk);
  EXPECT_EQ(out.sid, 5);
}

}  // namespace
}  // namespace usv::can::gnss_test
