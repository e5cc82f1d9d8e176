// OrRefusal<T>: a value or the Refusal saying why there is none; reading the wrong side throws.
#include "solver/or_refusal.h"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace canyon {
namespace {

OrRefusal<int> half(int n) {
  if (n % 2 != 0) return Refusal{RefusalCode::InvalidValue, "odd number " + std::to_string(n)};
  return n / 2;
}

TEST(OrRefusal, AValueIsOkAndHasNoReason) {
  const auto r = half(8);
  ASSERT_TRUE(r);
  EXPECT_EQ(*r, 4);
  EXPECT_EQ(r.value(), 4);
  EXPECT_TRUE(r.reason().empty());
  EXPECT_FALSE(r.refused());
  EXPECT_THROW(r.refusal(), std::logic_error);
}

TEST(OrRefusal, ARefusalKeepsItsCodeAndReasonAndHasNoValue) {
  const auto r = half(7);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.refusal().code, RefusalCode::InvalidValue);
  EXPECT_EQ(r.reason(), "odd number 7");
  ASSERT_TRUE(r.refused());
  EXPECT_EQ(r.refused()->reason, "odd number 7");
  try {
    (void)r.value();
    ADD_FAILURE() << "value() of a refusal did not throw";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("odd number 7"), std::string::npos) << e.what();
  }
}

TEST(OrRefusal, AMoveOnlyValueIsMovedOut) {
  OrRefusal<std::unique_ptr<int>> r(std::make_unique<int>(3));
  ASSERT_TRUE(r);
  std::unique_ptr<int> taken = std::move(r).value();
  ASSERT_TRUE(taken);
  EXPECT_EQ(*taken, 3);
}

}  // namespace
}  // namespace canyon
