// The one expected-failure type: a value or a Failure with its reply status and reason.
#include <gtest/gtest.h>

#include "agdds/dds/request_reply.hpp"
#include "agdds/expected/expected.hpp"

namespace agdds {
namespace {

Expected<int> half(int x) {
  if (x % 2) return Failure::invalid_argument(std::to_string(x) + " is odd");
  return x / 2;
}

TEST(Expected, GivenAValueThenOkAndTheValue) {
  const auto r = half(4);
  ASSERT_TRUE(r);
  EXPECT_EQ(*r, 2);
}

TEST(Expected, GivenAFailureThenItsStatusAndReasonAndValueThrowsWithTheReason) {
  const auto r = half(3);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.failure().status, msg::STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(r.failure().reason, "3 is odd");
  EXPECT_EQ(r.failure().within("input: ").reason, "input: 3 is odd");
  try {
    (void)r.value();
    FAIL() << "value() of a Failure must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "3 is odd");
  }
}

TEST(Expected, GivenAReasonLongerThanTheIdlBoundThenTheReplyCarriesItsFirst256Characters) {
  msg::ReplyHeader h;
  dds::set_failure(h, Failure::not_found(std::string(300, 'x') + "tail"));
  EXPECT_EQ(h.status(), msg::STATUS_NOT_FOUND);
  EXPECT_EQ(h.reason().to_string(), std::string(dds::kMaxReasonChars, 'x'));
}

TEST(Expected, VoidChecksSayOkOrWhy) {
  Expected<void> fine;
  EXPECT_TRUE(fine);
  Expected<void> bad = Failure::failed_precondition("no scene yet");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.failure().status, msg::STATUS_FAILED_PRECONDITION);
}

}  // namespace
}  // namespace agdds
