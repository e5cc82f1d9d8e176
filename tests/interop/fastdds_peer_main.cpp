// canyon-fastdds-peer: a Fast DDS 2.9 participant that talks to canyon-server (Cyclone DDS, through
// canyon-xcdr1-bridge: docs/dds.md, "Other DDS implementations") as a user's own program would,
// with the types fastddsgen generates from idl/canyon.idl. It publishes a canonical log's IMU samples, pseudorange epochs and
// position fixes as one vehicle, flow-controlled by the server's EpochAck (at most 8 epochs
// unacknowledged), and writes what it receives on Estimate, SmoothedWindow and Residuals to
// CSV files in OUT_DIR (numbers printed to round trip exactly):
//   estimates.csv  estimator,time_ns,seq,kind,x,y,z,vx,vy,vz,latitude_deg,longitude_deg,height_m,
//                  clock_mask,clock_gps_m,...,cov_xx..cov_zz (row-major 9),has_attitude,qw,qx,qy,qz
//   windows.csv    estimator,window_seq,time_ns,total_states,state_index,state_time_ns,x,y,z,vx,vy,vz
//                  (the states of the last window received per estimator)
//   windows_newest.csv estimator,window_seq,time_ns,states,x,y,z of each window's newest state
//   residuals.csv  estimator,time_ns,system,prn,residual_m,sigma_m (TC) and
//                  estimator,time_ns,L,axis,enu residual,sigma (LC)
// The participant comes from the XML profile given (config/fastdds-loopback.xml: UDPv4 on
// 127.0.0.1 only, unicast discovery, no multicast). Exit: 0 done, 1 failure, 2 bad command line.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <future>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <variant>

#include "solver/log/log_reader.h"
#include "tests/interop/solver_to_wire.h"
#include "canyonPubSubTypes.h"  // fastddsgen's TopicDataTypes (XCDR1), in the build tree

namespace fdds = eprosima::fastdds::dds;
using namespace canyon;
using canyon::interop::toFastDds;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kProfile = "canyon_loopback";
constexpr std::size_t kMaxInFlight = 8;
constexpr auto kMatchTimeout = std::chrono::seconds(20);
constexpr auto kAckTimeout = std::chrono::seconds(30);
// After the last ack, outputs still in flight arrive within this quiet time.
constexpr auto kQuietTime = std::chrono::seconds(2);

const char* estimatorName(std::uint8_t code) {
  static const char* names[] = {"ekf-lc", "ekf-tc", "fgo-lc", "fgo-tc"};
  return code < 4 ? names[code] : "unknown";
}

std::string number(double v) { return fmt::format("{}", v); }  // shortest form that round-trips

// Fast DDS keeps at most 400 samples per instance by default (an instance is a vehicle, or a
// vehicle and estimator); the peer keeps as many as canyon's Sensor preset, 10000, for up to 16
// instances (Fast DDS wants max_samples >= max_instances * max_samples_per_instance).
void limitAsCanyon(fdds::ResourceLimitsQosPolicy& limits) {
  limits.max_instances = 16;
  limits.max_samples_per_instance = 10000;
  limits.max_samples = 16 * 10000;
  limits.allocated_samples = 100;
}

// What readers and writers share: RELIABLE, KEEP_ALL within canyon's bounds, TRANSIENT_LOCAL (the
// bridge's reader then gets what a writer wrote before it had matched the writer, which Fast DDS
// reports matched earlier than the far side does), payloads allocated as needed (the generated
// SmoothedWindow's maximum is megabytes). No data representation: Fast DDS 2.9 announces none
// (peers take it for XCDR1) and its generated types write XCDR1 whatever the policy says.
template <class EndpointQos>
void asCanyon(EndpointQos& qos) {
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  limitAsCanyon(qos.resource_limits());
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
}

// Set when the participant's teardown did not finish in time (see ~Peer).
bool g_teardown_hung = false;

class Peer {
 public:
  Peer(int domain, const std::string& profile_file) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    if (factory->load_XML_profiles_file(profile_file) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error(profile_file + ": Fast DDS could not load this XML profile file");
    participant_ = factory->create_participant_with_profile(domain, kProfile);
    if (!participant_)
      throw std::runtime_error(profile_file + ": no participant from profile '" + kProfile + "'");
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  }
  // Fast DDS 2.9's teardown of a participant whose remote peers are leaving at the same moment
  // was seen to block for over a minute (about one run in ten of the interop test with other DDS
  // tests beside it), after everything was received and written. It gets 10 s; past that the
  // process leaves without it (main exits with _Exit, skipping the static destructors that would
  // wait for the same threads).
  ~Peer() {
    auto done = std::async(std::launch::async, [p = participant_] {
      p->delete_contained_entities();
      fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
    });
    if (done.wait_for(std::chrono::seconds(10)) == std::future_status::ready) return;
    std::cerr << "canyon-fastdds-peer: Fast DDS did not delete its participant within 10 s; exiting without it\n";
    g_teardown_hung = true;
    // Leaked on purpose: destroying a std::async future waits for its task.
    new std::future<void>(std::move(done));
  }

