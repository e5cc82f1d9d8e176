// The client tests' main: the loopback-only DDS config is put in force (and inherited by every
// program the tests start) before anything can create a participant.
#include <gtest/gtest.h>

#include <cstdio>
#include <exception>

#include "idl/dds_config.h"

int main(int argc, char** argv) {
  try {
    std::fprintf(stderr, "%s\n", canyon::ensureDdsConfig().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "canyon_client_tests: %s\n", e.what());
    return 2;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
