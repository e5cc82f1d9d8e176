// Writers and readers over DDS on the loopback config: reliable delivery without loss, sequences
// of satellites, late joiners on TRANSIENT_LOCAL status, invalid samples rejected on receipt,
// errors that name the failing call. Every wait is bounded; nothing asserts on timing.
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "idl/bounded_string.h"
#include "idl/codes.h"
#include "idl/conversions/measurements.h"
#include "idl/dds.h"
#include "idl/loss_counter.h"
#include "test_support.h"

extern char** environ;

namespace canyon {
namespace {

using namespace std::chrono_literals;
using test::bitsOf;

constexpr auto kMatchTimeout = 10s;

// Takes IMU samples of one vehicle until `expected` arrived or the deadline passed, checking
// order, content and loss on the way.
struct ImuReceipt {
  LossCounter loss;
  std::uint64_t received = 0;
  std::uint64_t out_of_sequence = 0;  // seq not one more than the previous one
  std::uint64_t wrong_content = 0;    // time or force does not belong to the seq
  std::uint64_t rejected = 0;
};

ImuReceipt receiveImu(Reader<canyon_v1_ImuSample>& reader, const std::string& vehicle,
                      std::uint64_t expected, std::chrono::seconds budget) {
  ImuReceipt receipt;
  std::uint64_t next_seq = 0;
  const auto deadline = std::chrono::steady_clock::now() + budget;
  while (receipt.received < expected && std::chrono::steady_clock::now() < deadline) {
    const SampleBatch<canyon_v1_ImuSample> batch = reader.take(512, 200ms);
    for (std::size_t i = 0; i < batch.size(); ++i) {
      const canyon_v1_ImuSample& s = batch[i];
      if (boundedView(s.vehicle_id) != vehicle) continue;
      receipt.loss.observe(batch.info(i).publication_handle, vehicle, s.seq);
      ++receipt.received;
      if (s.seq != next_seq) ++receipt.out_of_sequence;
      next_seq = s.seq + 1;
      const Decoded<ImuSample> imu = fromWire(s);
      if (!imu.ok()) {
        ++receipt.rejected;
        continue;
      }
      if (imu.value().time != static_cast<GpsNanos>(s.seq) * 10'000'000 ||
          imu.value().specific_force.x() != 0.01 * static_cast<double>(s.seq)) {
        ++receipt.wrong_content;
      }
    }
  }
  return receipt;
}

ImuSample imuFor(std::uint64_t seq) {
  ImuSample imu;
  imu.time = static_cast<GpsNanos>(seq) * 10'000'000;
  imu.specific_force = Vec3(0.01 * static_cast<double>(seq), -0.02, 9.81);
  imu.angular_rate = Vec3(0.0, 0.001 * static_cast<double>(seq), 0.0);
  return imu;
}

TEST(DdsLoopback, TenThousandImuSamplesArriveReliablyWithoutLossInOrder) {
  constexpr std::uint64_t kCount = 10000;
  const QosOptions options = test::isolatedOptions();
  const std::string vehicle = test::vehicleId("imu");
  Participant participant(test::testDomain());
  Reader<canyon_v1_ImuSample> reader(participant, options);
  Writer<canyon_v1_ImuSample> writer(participant, options);
  ASSERT_TRUE(writer.waitForMatch(kMatchTimeout));
  ASSERT_TRUE(reader.waitForMatch(kMatchTimeout));

  ImuReceipt receipt;
  std::thread receiving([&] { receipt = receiveImu(reader, vehicle, kCount, 60s); });
  for (std::uint64_t seq = 0; seq < kCount; ++seq) writer.write(toWire(imuFor(seq), vehicle, seq));
  EXPECT_TRUE(writer.waitForAcks(30s));
  receiving.join();

  EXPECT_EQ(receipt.received, kCount);
  EXPECT_EQ(receipt.loss.lost(), 0u);
  EXPECT_EQ(receipt.loss.outOfOrder(), 0u);
  EXPECT_EQ(receipt.out_of_sequence, 0u);
  EXPECT_EQ(receipt.wrong_content, 0u);
  EXPECT_EQ(receipt.rejected, 0u);
}

TEST(DdsLoopback, ImuSamplesFromAnotherProcessArriveOverLoopbackWithoutLoss) {
  constexpr std::uint64_t kCount = 10000;
  const QosOptions options = test::isolatedOptions();
  const std::string vehicle = test::vehicleId("proc");
  Participant participant(test::testDomain());
  Reader<canyon_v1_ImuSample> reader(participant, options);

  const std::string domain = std::to_string(test::testDomain());
  const std::string count = std::to_string(kCount);
  std::vector<char*> argv = {const_cast<char*>(CANYON_DDS_TEST_PUBLISHER),
                             const_cast<char*>(domain.c_str()),
                             const_cast<char*>(options.partition.c_str()),
                             const_cast<char*>(vehicle.c_str()), const_cast<char*>(count.c_str()),
                             nullptr};
  pid_t publisher = 0;
  // The child inherits CYCLONEDDS_URI (the loopback config) from this process.
  ASSERT_EQ(posix_spawn(&publisher, CANYON_DDS_TEST_PUBLISHER, nullptr, nullptr, argv.data(), environ), 0)
      << "cannot start " << CANYON_DDS_TEST_PUBLISHER;

  const ImuReceipt receipt = receiveImu(reader, vehicle, kCount, 90s);
  if (receipt.received < kCount) kill(publisher, SIGTERM);  // only the child this test started
  int status = 0;
  ASSERT_EQ(waitpid(publisher, &status, 0), publisher);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "publisher status " << status;

  EXPECT_EQ(receipt.received, kCount);
  EXPECT_EQ(receipt.loss.lost(), 0u);
  EXPECT_EQ(receipt.out_of_sequence, 0u);
  EXPECT_EQ(receipt.wrong_content, 0u);
}

TEST(DdsLoopback, PseudorangeEpochWithFortySatellitesRoundTripsExactly) {
  const QosOptions options = test::isolatedOptions();
  const std::string vehicle = test::vehicleId("gnss");
  PseudorangeEpoch epoch;
  epoch.time = 1'300'000'000'123'456'789;
  for (int i = 0; i < 40; ++i) {
    SatelliteObservation& o = epoch.observations.emplace_back();
    o.system = kAllSystems[i % kNumSystems];
    o.prn = 1 + i / kNumSystems;
    o.pseudorange = 2.1e7 + 1000.123456789 * i;
    o.sat_position = Vec3(1.5e7 + i, -2.1e7 + 0.5 * i, 1.1e7 / (i + 1));
    o.sat_velocity = Vec3(std::sin(i) * 3e3, std::cos(i) * 3e3, 1.0 / 3.0);
    o.satellite_clock = 1e-4 * i * 299792458.0;
    o.iono = 3.7 + i / 7.0;
    o.tropo = 2.3 + i / 11.0;
    o.elevation = 0.03 * i;
    o.azimuth = -3.0 + 0.15 * i;
    o.cn0 = 25.0 + i / 3.0;
    o.doppler = -4000.0 + 211.5 * i;
  }

  Participant participant(test::testDomain());
  Reader<canyon_v1_PseudorangeEpoch> reader(participant, options);
  Writer<canyon_v1_PseudorangeEpoch> writer(participant, options);
  ASSERT_TRUE(writer.waitForMatch(kMatchTimeout));
  writer.write(toWire(epoch, vehicle, 7));
  ASSERT_TRUE(writer.waitForAcks(10s));

  const SampleBatch<canyon_v1_PseudorangeEpoch> batch = reader.take(16, 10s);
  ASSERT_EQ(batch.size(), 1u);
  EXPECT_EQ(batch[0].seq, 7u);
  ASSERT_EQ(batch[0].observations._length, 40u);
  const Decoded<PseudorangeEpoch> back = fromWire(batch[0]);
  ASSERT_TRUE(back.ok()) << back.reason();
  EXPECT_EQ(back.header().vehicle_id, vehicle);
  EXPECT_EQ(back.value().time, epoch.time);
  ASSERT_EQ(back.value().observations.size(), 40u);
  for (std::size_t i = 0; i < 40; ++i) {
    const SatelliteObservation& a = epoch.observations[i];
    const SatelliteObservation& b = back.value().observations[i];
    SCOPED_TRACE("satellite " + std::to_string(i));
    EXPECT_EQ(a.system, b.system);
    EXPECT_EQ(a.prn, b.prn);
    for (double (*field)(const SatelliteObservation&) :
         {+[](const SatelliteObservation& o) { return o.pseudorange; },
          +[](const SatelliteObservation& o) { return o.satellite_clock; },
          +[](const SatelliteObservation& o) { return o.iono; },
          +[](const SatelliteObservation& o) { return o.tropo; },
          +[](const SatelliteObservation& o) { return o.elevation; },
          +[](const SatelliteObservation& o) { return o.azimuth; },
          +[](const SatelliteObservation& o) { return o.cn0; },
          +[](const SatelliteObservation& o) { return o.doppler; }}) {
      EXPECT_EQ(bitsOf(field(a)), bitsOf(field(b)));
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(bitsOf(a.sat_position[k]), bitsOf(b.sat_position[k]));
      EXPECT_EQ(bitsOf(a.sat_velocity[k]), bitsOf(b.sat_velocity[k]));
    }
  }
}

TEST(DdsLoopback, StatusReaderCreatedAfterTheWriteStillGetsTheLastStatus) {
  const QosOptions options = test::isolatedOptions();
  const std::string vehicle = test::vehicleId("status");
  Participant participant(test::testDomain());
  Writer<canyon_v1_Status> writer(participant, options);
  for (std::uint64_t seq = 0; seq < 3; ++seq) {
    OwnedSample<canyon_v1_Status> status;
    ASSERT_TRUE(copyBounded(status->vehicle_id, vehicle));
    ASSERT_TRUE(copyBounded(status->server_id, "server-a"));
    status->seq = seq;
    status->time_ns = 1000 + static_cast<std::int64_t>(seq);
    status->memory_bytes = 4096 * (seq + 1);
    allocateSequence(status->estimators, 2);
    status->estimators._buffer[1].estimator = canyon_v1_ESTIMATOR_FGO_TC;
    status->estimators._buffer[1].window_s = 30.0 + static_cast<double>(seq);
    writer.write(status);
  }

  Reader<canyon_v1_Status> late_reader(participant, options);
  const SampleBatch<canyon_v1_Status> batch = late_reader.take(16, 10s);
  ASSERT_EQ(batch.size(), 1u) << "KEEP_LAST 1: only the newest status is kept";
  EXPECT_EQ(boundedView(batch[0].vehicle_id), vehicle);
  EXPECT_EQ(batch[0].seq, 2u);
  EXPECT_EQ(batch[0].memory_bytes, 4096u * 3);
  ASSERT_EQ(batch[0].estimators._length, 2u);
  EXPECT_EQ(batch[0].estimators._buffer[1].estimator, canyon_v1_ESTIMATOR_FGO_TC);
  EXPECT_EQ(batch[0].estimators._buffer[1].window_s, 32.0);
}

TEST(DdsLoopback, InvalidSamplesCrossTheWireAndAreRejectedOnReceiptWithAReason) {
  const QosOptions options = test::isolatedOptions();
  const std::string vehicle = test::vehicleId("bad");
  Participant participant(test::testDomain());
  Reader<canyon_v1_ImuSample> imu_reader(participant, options);
  Writer<canyon_v1_ImuSample> imu_writer(participant, options);
  Reader<canyon_v1_PseudorangeEpoch> epoch_reader(participant, options);
  Writer<canyon_v1_PseudorangeEpoch> epoch_writer(participant, options);
  ASSERT_TRUE(imu_writer.waitForMatch(kMatchTimeout));
  ASSERT_TRUE(epoch_writer.waitForMatch(kMatchTimeout));

  auto imu = toWire(imuFor(3), vehicle, 0);
  imu->angular_rate[1] = std::nan("");
  imu_writer.write(imu);
  PseudorangeEpoch epoch;
  epoch.time = 10;
  epoch.observations.resize(2);
  epoch.observations[0].prn = 5;
  epoch.observations[0].pseudorange = 2.2e7;
  epoch.observations[1].prn = 6;
  epoch.observations[1].pseudorange = 2.3e7;
  auto bad_epoch = toWire(epoch, vehicle, 0);
  bad_epoch->observations._buffer[1].system = 7;  // e.g. a constellation a newer peer knows
  epoch_writer.write(bad_epoch);

  const auto imus = imu_reader.take(16, 10s);
  ASSERT_EQ(imus.size(), 1u);
  const Decoded<ImuSample> decoded_imu = fromWire(imus[0]);
  ASSERT_FALSE(decoded_imu.ok());
  EXPECT_EQ(decoded_imu.code(), canyon_v1_DIAGNOSTIC_INVALID_VALUE);
  EXPECT_NE(decoded_imu.reason().find("angular_rate[1] = nan"), std::string::npos) << decoded_imu.reason();
  EXPECT_EQ(decoded_imu.header().vehicle_id, vehicle);

  const auto epochs = epoch_reader.take(16, 10s);
  ASSERT_EQ(epochs.size(), 1u);
  const Decoded<PseudorangeEpoch> decoded_epoch = fromWire(epochs[0]);
  ASSERT_FALSE(decoded_epoch.ok());
  EXPECT_EQ(decoded_epoch.code(), canyon_v1_DIAGNOSTIC_UNKNOWN_CODE);
  EXPECT_NE(decoded_epoch.reason().find("observations[1].system = 7"), std::string::npos)
      << decoded_epoch.reason();
}

TEST(DdsLoopback, ReadersAndWritersInDifferentPartitionsDoNotMatch) {
  QosOptions mine = test::isolatedOptions();
  QosOptions other = mine;
  other.partition += "_other";
  Participant participant(test::testDomain());
  Reader<canyon_v1_Estimate> reader(participant, other);
  Writer<canyon_v1_Estimate> writer(participant, mine);
  EXPECT_FALSE(writer.waitForMatch(300ms));
  EXPECT_EQ(writer.matchedReaders(), 0u);
  Reader<canyon_v1_Estimate> same_partition(participant, mine);
  EXPECT_TRUE(writer.waitForMatch(kMatchTimeout));
  EXPECT_EQ(writer.matchedReaders(), 1u);
}

TEST(DdsLoopback, TakeReturnsAnEmptyBatchWhenNothingArrivesInTime) {
  const QosOptions options = test::isolatedOptions();
  Participant participant(test::testDomain());
  Reader<canyon_v1_ControlRequest> reader(participant, options);
  EXPECT_TRUE(reader.take(8, 50ms).empty());
  EXPECT_TRUE(reader.take(8).empty());
  EXPECT_THROW(reader.take(0), std::invalid_argument);
}

TEST(DdsLoopback, ControlRequestAndReplyTravelWithTheirIds) {
  const QosOptions options = test::isolatedOptions();
  const std::string vehicle = test::vehicleId("ctl");
  Participant participant(test::testDomain());
  Reader<canyon_v1_ControlRequest> requests(participant, options);
  Writer<canyon_v1_ControlRequest> client(participant, options);
  ASSERT_TRUE(client.waitForMatch(kMatchTimeout));
  OwnedSample<canyon_v1_ControlRequest> request;
  ASSERT_TRUE(copyBounded(request->vehicle_id, vehicle));
  ASSERT_TRUE(copyBounded(request->client_id, "ctl-1"));
  request->request_id = 99;
  request->estimator = canyon_v1_ESTIMATOR_FGO_LC;
  request->command = canyon_v1_COMMAND_SET_WINDOW;
  request->window_s = 12.5;
  client.write(request);
  const auto got = requests.take(4, 10s);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].request_id, 99u);
  EXPECT_EQ(boundedView(got[0].client_id), "ctl-1");
  EXPECT_EQ(wire::commandFromCode(got[0].command), wire::Command::SetWindow);
  EXPECT_EQ(wire::estimatorFromCode(got[0].estimator), wire::Estimator::FgoLc);
  EXPECT_EQ(got[0].window_s, 12.5);
}

