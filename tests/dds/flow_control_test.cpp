// What the QoS presets buy: a KEEP_ALL reader keeps every sample where KEEP_LAST 1 keeps only the
// newest, and a full KEEP_ALL reader makes the writer wait and then fail, never drop silently.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "idl/bounded_string.h"
#include "idl/conversions/measurements.h"
#include "idl/dds.h"
#include "idl/loss_counter.h"
#include "test_support.h"

namespace canyon {
namespace {

using namespace std::chrono_literals;

OwnedSample<canyon_v1_ImuSample> imuSample(const std::string& vehicle, std::uint64_t seq) {
  ImuSample imu;
  imu.time = static_cast<GpsNanos>(seq) * 10'000'000;
  imu.specific_force = Vec3(0, 0, 9.81);
  return toWire(imu, vehicle, seq);
}

// Takes everything the reader holds for `vehicle`, counting losses by seq.
struct Drained {
  LossCounter loss;
  std::uint64_t first_seq = 0;
  std::uint64_t last_seq = 0;
};

Drained drain(Reader<canyon_v1_ImuSample>& reader, const std::string& vehicle) {
  Drained d;
  while (true) {
    const auto batch = reader.take(1024, 200ms);
    if (batch.empty()) return d;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      if (boundedView(batch[i].vehicle_id) != vehicle) continue;
      if (d.loss.received() == 0) d.first_seq = batch[i].seq;
      d.last_seq = batch[i].seq;
      d.loss.observe(batch.info(i).publication_handle, vehicle, batch[i].seq);
    }
  }
}

TEST(FlowControl, KeepAllReaderKeepsEverySampleWhereKeepLastOneKeepsOnlyTheNewest) {
  constexpr std::uint64_t kCount = 1000;
  const QosOptions options = test::isolatedOptions();
  const std::string vehicle = test::vehicleId("depth");
  Participant participant(test::testDomain());
  Reader<canyon_v1_ImuSample> keep_all(participant, options);
  Qos keep_last_qos = Qos::forProfile(QosProfile::Sensor, options);
  dds_qset_history(keep_last_qos.get(), DDS_HISTORY_KEEP_LAST, 1);
  Reader<canyon_v1_ImuSample> keep_last(participant, keep_last_qos);
  Writer<canyon_v1_ImuSample> writer(participant, options);
  ASSERT_TRUE(writer.waitForMatch(10s, 2));

  // Neither reader takes while the writer writes: both hold what their history allows.
  for (std::uint64_t seq = 0; seq < kCount; ++seq) writer.write(imuSample(vehicle, seq));
  ASSERT_TRUE(writer.waitForAcks(10s));

  const Drained all = drain(keep_all, vehicle);
  EXPECT_EQ(all.loss.received(), kCount);
  EXPECT_EQ(all.loss.lost(), 0u);
  const Drained last = drain(keep_last, vehicle);
  EXPECT_EQ(last.loss.received(), 1u);
  EXPECT_EQ(last.last_seq, kCount - 1);
}

TEST(FlowControl, FullKeepAllReaderMakesTheWriterFailWithTimeoutInsteadOfDropping) {
  constexpr std::int32_t kReaderLimit = 20;
  QosOptions options = test::isolatedOptions();
  options.max_blocking_time = 100ms;
  const std::string vehicle = test::vehicleId("full");
  Participant participant(test::testDomain());
  QosOptions small = options;
  small.sensor_max_samples = kReaderLimit;
  Reader<canyon_v1_ImuSample> reader(participant, small);
  Writer<canyon_v1_ImuSample> writer(participant, options);
  ASSERT_TRUE(writer.waitForMatch(10s));

  std::uint64_t accepted = 0;
  dds_return_t failure = DDS_RETCODE_OK;
  for (std::uint64_t seq = 0; seq < 4 * kReaderLimit && failure == DDS_RETCODE_OK; ++seq) {
    try {
      writer.write(imuSample(vehicle, seq));
      ++accepted;
    } catch (const DdsError& e) {
      failure = e.code();
    }
  }
  EXPECT_EQ(failure, DDS_RETCODE_TIMEOUT) << "the writer must not outrun a full KEEP_ALL reader";

  const Drained got = drain(reader, vehicle);
  EXPECT_EQ(got.first_seq, 0u);
  EXPECT_EQ(got.loss.lost(), 0u) << "what the reader holds has no gaps";
  EXPECT_GE(got.loss.received(), static_cast<std::uint64_t>(kReaderLimit));
  EXPECT_LE(got.loss.received(), accepted);
}

}  // namespace
}  // namespace canyon
