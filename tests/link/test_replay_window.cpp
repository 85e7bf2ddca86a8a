// ReplayWindow: the 64-number sliding window of one sender (docs/link.md, "Replay window").
#include <gtest/gtest.h>

#include <cstdint>

#include "link/replay_window.hpp"

namespace usv::link {
namespace window_tests {

using V = ReplayWindow::Verdict;

// check() then accept() when fresh; returns the verdict.
V offer(ReplayWindow& w, std::uint64_t s) {
  const V v = w.check(s);
  if (v == V::kFresh) w.accept(s);
  return v;
}

TEST(ReplayWindow, EmptyWindowTakesAnyNumber) {
  for (std::uint64_t s : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{1} << 40, UINT64_MAX}) {
    ReplayWindow w;
    EXPECT_TRUE(w.empty());
    EXPECT_EQ(offer(w, s), V::kFresh);
    EXPECT_FALSE(w.empty());
    EXPECT_EQ(w.highest(), s);
    EXPECT_EQ(offer(w, s), V::kDuplicate);
  }
}

TEST(ReplayWindow, InOrderNumbersAreFreshOnceEach) {
  ReplayWindow w;
  for (std::uint64_t s = 1000; s < 1200; ++s) {
    ASSERT_EQ(offer(w, s), V::kFresh);
    ASSERT_EQ(w.check(s), V::kDuplicate);
    ASSERT_EQ(w.check(s - 1), s == 1000 ? V::kFresh : V::kDuplicate);
  }
  EXPECT_EQ(w.highest(), 1199u);
  EXPECT_EQ(w.bitmap(), UINT64_MAX);
}

TEST(ReplayWindow, ReorderingWithinTheWindowIsAcceptedOnce) {
  ReplayWindow w;
  ASSERT_EQ(offer(w, 100), V::kFresh);
  // 99 down to 37 (63 below the highest) arrive late, out of order: each fresh once.
  for (std::uint64_t s = 37; s < 100; s += 2) EXPECT_EQ(offer(w, s), V::kFresh) << s;
  for (std::uint64_t s = 38; s < 100; s += 2) EXPECT_EQ(offer(w, s), V::kFresh) << s;
  for (std::uint64_t s = 37; s <= 100; ++s) EXPECT_EQ(w.check(s), V::kDuplicate) << s;
  EXPECT_EQ(w.bitmap(), UINT64_MAX);
  EXPECT_EQ(w.highest(), 100u) << "a late number does not move the window";
}

TEST(ReplayWindow, TheBottomEdgeIsSixtyFourBelowTheHighest) {
  ReplayWindow w;
  ASSERT_EQ(offer(w, 100), V::kFresh);
  EXPECT_EQ(w.check(37), V::kFresh);   // 63 below: inside
  EXPECT_EQ(w.check(36), V::kBelow);   // 64 below: the bottom, refused
  EXPECT_EQ(w.check(0), V::kBelow);
}

TEST(ReplayWindow, GapsStayFreshUntilTheyFallBelow) {
  ReplayWindow w;
  ASSERT_EQ(offer(w, 10), V::kFresh);
  ASSERT_EQ(offer(w, 12), V::kFresh);  // 11 lost, for now
  EXPECT_EQ(w.check(11), V::kFresh);
  ASSERT_EQ(offer(w, 74), V::kFresh);  // 11 is 63 below 74
  EXPECT_EQ(w.check(11), V::kFresh);
  EXPECT_EQ(w.check(12), V::kDuplicate);
  EXPECT_EQ(w.check(10), V::kBelow);
  ASSERT_EQ(offer(w, 75), V::kFresh);
  EXPECT_EQ(w.check(11), V::kBelow);
  EXPECT_EQ(w.check(12), V::kDuplicate);
}

TEST(ReplayWindow, AFarJumpEmptiesTheBitmap) {
  ReplayWindow w;
  for (std::uint64_t s = 1; s <= 10; ++s) ASSERT_EQ(offer(w, s), V::kFresh);
  ASSERT_EQ(offer(w, 10 + 64), V::kFresh);  // exactly the width: nothing before survives
  EXPECT_EQ(w.bitmap(), 1u);
  EXPECT_EQ(w.check(10), V::kBelow);
  EXPECT_EQ(w.check(11), V::kFresh);  // never accepted, 63 below

  // A restarted sender's time-based numbers (a jump of 10^9) are fresh; its old ones are not.
  const std::uint64_t restart = 1'000'000'074;
  ASSERT_EQ(offer(w, restart), V::kFresh);
  EXPECT_EQ(w.highest(), restart);
  EXPECT_EQ(w.check(74), V::kBelow);
  EXPECT_EQ(w.check(restart - 1), V::kFresh);
  EXPECT_EQ(offer(w, restart + 1), V::kFresh);
  EXPECT_EQ(offer(w, restart), V::kDuplicate);
}

TEST(ReplayWindow, WorksAtTheTopOfTheNumberSpace) {
  ReplayWindow w;
  ASSERT_EQ(offer(w, UINT64_MAX - 1), V::kFresh);
  ASSERT_EQ(offer(w, UINT64_MAX), V::kFresh);
  EXPECT_EQ(w.check(UINT64_MAX - 1), V::kDuplicate);
  EXPECT_EQ(w.check(UINT64_MAX - 63), V::kFresh);
  EXPECT_EQ(w.check(UINT64_MAX - 64), V::kBelow);
}

TEST(ReplayWindow, ResetForgetsEverything) {
  ReplayWindow w;
  ASSERT_EQ(offer(w, 5), V::kFresh);
  w.reset();
  EXPECT_TRUE(w.empty());
  EXPECT_EQ(w.check(5), V::kFresh);
}

}  // namespace window_tests
}  // namespace usv::link
