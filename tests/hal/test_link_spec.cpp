// parse_link_spec: the --link SPEC text of docs/link.md, good specs to their impairment and bad
// ones to a one-line error that names the key and the value.
#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "hal/link_impairment.hpp"
#include "hal/link_spec.hpp"

namespace usv::hal::link_spec_test {
namespace {

LinkImpairment parse_ok(const std::string& spec) {
  std::string error;
  const std::optional<LinkImpairment> parsed = parse_link_spec(spec, error);
  EXPECT_TRUE(parsed.has_value()) << spec << ": " << error;
  if (!parsed) return {};
  EXPECT_TRUE(link_impairment_valid(*parsed)) << spec;
  return *parsed;
}

TEST(LinkSpec, IdealIsNoImpairment) {
  for (const char* spec : {"ideal", "  ideal "}) {
    const LinkImpairment s = parse_ok(spec);
    EXPECT_EQ(s.delay_s, 0.0);
    EXPECT_EQ(s.jitter_s, 0.0);
    EXPECT_EQ(s.loss_probability, 0.0);
    EXPECT_EQ(s.burst.p_good_to_bad, 0.0);
    EXPECT_EQ(s.duplicate_probability, 0.0);
    EXPECT_EQ(s.reorder_probability, 0.0);
    EXPECT_EQ(s.corrupt_probability, 0.0);
    EXPECT_EQ(s.blackout_count, 0U);
  }
}

TEST(LinkSpec, EveryKeyOfTheFullExample) {
  const LinkImpairment s =
      parse_ok("delay=0.1,jitter=0.02,loss=0.1,burst=5,dup=0.01,reorder=0.01,corrupt=0.001");
  EXPECT_DOUBLE_EQ(s.delay_s, 0.1);
  EXPECT_DOUBLE_EQ(s.jitter_s, 0.02);
  EXPECT_DOUBLE_EQ(s.duplicate_probability, 0.01);
  EXPECT_DOUBLE_EQ(s.reorder_probability, 0.01);
  EXPECT_DOUBLE_EQ(s.corrupt_probability, 0.001);
  // With burst, the loss is the chain's mean loss and there is no independent loss.
  EXPECT_EQ(s.loss_probability, 0.0);
  const GilbertElliott chain = *gilbert_elliott_from(0.1, 5.0);
  EXPECT_DOUBLE_EQ(s.burst.p_good_to_bad, chain.p_good_to_bad);
  EXPECT_DOUBLE_EQ(s.burst.p_bad_to_good, 0.2);
  EXPECT_EQ(s.burst.loss_bad, 1.0);
  EXPECT_NEAR(gilbert_elliott_mean_loss(s.burst), 0.1, 1e-12);
}

TEST(LinkSpec, WithoutBurstTheLossIsIndependentAndKeysAreOptional) {
  LinkImpairment s = parse_ok("loss=0.3");
  EXPECT_DOUBLE_EQ(s.loss_probability, 0.3);
  EXPECT_EQ(s.burst.p_good_to_bad, 0.0);
  EXPECT_EQ(s.delay_s, 0.0);
  s = parse_ok(" delay = 0.25 , corrupt=1 ");  // spaces around items, keys and values
  EXPECT_DOUBLE_EQ(s.delay_s, 0.25);
  EXPECT_EQ(s.corrupt_probability, 1.0);
  s = parse_ok("delay=10,loss=0,jitter=0,dup=1");  // the bounds themselves are in range
  EXPECT_EQ(s.delay_s, 10.0);
  s = parse_ok("loss=0.5,burst=1");  // the largest loss bursts of one datagram can have
  EXPECT_DOUBLE_EQ(s.burst.p_good_to_bad, 1.0);
  s = parse_ok("loss=0.2,burst=1000");
  EXPECT_DOUBLE_EQ(s.burst.p_bad_to_good, 0.001);
}

TEST(LinkSpec, BlackoutWindows) {
  const LinkImpairment s = parse_ok("blackout=20:25,delay=0.1,blackout=40.5:41");
  ASSERT_EQ(s.blackout_count, 2U);
  EXPECT_EQ(s.blackouts[0].start_s, 20.0);
  EXPECT_EQ(s.blackouts[0].end_s, 25.0);
  EXPECT_EQ(s.blackouts[1].start_s, 40.5);
  EXPECT_EQ(s.blackouts[1].end_s, 41.0);
}

struct BadSpec {
  const char* spec;
  const char* message;  // the error must contain this
};

class LinkSpecErrors : public ::testing::TestWithParam<BadSpec> {};

TEST_P(LinkSpecErrors, AreOneLineAndNameTheKeyAndValue) {
  const BadSpec bad = GetParam();
  std::string error;
  EXPECT_FALSE(parse_link_spec(bad.spec, error).has_value()) << bad.spec;
  EXPECT_NE(error.find(bad.message), std::string::npos) << "spec '" << bad.spec << "' gave: " << error;
  EXPECT_EQ(error.rfind("link spec: ", 0), 0U) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  for (const char c : error) EXPECT_TRUE(c >= 0x20 && c < 0x7F) << "unprintable byte in: " << error;
}

INSTANTIATE_TEST_SUITE_P(
    Specs, LinkSpecErrors,
    ::testing::Values(
        BadSpec{"", "empty"}, BadSpec{"   ", "empty"},
        BadSpec{"delay=11", "delay=11 is out of range [0, 10] s"},
        BadSpec{"delay=-0.1", "delay=-0.1 is out of range [0, 10] s"},
        BadSpec{"jitter=10.5", "jitter=10.5 is out of range [0, 10] s"},
        BadSpec{"delay=abc", "delay=abc is not a number"},
        BadSpec{"delay=0.1s", "delay=0.1s is not a number"},
        BadSpec{"delay=nan", "delay=nan is not a number"},
        BadSpec{"delay=inf", "delay=inf is not a number"},
        BadSpec{"loss=1.5", "loss=1.5 is out of range [0, 1]"},
        BadSpec{"loss=-0.01", "loss=-0.01 is out of range [0, 1]"},
        BadSpec{"dup=2", "dup=2 is out of range [0, 1]"},
        BadSpec{"reorder=1.01", "reorder=1.01 is out of range [0, 1]"},
        BadSpec{"corrupt=x", "corrupt=x is not a number"},
        BadSpec{"loss=0.1,burst=0.5", "burst=0.5 is out of range [1, 1000] datagrams"},
        BadSpec{"loss=0.1,burst=1001", "burst=1001 is out of range [1, 1000] datagrams"},
        BadSpec{"burst=5", "burst=5 without loss"},
        BadSpec{"loss=0.9,burst=1", "loss=0.9 with burst=1 is not possible"},
        BadSpec{"loss=1,burst=5", "loss=1 with burst=5 is not possible"},
        BadSpec{"foo=1", "unknown key 'foo'"},
        BadSpec{"Delay=1", "unknown key 'Delay'"},
        BadSpec{"delay", "'delay' needs a value"},
        BadSpec{"delay=", "'delay' needs a value"},
        BadSpec{"delay=0.1,delay=0.2", "'delay' given twice"},
        BadSpec{"delay=0.1,,loss=0.1", "empty item"},
        BadSpec{"delay=0.1,", "empty item"},
        BadSpec{"ideal,delay=0.1", "'ideal' is the whole spec"},
        BadSpec{"blackout=5", "blackout=5 is not START:END"},
        BadSpec{"blackout=5:x", "blackout=5:x is not START:END"},
        BadSpec{"blackout=5:3", "blackout=5:3: END must be after START"},
        BadSpec{"blackout=-1:3", "blackout=-1:3 is out of range"},
        BadSpec{"blackout=1:2,blackout=3:4,blackout=5:6,blackout=7:8,blackout=9:10",
                "more than 4 blackout windows"},
        BadSpec{"delay=\n1", "delay=\\x0A1 is not a number"},
        BadSpec{"k\x01y=1", "unknown key 'k\\x01y'"}));

TEST(LinkSpec, LongValuesAreCutInTheMessage) {
  std::string error;
  const std::string spec = "delay=" + std::string(200, '9');
  EXPECT_FALSE(parse_link_spec(spec, error).has_value());
  EXPECT_LT(error.size(), 120U) << error;
  EXPECT_NE(error.find("..."), std::string::npos) << error;
}

}  // namespace
}  // namespace usv::hal::link_spec_test
