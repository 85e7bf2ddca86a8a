#pragma once
// Helpers shared by the codec tests: frames from hex, optional comparison.
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <optional>

#include "hal/can_frame.hpp"

namespace usv::can::test {

inline hal::CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  hal::CanFrame f;
  f.id = id;
  for (std::uint8_t b : bytes) f.data[f.length++] = b;
  return f;
}

inline void expect_near(const std::optional<double>& got, double want, double tol) {
  ASSERT_TRUE(got.has_value());
  EXPECT_NEAR(*got, want, tol);
}

}  // namespace usv::can::test
