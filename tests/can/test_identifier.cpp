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
  // 127250 = 0x1F112, 129026 = 0x1F802, 128259 = 0x1F503, 129029 = 0x1F805 (all PDU2).
  EXPECT_EQ(pack_identifier({2, kPgnVesselHeading, 0x23, 255}), 0x09F11223u);
  EXPECT_EQ(pack_identifier({2, kPgnCogSogRapid, 0x23, 255}), 0x09F80223u);
  EXPECT_EQ(pack_identifier({2, kPgnSpeedWater, 0x23, 255}), 0x09F50323u);
  EXPECT_EQ(pack_identifier({3, kPgnGnssPositionData, 0x23, 255}), 0x0DF80523u);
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
  EXPECT_TRUE(is_fast_packet(kPgnGnssPositionData));
  for (std::uint32_t pgn : {kPgnPositionRapid, kPgnAttitude, kPgnRateOfTurn, kPgnRudder, kPgnThrusterControl,
                            kPgnRollRate, kPgnForceCommand, kPgnControllerStatus, kPgnVesselHeading,
                            kPgnCogSogRapid, kPgnSpeedWater, kPgnSystemTime}) {
    EXPECT_FALSE(is_fast_packet(pgn)) << pgn;
  }
  EXPECT_EQ(kProprietaryHeader & 0xFF, 0xFC);
  EXPECT_EQ(kProprietaryHeader >> 8, 0x9F);
  EXPECT_EQ(default_priority(kPgnAttitude), 3);
  EXPECT_EQ(default_priority(kPgnForceCommand), 2);
  EXPECT_EQ(default_priority(kPgnControllerStatus), 6);
  EXPECT_EQ(default_priority(kPgnLeaderTrajectory), 3);
  // canboat.json's "Priority" of the navigation PGNs.
  EXPECT_EQ(default_priority(kPgnVesselHeading), 2);
  EXPECT_EQ(default_priority(kPgnCogSogRapid), 2);
  EXPECT_EQ(default_priority(kPgnSpeedWater), 2);
  EXPECT_EQ(default_priority(kPgnGnssPositionData), 3);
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
