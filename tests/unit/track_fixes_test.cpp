// Fixes made from a reference track (canyon-ubx2log --fix-source track): the rate is thinned as
// asked, the noise has the sigma asked and is repeatable by seed, bad options are refused.
#include <gtest/gtest.h>

#include <cmath>

#include "clients/adapters/track_fixes.h"

namespace canyon {
namespace {

// A 4 Hz track like RTKLIB's, its times a millisecond before each quarter second.
std::vector<GroundTruth> track(int points) {
  std::vector<GroundTruth> out;
  for (int k = 1; k <= points; ++k) {
    GroundTruth g;
    g.time = fromSeconds(1000 + 0.25 * k - 1e-3);
    g.position = Vec3(-1.28e6, -4.72e6, 4.08e6) + Vec3(10.0 * k, -3.0 * k, 0);
    out.push_back(g);
  }
  return out;
}

TEST(TrackFixes, ThinsToTheRateAndAddsTheNoiseAsked) {
  const std::vector<GroundTruth> t = track(400);  // 100 s
  const auto exact = fixesFromTrack(t, {1.0, 0.0, 1});
  ASSERT_TRUE(exact) << exact.refusal().reason;
  ASSERT_EQ(exact->size(), 100u);
  for (size_t k = 1; k < exact->size(); ++k) EXPECT_EQ((*exact)[k].time - (*exact)[k - 1].time, fromSeconds(1.0));
  EXPECT_EQ(((*exact)[3].position - t[12].position).norm(), 0.0);

  const auto noisy = fixesFromTrack(t, {2.0, 0.5, 7});
  ASSERT_TRUE(noisy);
  ASSERT_EQ(noisy->size(), 200u);
  double sum = 0;
  for (size_t k = 0; k < noisy->size(); ++k) sum += ((*noisy)[k].position - t[2 * k].position).squaredNorm();
  // 600 squared normal draws: the sample sigma is within 10 % of 0.5 m (4 standard errors).
  EXPECT_NEAR(std::sqrt(sum / (3.0 * noisy->size())), 0.5, 0.05);
  EXPECT_NEAR((*noisy)[0].covariance->trace(), 3 * 0.25, 1e-12);
  const auto again = fixesFromTrack(t, {2.0, 0.5, 7});
  EXPECT_EQ((*again)[5].position, (*noisy)[5].position);
  const auto other = fixesFromTrack(t, {2.0, 0.5, 8});
  EXPECT_NE((*other)[5].position, (*noisy)[5].position);
}

TEST(TrackFixes, RefusesARateOrNoiseThatMeansNothing) {
  EXPECT_NE(fixesFromTrack(track(4), {0.0, 0.5, 1}).reason().find("rate 0 Hz must be positive"), std::string::npos);
  EXPECT_NE(fixesFromTrack(track(4), {1.0, -1.0, 1}).reason().find("noise -1 m"), std::string::npos);
  EXPECT_FALSE(fixesFromTrack(track(4), {NAN, 0.5, 1}));
}

}  // namespace
}  // namespace canyon
