// SPDX-License-Identifier: Apache-2.0
// Closest points point-segment, segment-segment and link-window against brute-force sampling, plus the
// parallel, collinear and zero-length cases that break naive formulas.
#include "ntoa/geometry/obstacle.hpp"
#include "ntoa/scalar/fixed_math.hpp"
#include "random_matrices.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using V3 = ntoa::Vector3<double>;
using Seg = ntoa::Segment<double>;

constexpr int kSamples = 300;

double brute_force_segment_segment(const Seg& s1, const Seg& s2) {
  double best = 1e300;
  for (int i = 0; i <= kSamples; ++i) {
    const V3 p = s1.a_m + (s1.b_m - s1.a_m) * (double(i) / kSamples);
    for (int k = 0; k <= kSamples; ++k) {
      best = std::min(best, (p - (s2.a_m + (s2.b_m - s2.a_m) * (double(k) / kSamples))).norm());
    }
  }
  return best;
}

V3 random_point(ntoa::test::Random& rng) { return {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)}; }

// The reported points lie on their segments and their distance is the reported one.
void check_consistent(const ntoa::ClosestPoints<double>& c, const Seg& s1, const Seg& s2) {
  DOUBLES_EQUAL((c.on_first_m - c.on_second_m).norm(), c.distance_m, 1e-15);
  for (const auto& [seg, p] : {std::pair<Seg, V3>{s1, c.on_first_m}, std::pair<Seg, V3>{s2, c.on_second_m}}) {
    const V3 d = seg.b_m - seg.a_m;
    const double along = d.squaredNorm() > 0 ? (p - seg.a_m).dot(d) / d.squaredNorm() : 0.0;
    CHECK(along >= -1e-12 && along <= 1 + 1e-12);
    CHECK((seg.a_m + along * d - p).norm() < 1e-12);
  }
}

void check_against_brute_force(const Seg& s1, const Seg& s2) {
  const ntoa::ClosestPoints<double> c = ntoa::closest_segment_segment(s1, s2);
  const double brute = brute_force_segment_segment(s1, s2);
  // Never worse than any sample, and within the sampling resolution of the sampled minimum.
  const double resolution = ((s1.b_m - s1.a_m).norm() + (s2.b_m - s2.a_m).norm()) / kSamples;
  CHECK(c.distance_m <= brute + 1e-12);
  CHECK(c.distance_m >= brute - resolution);
  check_consistent(c, s1, s2);
}

}  // namespace

TEST_GROUP(Geometry){};

TEST(Geometry, RandomSegmentPairsMatchBruteForce) {
  ntoa::test::Random rng(31);
  for (int n = 0; n < 300; ++n)
    check_against_brute_force({random_point(rng), random_point(rng)}, {random_point(rng), random_point(rng)});
}

TEST(Geometry, ParallelCollinearAndDegenerateSegments) {
  ntoa::test::Random rng(32);
  for (int n = 0; n < 100; ++n) {
    const V3 a = random_point(rng), d = random_point(rng), offset = random_point(rng);
    check_against_brute_force({a, a + d}, {a + offset, a + offset + 0.7 * d});   // parallel
    check_against_brute_force({a, a + d}, {a + 0.3 * d, a + 1.6 * d});           // collinear, overlapping
    check_against_brute_force({a, a + d}, {a + 1.5 * d, a + 2.5 * d});           // collinear, apart
    check_against_brute_force({a, a + d}, {a + offset, a + offset - 1e-9 * d});  // nearly a point
    check_against_brute_force({a, a}, {a + offset, a + offset + d});             // first is a point
    check_against_brute_force({a + offset, a + offset + d}, {a, a});             // second is a point
    check_against_brute_force({a, a}, {a + offset, a + offset});                 // both points
  }
}

TEST(Geometry, PointSegmentMatchesBruteForce) {
  ntoa::test::Random rng(33);
  for (int n = 0; n < 1000; ++n) {
    const Seg s{random_point(rng), random_point(rng)};
    const V3 p = random_point(rng);
    const ntoa::ClosestPoints<double> c = ntoa::closest_segment_point(s, p);
    double brute = 1e300;
    for (int i = 0; i <= 10000; ++i) brute = std::min(brute, (s.a_m + (s.b_m - s.a_m) * (i / 10000.0) - p).norm());
    CHECK(c.distance_m <= brute + 1e-12);
    CHECK(c.distance_m >= brute - (s.b_m - s.a_m).norm() / 10000.0);
    CHECK_TRUE(c.on_second_m == p);
  }
}

TEST(Geometry, WindowIsTheNearestOfItsFourEdges) {
  const auto window = ntoa::Obstacle<double>::window_in_plane_z(1.15, -0.45, 0.14, -0.25, 0.17);
  CHECK_TRUE(window.is_valid());
  LONGS_EQUAL(4, window.edge_count);
  ntoa::test::Random rng(34);
  for (int n = 0; n < 200; ++n) {
    const Seg link{V3(rng.uniform(-0.6, 0.3), rng.uniform(-0.4, 0.3), rng.uniform(0.8, 1.5)),
                   V3(rng.uniform(-0.6, 0.3), rng.uniform(-0.4, 0.3), rng.uniform(0.8, 1.5))};
    double brute = 1e300;
    for (int e = 0; e < 4; ++e)
      brute = std::min(brute, brute_force_segment_segment(link, window.edges[static_cast<std::size_t>(e)]));
    const double d = ntoa::closest_to_obstacle(link, window).distance_m;
    CHECK(d <= brute + 1e-12);
    CHECK(d >= brute - 2.0 / kSamples);
  }
  // A vertical link through the middle of the opening: the nearest edge is the closer long side.
  const Seg through{V3(-0.15, -0.04, 1.0), V3(-0.15, -0.04, 1.3)};
  DOUBLES_EQUAL(0.21, ntoa::closest_to_obstacle(through, window).distance_m, 1e-12);
}

