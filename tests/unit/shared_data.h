#pragma once
// The real recordings the unit tests read: $CANYON_SHARED_DATA, else ../shared/data beside the
// repository. Where one is missing a test skips, saying where it looked, unless
// CANYON_REQUIRE_DATA=1 (scripts/test sets it in CI): then the missing data set is a failure.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace canyon::test {

inline std::filesystem::path sharedData() {
  const char* env = std::getenv("CANYON_SHARED_DATA");
  return env ? env : CANYON_SHARED_DATA_DEFAULT;
}

inline bool dataRequired() {
  const char* env = std::getenv("CANYON_REQUIRE_DATA");
  return env && std::strcmp(env, "1") == 0;
}

}  // namespace canyon::test

// Skips the test (fails it with CANYON_REQUIRE_DATA=1) when `present` is false.
#define CANYON_NEEDS_DATA(present, what, path)                                                           \
  if (!(present)) {                                                                                      \
    if (::canyon::test::dataRequired())                                                                  \
      FAIL() << what << " not found at " << (path) << ", and CANYON_REQUIRE_DATA=1 requires it "        \
             << "(set CANYON_SHARED_DATA to the folder that holds the data sets)";                      \
    GTEST_SKIP() << what << " not found at " << (path)                                                   \
                 << " (set CANYON_SHARED_DATA to the folder that holds the data sets)";                 \
  }
