// The simulated city's building skyline: blocked across the street, open along it.
#include <gtest/gtest.h>

#include <cmath>

#include "clients/sim/city_model.h"
#include "clients/sim/random_streams.h"

namespace canyon {
namespace {

// Every lot built, all 50 m tall: the skyline is then a matter of geometry alone.
CityOptions uniformCity() {
  CityOptions c;
  c.gap_probability = 0;
  c.building_height_min_m = c.building_height_max_m = 50;
  return c;
}

sim::CityModel makeCity(const CityOptions& c) {
  std::mt19937_64 rng(42);
  return sim::CityModel(c, 500, rng);
}

TEST(SimCity, AcrossTheStreetTheSkylineIsTheFacadeTop) {
  const CityOptions c = uniformCity();
  const sim::CityModel city = makeCity(c);
  // Mid-block on the street along u at v = 0, looking across it (+v and -v).
  const Eigen::Vector2d p(c.block_length_m / 2, 0);
  const double half_width = city.streetWidth(1, 0) / 2;
  const double facade = std::atan2(50 - c.antenna_height_m, half_width);
  EXPECT_NEAR(city.skylineElevation(p, M_PI / 2), facade, 1e-9);
  EXPECT_NEAR(city.skylineElevation(p, -M_PI / 2), facade, 1e-9);
  EXPECT_GT(facade, 70 * M_PI / 180);  // a deep canyon
}

TEST(SimCity, AlongTheStreetTheSkyIsOpenToTheHorizon) {
  const CityOptions c = uniformCity();
  const sim::CityModel city = makeCity(c);
  const Eigen::Vector2d p(c.block_length_m / 2, 0);
  EXPECT_EQ(city.skylineElevation(p, 0), 0);
  EXPECT_EQ(city.skylineElevation(p, M_PI), 0);
  // Slightly off the street axis the ray meets a facade far away, at a low elevation.
  const double far = city.skylineElevation(p, 2 * M_PI / 180);
  EXPECT_GT(far, 0);
  EXPECT_LT(far, 20 * M_PI / 180);
}

TEST(SimCity, FromAnIntersectionTheDiagonalMeetsTheCornerBuilding) {
  const CityOptions c = uniformCity();
  const sim::CityModel city = makeCity(c);
  // At 45 degrees the ray enters block (0, 0) where it has passed both street edges.
  const double t = std::sqrt(2.0) * std::max(city.streetWidth(0, 0), city.streetWidth(1, 0)) / 2;
  EXPECT_NEAR(city.skylineElevation(Eigen::Vector2d::Zero(), M_PI / 4), std::atan2(50 - c.antenna_height_m, t), 1e-9);
}

TEST(SimCity, StreetsAreEmptyAndLotsAreBuilt) {
  const CityOptions c = uniformCity();
  const sim::CityModel city = makeCity(c);
  EXPECT_EQ(city.heightAt({0, 0}), 0);
  EXPECT_EQ(city.heightAt({c.block_length_m / 2, 0}), 0);
  EXPECT_EQ(city.heightAt({c.block_length_m / 2, c.block_length_m / 2}), 50);
  for (int i = -3; i <= 3; ++i) {
    EXPECT_GE(city.streetWidth(0, i), c.street_width_min_m);
    EXPECT_LE(city.streetWidth(0, i), c.street_width_max_m);
  }
}

TEST(SimCity, EarlyStopReturnsOnceTheAskedElevationIsBlocked) {
  const CityOptions c = uniformCity();
  const sim::CityModel city = makeCity(c);
  const Eigen::Vector2d p(c.block_length_m / 2, 0);
  EXPECT_GE(city.skylineElevation(p, M_PI / 2, 30 * M_PI / 180), 30 * M_PI / 180);
}

TEST(SimCity, OpenSkyHasNoBuildings) {
  CityOptions c = uniformCity();
  c.buildings = false;
  const sim::CityModel city = makeCity(c);
  EXPECT_EQ(city.skylineElevation({60, 0}, M_PI / 2), 0);
  EXPECT_EQ(city.heightAt({60, 60}), 0);
}

TEST(SimCity, GapsOpenTheSky) {
  CityOptions c = uniformCity();
  c.gap_probability = 1;
  const sim::CityModel city = makeCity(c);
  EXPECT_EQ(city.skylineElevation({60, 0}, M_PI / 2), 0);
}

}  // namespace
}  // namespace canyon