// A take is served in chunks (Reader<T>::takeAvailable): one take must still return everything
// the reader holds up to its limit, in order, with every sample's sequence intact after the
// batch's storage grew from chunk to chunk, and no more than the limit.
TEST(DdsLoopback, OneTakeReturnsAllItHoldsUpToTheLimitAcrossChunks) {
  constexpr std::uint64_t kCount = 300;  // several chunks of 64
  const QosOptions options = test::isolatedOptions();
  const std::string vehicle = test::vehicleId("chunks");
  Participant participant(test::testDomain());
  Reader<canyon_v1_PseudorangeEpoch> reader(participant, options);
  Writer<canyon_v1_PseudorangeEpoch> writer(participant, options);
  ASSERT_TRUE(writer.waitForMatch(kMatchTimeout));
  auto epochWith = [](std::uint64_t seq) {
    PseudorangeEpoch e;
    e.time = static_cast<GpsNanos>(seq + 1) * 200'000'000;
    for (std::uint64_t i = 0; i < 1 + seq % 5; ++i) {
      SatelliteObservation& o = e.observations.emplace_back();
      o.prn = static_cast<int>(1 + i);
      o.pseudorange = 2.1e7 + static_cast<double>(seq) + 0.25 * static_cast<double>(i);
      o.sat_position = Vec3(1.5e7, -2.1e7, 1.1e7);
      o.cn0 = 40;
    }
    return e;
  };
  for (std::uint64_t seq = 0; seq < kCount; ++seq) writer.write(toWire(epochWith(seq), vehicle, seq));
  ASSERT_TRUE(writer.waitForAcks(30s));  // all of them are in the reader now

  const SampleBatch<canyon_v1_PseudorangeEpoch> first = reader.take(100, 10s);
  ASSERT_EQ(first.size(), 100u);  // the limit, though more are held
  const SampleBatch<canyon_v1_PseudorangeEpoch> rest = reader.take(1000, 10s);
  ASSERT_EQ(rest.size(), kCount - 100);  // everything else, in one take
  for (std::uint64_t seq = 0; seq < kCount; ++seq) {
    const canyon_v1_PseudorangeEpoch& sample = seq < 100 ? first[seq] : rest[seq - 100];
    ASSERT_EQ(sample.seq, seq);
    const Decoded<PseudorangeEpoch> back = fromWire(sample);
    ASSERT_TRUE(back.ok()) << back.reason();
    const PseudorangeEpoch expected = epochWith(seq);
    ASSERT_EQ(back.value().observations.size(), expected.observations.size()) << "seq " << seq;
    for (std::size_t i = 0; i < expected.observations.size(); ++i)
      EXPECT_EQ(bitsOf(back.value().observations[i].pseudorange), bitsOf(expected.observations[i].pseudorange));
  }
  EXPECT_TRUE(reader.take(16).empty());
}

TEST(DdsErrors, FailedCallThrowsDdsErrorNamingTheCallAndTheCode) {
  Participant participant(test::testDomain());
  const Qos qos = Qos::forProfile(QosProfile::Stream);
  try {
    Topic<canyon_v1_Estimate> topic(participant, qos, "not a valid topic name!");
    FAIL() << "expected DdsError";
  } catch (const DdsError& e) {
    EXPECT_EQ(e.call(), "dds_create_topic(not a valid topic name!)");
    EXPECT_EQ(e.code(), DDS_RETCODE_BAD_PARAMETER);
    EXPECT_NE(std::string(e.what()).find(dds_strretcode(DDS_RETCODE_BAD_PARAMETER)), std::string::npos)
        << e.what();
  }
}

TEST(DdsErrors, ParticipantOnAnImpossibleDomainThrows) {
  EXPECT_THROW(Participant participant(100000), DdsError);
}

}  // namespace
}  // namespace canyon
