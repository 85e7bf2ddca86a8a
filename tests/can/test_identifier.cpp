// Identifier packing (PDU1 / PDU2) against the ids of can-notes.md.
#include <gtest/gtest.h>

#include "can/identifier.hpp"
#include "can/pgn.hpp"

namespace usv::can {
namespace {

TEST(CanIdentifier, PacksTheExamplesOfCanNotes) {
  EXPECT_EQ(pack_identifier({2, kPgnPositionRapid, 0x23, 255}), 0x09F80123u);
  EXPECT_EQ(pack_identifier({3, kPgnAttitude, 0x23, 255}), 0x0DF11923u);
  EXPECT_EQ(pack_identifier({2, kPgnRateOfTurn, 0x23, 255}), 0x09F11323u);
  EXPECT_EQ(pack_identifier({2, kPgnSpeedComponents, 0x23, 255}), 0x09FE1223u);
  EXPECT_EQ(pack_identifier({2, kPgnRudder, 0x23, 255}), 0x09F10D23u);
}

TEST(CanIdentifier, Pdu2IgnoresDestinationAndRoundTrips) {
  const std::uint32_t id = pack_identifier({3, kPgnAttitude, 0x23, 0x10});
  EXPECT_EQ(id, 0x0DF11923u);
  const Identifier back = unpack_identifier(id);
  EXPECT_EQ(back.priority, 3);
  EXPECT_EQ(back.pgn, kPgnAttitude);
  EXPECT_EQ(back.source, 0x23);
  EXPECT_EQ(back.destination, kAddressGlobal);
}

TEST(CanIdentifier, Pdu1CarriesDestinationInPs) {
  // ISO request 59904 (0xEA00) from 0x23 to 0x45, priority 6.
  const std::uint32_t id = pack_identifier({6, 59904, 0x23, 0x45});
  EXPECT_EQ(id, 0x18EA4523u);
  const Identifier back = unpack_identifier(id);
  EXPECT_EQ(back.pgn, 59904u);
  EXPECT_EQ(back.destination, 0x45);
  EXPECT_EQ(back.source, 0x23);
  EXPECT_EQ(back.priority, 6);
  // Address claim to global; a PDU1 PGN given with a non-zero low byte loses it.
  EXPECT_EQ(pack_identifier({6, 60928 | 0x12, 0x23, 255}), 0x18EEFF23u);
  EXPECT_TRUE(is_pdu1(59904));
  EXPECT_FALSE(is_pdu1(kPgnRudder));
}

TEST(CanIdentifier, ProprietaryPgnsAndTransport) {
  EXPECT_EQ(pack_identifier({2, kPgnForceCommand, 0x23, 255}), 0x08FF1123u);
  EXPECT_EQ(unpack_identifier(pack_identifier({3, kPgnLeaderTrajectory, 0x30, 255})).pgn, kPgnLeaderTrajectory);
  EXPECT_TRUE(is_fast_packet(kPgnSpeedComponents));
  EXPECT_TRUE(is_fast_packet(kPgnLeaderTrajectory));
  for (std::uint32_t pgn : {kPgnPositionRapid, kPgnAttitude, kPgnRateOfTurn, kPgnRudder, kPgnThrusterControl,
                            kPgnRollRate, kPgnForceCommand, kPgnControllerStatus}) {
    EXPECT_FALSE(is_fast_packet(pgn)) << pgn;
  }
  EXPECT_EQ(kProprietaryHeader & 0xFF, 0xFC);
  EXPECT_EQ(kProprietaryHeader >> 8, 0x9F);
  EXPECT_EQ(default_priority(kPgnAttitude), 3);
  EXPECT_EQ(default_priority(kPgnForceCommand), 2);
  EXPECT_EQ(default_priority(kPgnControllerStatus), 6);
  EXPECT_EQ(default_priority(kPgnLeaderTrajectory), 3);
}

// Issue 16: 2046 (FE 9F) is the 11-bit field's "error" value, which canboat reports as "Out Of
// Range". The code must be a value (below the top three raw values 2045..2047) and not one of
// canboat's assigned manufacturers (MANUFACTURER_CODE ends at 1863).
TEST(CanIdentifier, ManufacturerCodeIsAValueNoManufacturerHolds) {
  const unsigned code = kProprietaryHeader & 0x7FFu;
  EXPECT_EQ(code, kManufacturerCode);
  EXPECT_EQ(code, 2044u);
  EXPECT_LE(code, 0x7FFu - 3u);  // 2047 not available, 2046 error, 2045 reserved
  EXPECT_GT(code, 1863u);
  EXPECT_EQ((kProprietaryHeader >> 11) & 0x3u, 0x3u);  // reserved bits 1
  EXPECT_EQ(kProprietaryHeader >> 13, 4u);            // marine industry
  EXPECT_EQ(kProprietaryHeader, 0x9FFCu);
}

TEST(CanIdentifier, PriorityIsMaskedToThreeBits) {
  EXPECT_EQ(unpack_identifier(pack_identifier({9, kPgnAttitude, 1, 255})).priority, 1);
  EXPECT_EQ(pack_identifier({7, kPgnAttitude, 1, 255}) >> 29, 0u);
}

}  // namespace
}  // namespace usv::can
