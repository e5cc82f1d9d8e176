// The integration tests' main: every DDS participant of these tests, and every canyon-server and
// canyon-replay they start (which inherit the environment), runs on the bundled loopback-only
// config; a CYCLONEDDS_URI from the caller's environment is replaced, not used.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "idl/dds_config.h"

int main(int argc, char** argv) {
  try {
    const std::string uri = "file://" + canyon::bundledDdsConfigPath();
    ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
    std::fprintf(stderr, "%s\n", canyon::ensureDdsConfig().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "canyon_integration_tests: %s\n", e.what());
    return 2;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
