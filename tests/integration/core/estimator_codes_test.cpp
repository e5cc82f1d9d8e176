// The solver's kAllEstimators is the one list of estimators: each maps to its own wire code and
// back, and every estimator code the contract knows is one of them.
#include <gtest/gtest.h>

#include <set>

#include "idl/codes.h"
#include "server/estimator_codes.h"

namespace canyon {
namespace {

TEST(EstimatorCodes, EveryEstimatorHasItsOwnWireCodeAndComesBack) {
  std::set<std::uint8_t> codes;
  for (EstimatorKind kind : kAllEstimators) {
    const std::uint8_t code = wireEstimatorCode(kind);
    EXPECT_TRUE(codes.insert(code).second) << estimatorName(kind);
    EXPECT_EQ(estimatorKindFromWire(code), kind) << estimatorName(kind);
    const auto wire_estimator = wire::estimatorFromCode(code);
    ASSERT_TRUE(wire_estimator.has_value()) << estimatorName(kind);
    EXPECT_EQ(wire::estimatorName(*wire_estimator), estimatorName(kind));
  }
  for (int code = 0; code < 256; ++code) {
    if (wire::estimatorFromCode(static_cast<std::uint8_t>(code)))
      EXPECT_EQ(codes.count(static_cast<std::uint8_t>(code)), 1u) << code;
  }
  EXPECT_FALSE(estimatorKindFromWire(canyon_v1_ESTIMATOR_ALL).has_value());
}

}  // namespace
}  // namespace canyon
