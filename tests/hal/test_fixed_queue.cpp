// FixedQueue: FIFO order, refusal when full or empty, wrap-around of the ring.
#include <gtest/gtest.h>

#include "hal/fixed_queue.hpp"

namespace usv::hal {
namespace {

TEST(FixedQueue, StartsEmpty) {
  FixedQueue<int, 4> queue;
  EXPECT_TRUE(queue.empty());
  EXPECT_EQ(queue.size(), 0U);
  EXPECT_EQ(queue.capacity(), 4U);
  EXPECT_EQ(queue.front(), nullptr);
  EXPECT_EQ(queue.back(), nullptr);
  int value = 42;
  EXPECT_FALSE(queue.pop(value));
  EXPECT_EQ(value, 42);  // untouched on failure
}

TEST(FixedQueue, RefusesWhenFull) {
  FixedQueue<int, 3> queue;
  EXPECT_TRUE(queue.push(1));
  EXPECT_TRUE(queue.push(2));
  EXPECT_TRUE(queue.push(3));
  EXPECT_TRUE(queue.full());
  EXPECT_FALSE(queue.push(4));
  EXPECT_EQ(queue.size(), 3U);
  ASSERT_NE(queue.front(), nullptr);
  EXPECT_EQ(*queue.front(), 1);
  EXPECT_EQ(*queue.back(), 3);
}

TEST(FixedQueue, KeepsOrderAcrossWrapAround) {
  FixedQueue<int, 4> queue;
  int expected = 0;
  int next = 0;
  // Push three, pop two, many times: head and tail both wrap repeatedly.
  for (int round = 0; round < 50; ++round) {
    for (int i = 0; i < 3 && !queue.full(); ++i) ASSERT_TRUE(queue.push(next++));
    for (int i = 0; i < 2; ++i) {
      int value = -1;
      ASSERT_TRUE(queue.pop(value));
      EXPECT_EQ(value, expected++);
    }
  }
  for (std::size_t i = 0; i < queue.size(); ++i) {
    ASSERT_NE(queue.at(i), nullptr);
    EXPECT_EQ(*queue.at(i), expected + static_cast<int>(i));
  }
  EXPECT_EQ(queue.at(queue.size()), nullptr);
  int value = -1;
  while (queue.pop(value)) EXPECT_EQ(value, expected++);
  EXPECT_EQ(expected, next);
  EXPECT_TRUE(queue.empty());
}

TEST(FixedQueue, ClearEmptiesAndAllowsReuse) {
  FixedQueue<int, 2> queue;
  queue.push(1);
  queue.push(2);
  queue.clear();
  EXPECT_TRUE(queue.empty());
  EXPECT_TRUE(queue.push(7));
  EXPECT_EQ(*queue.front(), 7);
}

TEST(FixedQueue, FrontIsMutable) {
  FixedQueue<int, 2> queue;
  queue.push(1);
  *queue.front() = 5;
  int value = 0;
  ASSERT_TRUE(queue.pop(value));
  EXPECT_EQ(value, 5);
}

}  // namespace
}  // namespace usv::hal
