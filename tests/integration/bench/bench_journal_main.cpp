// canyon-bench-journal: what the server's input journal (server/journal.h) costs per GNSS step of
// one vehicle at 100 Hz IMU and 1 Hz GNSS: 100 IMU samples and one pseudorange epoch of 20
// satellites appended, then the commit the server makes before publishing, plus the "published"
// mark and its commit. One benchmark per sync policy (normal: survives a killed process; full:
// an fsync per commit). The journal lives in the directory given by $CANYON_BENCH_DIR (default:
// the system's temporary directory), so it measures that file system.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "server/journal.h"

namespace canyon {
namespace {

GnssEpoch epochAt(GpsNanos t) {
  PseudorangeEpoch e;
  e.time = t;
  for (int prn = 1; prn <= 20; ++prn) {
    SatelliteObservation o;
    o.system = prn <= 12 ? GnssSystem::GPS : GnssSystem::Galileo;
    o.prn = prn;
    o.pseudorange = 2.2e7 + prn * 1234.567;
    o.sat_position = Vec3(1.5e7 + prn * 1e5, -2.1e7 + prn * 3e4, 1.2e7 - prn * 7e4);
    o.sat_velocity = Vec3(1000.5, -2000.25, 300.125);
    o.satellite_clock = 1e-4 * prn;
    o.elevation = 0.05 * prn;
    o.azimuth = 0.3 * prn;
    o.cn0 = 30 + prn;
    e.observations.push_back(o);
  }
  return GnssEpoch{0, e};
}

void journalStep(benchmark::State& state, JournalSync sync) {
  const char* dir = std::getenv("CANYON_BENCH_DIR");
  const std::filesystem::path base = dir ? dir : std::filesystem::temp_directory_path();
  const std::string path = (base / ("canyon_bench_journal_" + std::to_string(::getpid()) + ".db")).string();
  std::filesystem::remove(path);
  JournalOptions options;
  options.path = path;
  options.sync = sync;
  {
    Journal journal(options);
    GpsNanos t = 1'000'000'000'000'000'000;
    std::uint64_t seq = 0;
    for (auto _ : state) {
      for (int i = 0; i < 100; ++i) {
        SequencedImu imu;
        imu.seq = seq++;
        imu.sample.time = (t += 10'000'000);
        imu.sample.specific_force = Vec3(0.1 * i, -9.80665, 0.01);
        imu.sample.angular_rate = Vec3(1e-3, -2e-3, 0.1);
        journal.append("car", imu);
      }
      journal.append("car", epochAt(t));
      journal.commit();
      journal.markPublished("car", InputTally{});
      journal.commit();
    }
    state.SetItemsProcessed(state.iterations() * 101);
  }
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
}

BENCHMARK_CAPTURE(journalStep, sync_normal, JournalSync::Normal)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(journalStep, sync_full, JournalSync::Full)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace canyon

BENCHMARK_MAIN();
