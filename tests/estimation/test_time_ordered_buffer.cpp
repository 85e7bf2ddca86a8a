// TimeOrderedBuffer: items come out in time order whatever order they went in (stable for equal
// times), a full buffer refuses and changes nothing, and the ring wraps.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "estimation/time_ordered_buffer.hpp"

namespace usv::est {
namespace {

struct Item {
  double time_s = 0.0;
  int id = 0;
};

TEST(TimeOrderedBuffer, PopsInTimeOrderAndKeepsArrivalOrderForEqualTimes) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> coarse_time(0, 20);  // many equal times
  std::uniform_int_distribution<int> burst(1, 7);
  TimeOrderedBuffer<Item, 16> buffer;
  std::vector<Item> reference;  // what the buffer must hold, in order
  int next_id = 0;
  for (int round = 0; round < 5000; ++round) {
    const int n = burst(rng);
    for (int i = 0; i < n; ++i) {
      const Item item{0.5 * coarse_time(rng), next_id++};
      const bool inserted = buffer.insert(item);
      ASSERT_EQ(inserted, reference.size() < 16u);
      if (inserted) {
        // stable: after every item of a time <= its own
        const auto at = std::upper_bound(reference.begin(), reference.end(), item,
                                         [](const Item& a, const Item& b) { return a.time_s < b.time_s; });
        reference.insert(at, item);
      }
    }
    ASSERT_EQ(buffer.size(), static_cast<int>(reference.size()));
    for (int i = 0; i < buffer.size(); ++i) ASSERT_EQ(buffer[i].id, reference[static_cast<std::size_t>(i)].id);
    const int pops = burst(rng);
    for (int i = 0; i < pops && !buffer.empty(); ++i) {
      ASSERT_EQ(buffer.front().id, reference.front().id);
      buffer.pop_front();
      reference.erase(reference.begin());
    }
  }
}

TEST(TimeOrderedBuffer, FullBufferRefusesAndKeepsItsItems) {
  TimeOrderedBuffer<Item, 3> buffer;
  EXPECT_TRUE(buffer.insert({3.0, 1}));
  EXPECT_TRUE(buffer.insert({1.0, 2}));
  EXPECT_TRUE(buffer.insert({2.0, 3}));
  EXPECT_TRUE(buffer.full());
  EXPECT_FALSE(buffer.insert({0.0, 4}));
  EXPECT_EQ(buffer.size(), 3);
  EXPECT_EQ(buffer[0].id, 2);
  EXPECT_EQ(buffer[1].id, 3);
  EXPECT_EQ(buffer[2].id, 1);
  buffer.clear();
  EXPECT_TRUE(buffer.empty());
  EXPECT_EQ((TimeOrderedBuffer<Item, 3>::capacity()), 3);
}

}  // namespace
}  // namespace usv::est
