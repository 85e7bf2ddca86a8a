// The enumerations that go on the wire in the controller status frame (docs/can.md) keep their
// values: pinned here at compile time, and checked against the value tables of hal/can/usv.dbc,
// which external tools decode with (each name is the CamelCase of the enumerator's to_string).
#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "can/status_messages.hpp"
#include "qp/qp_types.hpp"

namespace usv {
namespace {

static_assert(static_cast<int>(can::ControllerMode::kStartup) == 0 && static_cast<int>(can::ControllerMode::kTracking) == 1 &&
              static_cast<int>(can::ControllerMode::kFailsafe) == 2 && static_cast<int>(can::ControllerMode::kStopped) == 3);
static_assert(static_cast<int>(can::FailsafeReason::kNone) == 0 && static_cast<int>(can::FailsafeReason::kPositionStale) == 1 &&
              static_cast<int>(can::FailsafeReason::kAttitudeStale) == 2 &&
              static_cast<int>(can::FailsafeReason::kRateOfTurnStale) == 3 &&
              static_cast<int>(can::FailsafeReason::kSpeedStale) == 4 &&
              static_cast<int>(can::FailsafeReason::kRollRateStale) == 5 &&
              static_cast<int>(can::FailsafeReason::kSensorNotFinite) == 6 &&
              static_cast<int>(can::FailsafeReason::kSensorOutOfRange) == 7 &&
              static_cast<int>(can::FailsafeReason::kLeaderStale) == 8 &&
              static_cast<int>(can::FailsafeReason::kLeaderInvalid) == 9 &&
              static_cast<int>(can::FailsafeReason::kBusDown) == 10 &&
              static_cast<int>(can::FailsafeReason::kEstimatorUninitialized) == 11 &&
              static_cast<int>(can::FailsafeReason::kPositionUncertain) == 12 && can::kFailsafeReasonCount == 13);
static_assert(static_cast<int>(qp::QpStatus::kOptimal) == 0 && static_cast<int>(qp::QpStatus::kInfeasible) == 1 &&
              static_cast<int>(qp::QpStatus::kIterationLimit) == 2 && static_cast<int>(qp::QpStatus::kNotConvex) == 3 &&
              static_cast<int>(qp::QpStatus::kInvalid) == 4 && static_cast<int>(qp::QpStatus::kIllConditioned) == 5);

/// "rate_of_turn_stale" -> "RateOfTurnStale".
std::string camel(const char* snake) {
  std::string out;
  bool up = true;
  for (const char* c = snake; *c != '\0'; ++c) {
    if (*c == '_') {
      up = true;
      continue;
    }
    out += up ? static_cast<char>(std::toupper(static_cast<unsigned char>(*c))) : *c;
    up = false;
  }
  return out;
}

/// The value table of `signal` of the controller status message in usv.dbc.
std::map<int, std::string> dbc_values(const std::string& signal) {
  std::ifstream in(USV_DBC_FILE);
  std::string line;
  std::map<int, std::string> out;
  const std::string head = "VAL_ 2566853374 " + signal + " ";
  while (std::getline(in, line)) {
    if (line.rfind(head, 0) != 0) continue;
    std::istringstream fields(line.substr(head.size()));
    int value = 0;
    std::string name;
    while (fields >> value >> name) out[value] = name.substr(1, name.size() - 2);  // strip quotes
  }
  return out;
}

template <class Enum>
void expect_table(const std::string& signal, int count) {
  const std::map<int, std::string> table = dbc_values(signal);
  ASSERT_EQ(static_cast<int>(table.size()), count) << signal << " in " << USV_DBC_FILE;
  for (int v = 0; v < count; ++v) {
    ASSERT_EQ(table.count(v), 1u) << signal << " " << v;
    EXPECT_EQ(table.at(v), camel(to_string(static_cast<Enum>(v)))) << signal << " " << v;
  }
}

TEST(WireValues, ControllerStatusEnumerationsMatchTheDbcValueTables) {
  using can::to_string;
  using qp::to_string;
  expect_table<can::ControllerMode>("Mode", 4);
  expect_table<can::FailsafeReason>("FailsafeReason", can::kFailsafeReasonCount);
  expect_table<qp::QpStatus>("SolverStatus", 6);
}

}  // namespace
}  // namespace usv