  template <class PubSubType>
  fdds::DataWriter* writer(const char* topic_name) {
    fdds::Topic* topic = topicFor<PubSubType>(topic_name);
    fdds::DataWriterQos qos = publisher_->get_default_datawriter_qos();
    asCanyon(qos);
    // canyon's Sensor preset blocks a write up to 5 s; Fast DDS's default is 100 ms, and its
    // default heartbeat (3 s) is what lets the history drop acknowledged samples.
    qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(5, 0);
    qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50'000'000);
    fdds::DataWriter* w = publisher_->create_datawriter(topic, qos);
    if (!w) throw std::runtime_error(std::string("no Fast DDS writer for ") + topic_name);
    return w;
  }

  template <class PubSubType>
  fdds::DataReader* reader(const char* topic_name) {
    fdds::Topic* topic = topicFor<PubSubType>(topic_name);
    fdds::DataReaderQos qos = subscriber_->get_default_datareader_qos();
    asCanyon(qos);
    fdds::DataReader* r = subscriber_->create_datareader(topic, qos);
    if (!r) throw std::runtime_error(std::string("no Fast DDS reader for ") + topic_name);
    return r;
  }

 private:
  // The generated type registers under its IDL name ("canyon::v1::ImuSample"), as Cyclone's.
  template <class PubSubType>
  fdds::Topic* topicFor(const char* topic_name) {
    fdds::TypeSupport type(new PubSubType());
    const std::string type_name = type.get_type_name();
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot register " + type_name);
    fdds::Topic* topic = participant_->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
    if (!topic) throw std::runtime_error(std::string("no Fast DDS topic ") + topic_name);
    return topic;
  }

  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
};

template <class E>
bool waitForMatch(E* endpoint, const char* what) {
  const auto deadline = Clock::now() + kMatchTimeout;
  while (Clock::now() < deadline) {
    int matched = 0;
    if constexpr (std::is_same_v<E, fdds::DataWriter>) {
      fdds::PublicationMatchedStatus s;
      endpoint->get_publication_matched_status(s);
      matched = s.current_count;
    } else {
      fdds::SubscriptionMatchedStatus s;
      endpoint->get_subscription_matched_status(s);
      matched = s.current_count;
    }
    if (matched > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::cerr << "canyon-fastdds-peer: " << what << " matched nothing within "
            << std::chrono::seconds(kMatchTimeout).count() << " s\n";
  return false;
}

// Takes every sample the reader holds and hands on those of `vehicle`; returns how many.
template <class T, class F>
std::size_t takeAll(fdds::DataReader* reader, const std::string& vehicle, F&& each) {
  std::size_t n = 0;
  T sample;
  fdds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data || sample.vehicle_id().to_string() != vehicle) continue;
    each(sample);
    ++n;
  }
  return n;
}

struct Outputs {
  std::FILE* estimates = nullptr;
  std::FILE* newest = nullptr;
  std::FILE* residuals = nullptr;
  std::map<std::uint8_t, v1::SmoothedWindow> last_window;
  std::size_t estimate_count = 0, window_count = 0, residual_count = 0;
};

void write(Outputs& out, const v1::Estimate& e) {
  std::string row = fmt::format("{},{},{},{}", estimatorName(e.estimator()), e.time_ns(), e.seq(), e.kind());
  for (double v : e.position()) row += "," + number(v);
  for (double v : e.velocity()) row += "," + number(v);
  row += fmt::format(",{},{},{},{}", number(e.latitude_deg()), number(e.longitude_deg()), number(e.height_m()),
                     e.clock_mask());
  for (double v : e.clock_bias_m()) row += "," + number(v);
  for (double v : e.position_covariance()) row += "," + number(v);
  row += fmt::format(",{}", e.has_attitude() ? 1 : 0);
  for (double v : e.attitude_wxyz()) row += "," + number(v);
  std::fprintf(out.estimates, "%s\n", row.c_str());
  ++out.estimate_count;
}

