// Zero heap allocation in encode, decode and reassembly (the firmware's hot path).
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "can/can.hpp"
#include "trajectory_fixture.hpp"

namespace usv::can {
namespace {

TEST(CanAlloc, EncodeDecodeAndReassemblyDoNotAllocate) {
  const LeaderTrajectory trajectory = test::make_trajectory(11);  // built before counting
  FastPacketReassembler reassembler;
  FastPacketFrames frames;
  hal::CanFrame f;
  std::uint64_t checksum = 0;

  usv::test::AllocationCounter counter;
  for (int k = 0; k < 200; ++k) {
    const double v = 0.001 * k;
    PositionRapid pos{45.0 + v, 7.0 - v};
    PositionRapid pos_back;
    ASSERT_EQ(encode(pos, {2, 0, 1, 255}, f), CodecStatus::kOk);
    ASSERT_EQ(decode(f.data.data(), f.length, pos_back), CodecStatus::kOk);
    Attitude att{static_cast<std::uint8_t>(k), v, -v, v}, att_back;
    ASSERT_EQ(encode(att, {3, 0, 1, 255}, f), CodecStatus::kOk);
    ASSERT_EQ(decode(f.data.data(), f.length, att_back), CodecStatus::kOk);
    RateOfTurn rot{0, v}, rot_back;
    ASSERT_EQ(encode(rot, {2, 0, 1, 255}, f), CodecStatus::kOk);
    ASSERT_EQ(decode(f.data.data(), f.length, rot_back), CodecStatus::kOk);
    RollRate rr{0, -v}, rr_back;
    ASSERT_EQ(encode(rr, {2, 0, 1, 255}, f), CodecStatus::kOk);
    ASSERT_EQ(decode(f.data.data(), f.length, rr_back), CodecStatus::kOk);
    ForceCommand fc{static_cast<std::uint8_t>(k), 10.0 + v, v, -v}, fc_back;
    ASSERT_EQ(encode(fc, {2, 0, 1, 255}, f), CodecStatus::kOk);
    ASSERT_EQ(decode(f.data.data(), f.length, fc_back), CodecStatus::kOk);
    RudderOrder ro{0, 0, v, v}, ro_back;
    ASSERT_EQ(encode(ro, {2, 0, 1, 255}, f), CodecStatus::kOk);
    ASSERT_EQ(decode(f.data.data(), f.length, ro_back), CodecStatus::kOk);
    ThrusterControl tc, tc_back;
    tc.speed_percent = 50.0;
    ASSERT_EQ(encode(tc, {2, 0, 1, 255}, f), CodecStatus::kOk);
    ASSERT_EQ(decode(f.data.data(), f.length, tc_back), CodecStatus::kOk);
    ControllerStatus cs, cs_back;
    cs.step_time_s = v;
    ASSERT_EQ(encode(cs, {6, 0, 1, 255}, f), CodecStatus::kOk);
    ASSERT_EQ(decode(f.data.data(), f.length, cs_back), CodecStatus::kOk);
    VesselHeading hd{0, 1.0 + v, v, -v, kHeadingReferenceMagnetic}, hd_back;
    ASSERT_EQ(encode(hd, {2, 0, 1, 255}, f), CodecStatus::kOk);
    ASSERT_EQ(decode(f.data.data(), f.length, hd_back), CodecStatus::kOk);
    CogSogRapid cog{0, kHeadingReferenceTrue, 2.0 + v, v}, cog_back;
    ASSERT_EQ(encode(cog, {2, 0, 1, 255}, f), CodecStatus::kOk);
    ASSERT_EQ(decode(f.data.data(), f.length, cog_back), CodecStatus::kOk);
    Speed spd{0, v, v, kWaterReferencePaddleWheel}, spd_back;
    ASSERT_EQ(encode(spd, {2, 0, 1, 255}, f), CodecStatus::kOk);
    ASSERT_EQ(decode(f.data.data(), f.length, spd_back), CodecStatus::kOk);

    FastPacketReassembler::Completed done{};
    const auto seq = static_cast<std::uint8_t>(k % 8);
    SpeedComponents sc{v, -v, v, -v, std::nullopt, std::nullopt}, sc_back;
    ASSERT_EQ(encode(sc, {2, 0, 1, 255}, seq, frames), CodecStatus::kOk);
    for (int i = 0; i < frames.count; ++i) {
      if (reassembler.push(frames.frames[i], k * 1000000, done) == CodecStatus::kOk) {
        ASSERT_EQ(decode(done.payload, done.length, sc_back), CodecStatus::kOk);
      }
    }
    GnssPositionData gnss, gnss_back;
    gnss.latitude_deg = 60.0 + v;
    gnss.longitude_deg = 25.0 - v;
    gnss.altitude_m = v;
    ASSERT_EQ(encode(gnss, {3, 0, 1, 255}, seq, frames), CodecStatus::kOk);
    for (int i = 0; i < frames.count; ++i) {
      if (reassembler.push(frames.frames[i], k * 1000000, done) == CodecStatus::kOk) {
        ASSERT_EQ(decode(done.payload, done.length, gnss_back), CodecStatus::kOk);
      }
    }
    ASSERT_EQ(encode(trajectory, {3, 0, 1, 255}, seq, frames), CodecStatus::kOk);
    LeaderTrajectory traj_back;
    for (int i = 0; i < frames.count; ++i) {
      if (reassembler.push(frames.frames[i], k * 1000000, done) == CodecStatus::kOk) {
        ASSERT_EQ(decode(done.payload, done.length, traj_back), CodecStatus::kOk);
        checksum += traj_back.count;
      }
    }
    checksum += f.data[3];
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(reassembler.counters().completed, 600u);
  EXPECT_GT(checksum, 0u);
}

}  // namespace
}  // namespace usv::can
