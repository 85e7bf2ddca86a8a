// setup_realtime: never fatal, reports each step whether or not it is permitted (the test runs
// as root in CI and unprivileged elsewhere, so only the structure is asserted). The process's
// scheduling, affinity and memory locking are restored afterwards.
#include <gtest/gtest.h>

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "hal/realtime.hpp"

namespace usv::hal {
namespace {

class RealtimeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    policy_ = sched_getscheduler(0);
    sched_getparam(0, &param_);
    CPU_ZERO(&affinity_);
    sched_getaffinity(0, sizeof(affinity_), &affinity_);
  }
  void TearDown() override {
    sched_setscheduler(0, policy_, &param_);
    sched_setaffinity(0, sizeof(affinity_), &affinity_);
    munlockall();
  }

 private:
  int policy_ = SCHED_OTHER;
  sched_param param_{};
  cpu_set_t affinity_{};
};

void expect_consistent(const RealtimeReport& report) {
  ASSERT_EQ(report.count, 4);
  EXPECT_STREQ(report.steps[0].step, "mlockall");
  EXPECT_STREQ(report.steps[1].step, "sched_setscheduler");
  EXPECT_STREQ(report.steps[2].step, "sched_setaffinity");
  EXPECT_STREQ(report.steps[3].step, "stack prefault");
  for (const RealtimeStepResult& step : report.steps) {
    if (!step.attempted) {
      EXPECT_FALSE(step.ok) << step.step;
      EXPECT_EQ(step.error_number, 0) << step.step;
    } else if (step.ok) {
      EXPECT_EQ(step.error_number, 0) << step.step;
    } else {
      EXPECT_NE(step.error_number, 0) << step.step;
    }
  }
}

std::string printed(const RealtimeReport& report) {
  std::FILE* file = std::tmpfile();
  if (file == nullptr) return "<no tmpfile>";
  print_realtime_report(report, file);
  std::rewind(file);
  std::string text;
  char buffer[256];
  while (std::fgets(buffer, sizeof(buffer), file) != nullptr) text += buffer;
  std::fclose(file);
  return text;
}

TEST_F(RealtimeTest, AllStepsAttemptedAndReported) {
  RealtimeOptions options;
  options.fifo_priority = 1;
  options.cpu = 0;
  const RealtimeReport report = setup_realtime(options);
  expect_consistent(report);
  for (const RealtimeStepResult& step : report.steps) EXPECT_TRUE(step.attempted) << step.step;
  EXPECT_TRUE(report.steps[3].ok);  // touching our own stack needs no privilege
  // One printed line per failed step, none for the others.
  int failed = 0;
  for (const RealtimeStepResult& step : report.steps) failed += step.ok ? 0 : 1;
  const std::string text = printed(report);
  int lines = 0;
  for (char c : text) lines += c == '\n' ? 1 : 0;
  EXPECT_EQ(lines, failed) << text;
}

TEST_F(RealtimeTest, DefaultsSkipSchedulingAndAffinity) {
  const RealtimeReport report = setup_realtime(RealtimeOptions{});
  expect_consistent(report);
  EXPECT_TRUE(report.steps[0].attempted);
  EXPECT_FALSE(report.steps[1].attempted);
  EXPECT_FALSE(report.steps[2].attempted);
  EXPECT_TRUE(report.steps[3].attempted);
}

TEST_F(RealtimeTest, NothingRequestedNothingDone) {
  RealtimeOptions options;
  options.lock_memory = false;
  options.prefault_stack_bytes = 0;
  const RealtimeReport report = setup_realtime(options);
  expect_consistent(report);
  for (const RealtimeStepResult& step : report.steps) EXPECT_FALSE(step.attempted) << step.step;
  EXPECT_EQ(printed(report), "");
}

TEST_F(RealtimeTest, BadArgumentsAreRecordedNotFatal) {
  RealtimeOptions options;
  options.lock_memory = false;
  options.fifo_priority = 1000;
  options.cpu = 1 << 20;
  options.prefault_stack_bytes = static_cast<std::size_t>(1) << 40;  // capped, not obeyed
  const RealtimeReport report = setup_realtime(options);
  expect_consistent(report);
  EXPECT_FALSE(report.steps[1].ok);
  EXPECT_EQ(report.steps[1].error_number, EINVAL);
  EXPECT_FALSE(report.steps[2].ok);
  EXPECT_EQ(report.steps[2].error_number, EINVAL);
  EXPECT_TRUE(report.steps[3].ok);
  const std::string text = printed(report);
  EXPECT_NE(text.find("usv-fw: sched_setscheduler failed (" + std::string(std::strerror(EINVAL)) +
                      "); continuing without it\n"),
            std::string::npos)
      << text;
}

TEST(RealtimeReport, PrintsOneLinePerRefusedStep) {
  RealtimeReport report;
  report.count = 4;
  report.steps[0] = {"mlockall", true, false, EPERM};
  report.steps[1] = {"sched_setscheduler", true, true, 0};
  report.steps[2] = {"sched_setaffinity", false, false, 0};
  report.steps[3] = {"stack prefault", true, true, 0};
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  print_realtime_report(report, file, "usv-fw");
  print_realtime_report(report, nullptr);  // no stream: nothing, no crash
  std::rewind(file);
  char line[256] = {};
  ASSERT_NE(std::fgets(line, sizeof(line), file), nullptr);
  EXPECT_STREQ(line, ("usv-fw: mlockall not permitted (" + std::string(std::strerror(EPERM)) +
                      "); continuing without it\n")
                         .c_str());
  EXPECT_EQ(std::fgets(line, sizeof(line), file), nullptr);
  std::fclose(file);
}

}  // namespace
}  // namespace usv::hal