void write(Outputs& out, const v1::SmoothedWindow& w) {
  if (!w.states().empty()) {
    const v1::WindowState& s = w.states().back();
    std::fprintf(out.newest, "%s,%llu,%lld,%zu,%s,%s,%s\n", estimatorName(w.estimator()),
                 static_cast<unsigned long long>(w.seq()), static_cast<long long>(s.time_ns()), w.states().size(),
                 number(s.position()[0]).c_str(), number(s.position()[1]).c_str(), number(s.position()[2]).c_str());
  }
  out.last_window[w.estimator()] = w;
  ++out.window_count;
}

void write(Outputs& out, const v1::Residuals& r) {
  static const char kSystemLetters[] = "GREC";
  for (const v1::SatelliteResidual& s : r.satellites()) {
    std::fprintf(out.residuals, "%s,%lld,%c,%d,%s,%s\n", estimatorName(r.estimator()),
                 static_cast<long long>(r.time_ns()), s.system() < 4 ? kSystemLetters[s.system()] : '?', s.prn(),
                 number(s.residual_m()).c_str(), number(s.sigma_m()).c_str());
  }
  if (r.has_position_residual()) {
    for (int axis = 0; axis < 3; ++axis)
      std::fprintf(out.residuals, "%s,%lld,L,%d,%s,%s\n", estimatorName(r.estimator()),
                   static_cast<long long>(r.time_ns()), axis, number(r.position_residual_enu()[axis]).c_str(),
                   number(r.position_sigma_enu()[axis]).c_str());
  }
  ++out.residual_count;
}

void writeLastWindows(const Outputs& out, const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(path + ": cannot write");
  std::fprintf(f, "estimator,window_seq,time_ns,total_states,state_index,state_time_ns,x,y,z,vx,vy,vz\n");
  for (const auto& [code, w] : out.last_window) {
    for (std::size_t i = 0; i < w.states().size(); ++i) {
      const v1::WindowState& s = w.states()[i];
      std::string row = fmt::format("{},{},{},{},{},{}", estimatorName(code), w.seq(), w.time_ns(), w.total_states(),
                                    i, s.time_ns());
      for (double v : s.position()) row += "," + number(v);
      for (double v : s.velocity()) row += "," + number(v);
      std::fprintf(f, "%s\n", row.c_str());
    }
  }
  std::fclose(f);
}

std::FILE* openTable(const std::string& path, const char* header) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(path + ": cannot write");
  std::fprintf(f, "%s\n", header);
  return f;
}