TEST(Geometry, BoxGapIsALowerBoundOfTheSquaredDistance) {
  ntoa::test::Random rng(35);
  int tight = 0;
  for (int n = 0; n < 2000; ++n) {
    const Seg s1{random_point(rng), random_point(rng)};
    const Seg s2{random_point(rng) + V3(rng.uniform(-2, 2), 0, 0), random_point(rng)};
    const double d = ntoa::closest_segment_segment(s1, s2).distance_m;
    const double gap_sq = ntoa::box_gap_sq(s1, s2);
    CHECK(gap_sq <= d * d + 1e-15);
    if (gap_sq > 0.5 * d * d) ++tight;
  }
  CHECK(tight > 0);  // the bound is not trivially zero
  // Boxes apart along one axis only: the gap is that axis' distance.
  DOUBLES_EQUAL(0.09, ntoa::box_gap_sq(Seg{V3(0, 0, 0), V3(1, 0, 0)}, Seg{V3(0.5, 0.3, -1), V3(0.5, 0.3, 1)}), 1e-15);
}

// Skipping edges by their box gap gives the same nearest edge and distance as trying all four.
template <typename Scalar>
void check_pruned_window_search(int seed, double tolerance) {
  const auto window = ntoa::Obstacle<double>::window_in_plane_z(1.15, -0.45, 0.14, -0.25, 0.17).cast<Scalar>();
  ntoa::test::Random rng(static_cast<std::uint64_t>(seed));
  for (int n = 0; n < 2000; ++n) {
    const ntoa::Segment<Scalar> link{
        ntoa::scalar_cast<Scalar>(V3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0, 2))),
        ntoa::scalar_cast<Scalar>(V3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0, 2)))};
    double exhaustive = 1e300;
    for (int e = 0; e < 4; ++e) {
      exhaustive = std::min(
          exhaustive,
          ntoa::to_double(ntoa::closest_segment_segment(link, window.edges[static_cast<std::size_t>(e)]).distance_m));
    }
    const ntoa::ClosestPoints<Scalar> c = ntoa::closest_to_obstacle(link, window);
    DOUBLES_EQUAL(exhaustive, ntoa::to_double(c.distance_m), tolerance);
    DOUBLES_EQUAL(ntoa::to_double(c.distance_m), ntoa::to_double((c.on_first_m - c.on_second_m).norm()), tolerance);
  }
}

TEST(Geometry, PrunedWindowSearchFindsTheNearestEdge) {
  check_pruned_window_search<double>(36, 1e-15);
  check_pruned_window_search<ntoa::Q32>(37, 1e-9);
}

// Segments too short for a representable reciprocal length are points: no saturation in Q31.32 (a
// 20 um segment would need 1 / |d|^2 = 2.5e9 > 2^31), no Inf or NaN for a subnormal length in double.
TEST(Geometry, VeryShortSegmentsAreTreatedAsPoints) {
  ntoa::Q32::clear_saturation();
  const ntoa::Segment<ntoa::Q32> link{ntoa::scalar_cast<ntoa::Q32>(V3(0, 0, 0)),
                                      ntoa::scalar_cast<ntoa::Q32>(V3(0, 0, 1))};
  const ntoa::Segment<ntoa::Q32> tiny{ntoa::scalar_cast<ntoa::Q32>(V3(0.3, 0, 0.5)),
                                      ntoa::scalar_cast<ntoa::Q32>(V3(0.3, 2e-5, 0.5))};
  const ntoa::ClosestPoints<ntoa::Q32> c = ntoa::closest_segment_segment(link, tiny);
  DOUBLES_EQUAL(0.3, ntoa::to_double(c.distance_m), 1e-5);
  CHECK_FALSE(ntoa::Q32::saturation_occurred());
  const double sub = 1e-310;
  const ntoa::ClosestPoints<double> d =
      ntoa::closest_segment_segment(Seg{V3(0, 0, 0), V3(sub, 0, 0)}, Seg{V3(0, sub, 0), V3(0, 2 * sub, 0)});
  CHECK(std::isfinite(d.distance_m) && ntoa::all_finite(d.on_first_m) && ntoa::all_finite(d.on_second_m));
}

TEST(Geometry, ObstacleSetRejectsOverflowAndMalformedObstacles) {
  ntoa::ObstacleSet<double, 2> set;
  CHECK_TRUE(set.add(ntoa::Obstacle<double>::point(V3(1, 2, 3))));
  CHECK_FALSE(set.add(ntoa::Obstacle<double>::point(V3(std::nan(""), 0, 0))));
  CHECK_TRUE(set.add(ntoa::Obstacle<double>::segment(V3(0, 0, 0), V3(1, 0, 0))));
  CHECK_FALSE(set.add(ntoa::Obstacle<double>::point(V3(0, 0, 0))));  // full
  LONGS_EQUAL(2, set.size());
}
