// SPDX-License-Identifier: Apache-2.0
// An obstacle from perception between its updates (geometry/obstacle_track.hpp): the prediction is the
// update moved at its velocity (against the closed form p + v t, in double, float and Q31.32), it stops at
// the prediction limit, where the track turns stale; malformed updates and stamps not newer are refused and
// change nothing; a still obstacle is returned as it came.
#include <cmath>
#include <cstdio>
#include <limits>

#include "ntoa/geometry/obstacle_track.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using V3 = ntoa::Vector3<double>;

// The worst distance between the predicted and the true position of a capsule moving at v, over 0.2 s
// sampled every ms after an update at 1 s.
template <typename Scalar>
double worst_prediction_error(const V3& v) {
  const V3 a(0.3, -0.2, 0.9), b(0.35, -0.1, 0.95);
  ntoa::ObstacleTrack<Scalar> track(200000);
  const auto capsule = ntoa::Obstacle<double>::capsule(a, b, 0.04).moving_at(v);
  CHECK_TRUE(track.update(capsule.cast<Scalar>(), 1000000));
  double worst = 0;
  for (std::uint64_t now = 1000000; now <= 1200000; now += 1000) {
    const double t = 1e-6 * static_cast<double>(now - 1000000);
    const ntoa::Obstacle<double> predicted = track.at(now).template cast<double>();
    worst = std::max(worst, (predicted.edges[0].a_m - (a + t * v)).norm());
    worst = std::max(worst, (predicted.edges[0].b_m - (b + t * v)).norm());
    CHECK_FALSE(track.stale(now));
  }
  return worst;
}

}  // namespace

TEST_GROUP(ObstacleTrack){};

TEST(ObstacleTrack, ThePredictionIsTheUpdateMovedAtItsVelocity) {
  const V3 v(0.3, -0.1, 0.05);
  const double e_double = worst_prediction_error<double>(v), e_float = worst_prediction_error<float>(v);
  const double e_q = worst_prediction_error<ntoa::Q32>(v);
  std::printf("\n  0.2 s of prediction at 0.32 m/s: max error %.1e m (double), %.1e (float), %.1e (Q31.32)", e_double,
              e_float, e_q);
  CHECK(e_double < 1e-15);
  CHECK(e_float < 1e-6);
  CHECK(e_q < 1e-8);
}

TEST(ObstacleTrack, ThePredictionStopsAtItsLimitWhereTheTrackTurnsStale) {
  ntoa::ObstacleTrack<double> track(100000);
  CHECK_TRUE(track.stale(0));  // nothing heard yet
  const V3 p(0.1, 0.2, 1.0), v(0.5, 0, 0);
  CHECK_TRUE(track.update(ntoa::Obstacle<double>::point(p).moving_at(v), 2000000));
  CHECK_FALSE(track.stale(2100000));
  CHECK_TRUE(track.stale(2100001));
  const V3 at_limit = p + 0.1 * v;
  CHECK((track.at(2100000).edges[0].a_m - at_limit).norm() < 1e-15);
  CHECK((track.at(9000000).edges[0].a_m - at_limit).norm() < 1e-15);  // held where the limit left it
  CHECK((track.at(1000000).edges[0].a_m - p).norm() == 0);            // a clock behind the stamp: no prediction
  LONGS_EQUAL(0, static_cast<long>(track.age_us(1000000)));
  // A limit beyond 10 s is taken as 10 s.
  ntoa::ObstacleTrack<ntoa::Q32> long_track(std::numeric_limits<std::uint32_t>::max());
  CHECK_TRUE(long_track.update(ntoa::Obstacle<double>::point(p).moving_at(v).cast<ntoa::Q32>(), 0));
  CHECK_FALSE(long_track.stale(10000000));
  CHECK_TRUE(long_track.stale(10000001));
  DOUBLES_EQUAL(p(0) + 5.0, ntoa::to_double(long_track.at(3600000000ull).edges[0].a_m(0)), 1e-6);
}

TEST(ObstacleTrack, RefusedUpdatesChangeNothing) {
  ntoa::ObstacleTrack<double> track(100000);
  const auto first = ntoa::Obstacle<double>::sphere(V3(0.1, 0.2, 1.0), 0.05).moving_at(V3(0, 0.2, 0));
  CHECK_TRUE(track.update(first, 1000));
  CHECK_FALSE(track.update(ntoa::Obstacle<double>::point(V3(9, 9, 9)), 1000));  // not newer
  CHECK_FALSE(track.update(ntoa::Obstacle<double>::point(V3(9, 9, 9)), 500));   // older
  auto nan_velocity = first.moving_at(V3(std::nan(""), 0, 0));
  CHECK_FALSE(track.update(nan_velocity, 2000));
  auto negative = first;
  negative.radius_m = -0.01;
  CHECK_FALSE(track.update(negative, 2000));
  const auto now = track.at(51000);
  CHECK((now.edges[0].a_m - V3(0.1, 0.2 + 0.2 * 0.05, 1.0)).norm() < 1e-15);
  DOUBLES_EQUAL(0.05, now.radius_m, 0);
  // A still obstacle comes back as it was given.
  CHECK_TRUE(track.update(ntoa::Obstacle<double>::point(V3(0.4, 0, 1)), 3000));
  CHECK_TRUE(track.at(90000).edges[0].a_m == V3(0.4, 0, 1));
}