int run(int domain, const std::string& profile, const std::string& log_path, const std::string& vehicle,
        const std::string& out_dir) {
  std::ifstream log_file(log_path);
  if (!log_file) throw std::runtime_error(log_path + ": cannot open");
  LogReader log(log_file, log_path);

  Peer peer(domain, profile);
  fdds::DataWriter* imu = peer.writer<v1::ImuSamplePubSubType>("canyon_v1_imu");
  fdds::DataWriter* epochs = peer.writer<v1::PseudorangeEpochPubSubType>("canyon_v1_pseudorange_epoch");
  fdds::DataWriter* fixes = peer.writer<v1::PositionFixPubSubType>("canyon_v1_position_fix");
  fdds::DataReader* acks = peer.reader<v1::EpochAckPubSubType>("canyon_v1_epoch_ack");
  fdds::DataReader* estimates = peer.reader<v1::EstimatePubSubType>("canyon_v1_estimate");
  fdds::DataReader* windows = peer.reader<v1::SmoothedWindowPubSubType>("canyon_v1_smoothed_window");
  fdds::DataReader* residuals = peer.reader<v1::ResidualsPubSubType>("canyon_v1_residuals");

  const auto t0 = Clock::now();
  if (!waitForMatch(imu, "the ImuSample writer") || !waitForMatch(epochs, "the PseudorangeEpoch writer") ||
      !waitForMatch(fixes, "the PositionFix writer") || !waitForMatch(acks, "the EpochAck reader") ||
      !waitForMatch(estimates, "the Estimate reader") || !waitForMatch(windows, "the SmoothedWindow reader") ||
      !waitForMatch(residuals, "the Residuals reader"))
    return 1;
  std::cerr << fmt::format("canyon-fastdds-peer: matched canyon-server's endpoints in {:.2f} s\n",
                           std::chrono::duration<double>(Clock::now() - t0).count());

  Outputs out;
  out.estimates = openTable(out_dir + "/estimates.csv",
                            "estimator,time_ns,seq,kind,x,y,z,vx,vy,vz,latitude_deg,longitude_deg,height_m,clock_mask,"
                            "clock_gps_m,clock_glonass_m,clock_galileo_m,clock_beidou_m,"
                            "cov_xx,cov_xy,cov_xz,cov_yx,cov_yy,cov_yz,cov_zx,cov_zy,cov_zz,has_attitude,qw,qx,qy,qz");
  out.newest = openTable(out_dir + "/windows_newest.csv", "estimator,window_seq,time_ns,states,x,y,z");
  out.residuals = openTable(out_dir + "/residuals.csv", "estimator,time_ns,system,prn,residual_m,sigma_m");

  std::set<std::pair<std::uint8_t, std::uint64_t>> outstanding;  // (source, epoch seq)
  std::size_t acked = 0, unused = 0;
  auto poll = [&]() -> std::size_t {
    std::size_t n = takeAll<v1::EpochAck>(acks, vehicle, [&](const v1::EpochAck& a) {
      if (outstanding.erase({a.source(), a.epoch_seq()}) == 1) ++acked;
      if (!a.used()) ++unused;
    });
    n += takeAll<v1::Estimate>(estimates, vehicle, [&](const v1::Estimate& e) { write(out, e); });
    n += takeAll<v1::SmoothedWindow>(windows, vehicle, [&](const v1::SmoothedWindow& w) { write(out, w); });
    n += takeAll<v1::Residuals>(residuals, vehicle, [&](const v1::Residuals& r) { write(out, r); });
    return n;
  };
  auto waitAcks = [&](std::size_t at_most) {
    const auto deadline = Clock::now() + kAckTimeout;
    while (outstanding.size() > at_most && Clock::now() < deadline) {
      if (poll() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return outstanding.size() <= at_most;
  };

  std::uint64_t imu_seq = 0, epoch_seq = 0, fix_seq = 0;
  while (auto record = log.next()) {
    if (const auto* s = std::get_if<ImuSample>(&*record)) {
      v1::ImuSample w = toFastDds(*s, vehicle, imu_seq++);
      if (!imu->write(&w)) throw std::runtime_error("ImuSample write failed");
      continue;
    }
    const bool is_epoch = std::holds_alternative<PseudorangeEpoch>(*record);
    if (!is_epoch && !std::holds_alternative<PositionFix>(*record)) continue;  // truth, odometry
    if (!waitAcks(kMaxInFlight - 1)) {
      std::cerr << "canyon-fastdds-peer: no EpochAck for " << std::chrono::seconds(kAckTimeout).count() << " s\n";
      return 1;
    }
    if (is_epoch) {
      v1::PseudorangeEpoch w = toFastDds(std::get<PseudorangeEpoch>(*record), vehicle, epoch_seq);
      if (!epochs->write(&w)) throw std::runtime_error("PseudorangeEpoch write failed");
      outstanding.insert({v1::SOURCE_PSEUDORANGE_EPOCH, epoch_seq++});
    } else {
      v1::PositionFix w = toFastDds(std::get<PositionFix>(*record), vehicle, fix_seq);
      if (!fixes->write(&w)) throw std::runtime_error("PositionFix write failed");
      outstanding.insert({v1::SOURCE_POSITION_FIX, fix_seq++});
    }
    poll();
  }
  if (!waitAcks(0)) {
    std::cerr << fmt::format("canyon-fastdds-peer: {} epochs not acknowledged\n", outstanding.size());
    return 1;
  }
  for (auto quiet_since = Clock::now(); Clock::now() - quiet_since < kQuietTime;) {
    if (poll() > 0) quiet_since = Clock::now();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::fclose(out.estimates);
  std::fclose(out.newest);
  std::fclose(out.residuals);
  writeLastWindows(out, out_dir + "/windows.csv");
  std::cerr << fmt::format(
      "canyon-fastdds-peer: sent {} IMU, {} pseudorange epochs, {} fixes; {} acknowledged ({} unused); received {} "
      "estimates, {} windows, {} residual samples in {:.2f} s\n",
      imu_seq, epoch_seq, fix_seq, acked, unused, out.estimate_count, out.window_count, out.residual_count,
      std::chrono::duration<double>(Clock::now() - t0).count());
  return out.estimate_count > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::cerr << "usage: canyon-fastdds-peer PROFILE_XML DOMAIN LOG VEHICLE_ID OUT_DIR\n";
    return 2;
  }
  fdds::Log::SetVerbosity(fdds::Log::Warning);
  try {
    const std::string vehicle = argv[4];
    if (vehicle.empty() || vehicle.size() > 32) {
      std::cerr << "canyon-fastdds-peer: vehicle id '" << vehicle << "' must have 1 to 32 characters\n";
      return 2;
    }
    const int status = run(std::stoi(argv[2]), argv[1], argv[3], vehicle, argv[5]);
    if (g_teardown_hung) {
      std::cout.flush();
      std::_Exit(status);
    }
    return status;
  } catch (const std::exception& e) {
    std::cerr << "canyon-fastdds-peer: " << e.what() << "\n";
    return 1;
  }
}
