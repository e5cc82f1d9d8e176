// canyon_dds_test_publisher: the other process of the cross-process DDS test. Publishes `count`
// IMU samples (seq 0..count-1, 10 ms apart) for one vehicle in one partition, waits until they
// are acknowledged, and exits 0; exits non-zero with a message on stderr otherwise.
// Usage: canyon_dds_test_publisher <domain> <partition> <vehicle_id> <count>
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>

#include "idl/conversions/measurements.h"
#include "idl/dds.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s <domain> <partition> <vehicle_id> <count>\n", argv[0]);
    return 2;
  }
  try {
    const auto domain = static_cast<dds_domainid_t>(std::stoul(argv[1]));
    const std::string vehicle = argv[3];
    const unsigned long count = std::stoul(argv[4]);
    std::fprintf(stderr, "%s\n", canyon::ensureDdsConfig().c_str());

    canyon::QosOptions options;
    options.partition = argv[2];
    canyon::Participant participant(domain);
    canyon::Writer<canyon_v1_ImuSample> writer(participant, options);
    if (!writer.waitForMatch(std::chrono::seconds(20))) {
      std::fprintf(stderr, "publisher: no reader matched within 20 s\n");
      return 3;
    }
    canyon::ImuSample imu;
    for (unsigned long i = 0; i < count; ++i) {
      imu.time = static_cast<canyon::GpsNanos>(i) * 10'000'000;
      imu.specific_force = canyon::Vec3(0.01 * i, -0.02, 9.81);
      imu.angular_rate = canyon::Vec3(0.0, 0.001 * i, 0.0);
      writer.write(canyon::toWire(imu, vehicle, i));
    }
    if (!writer.waitForAcks(std::chrono::seconds(30))) {
      std::fprintf(stderr, "publisher: samples not acknowledged within 30 s\n");
      return 4;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "publisher: %s\n", e.what());
    return 1;
  }
}
