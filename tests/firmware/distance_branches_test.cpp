// SPDX-License-Identifier: Apache-2.0
// The damper mode's distance branches (avoidance/distance_branches.hpp): the branch list keeps the nearest
// pairs once, in distance order, and the branches inside the influence distance are exactly those a brute-force
// search over the link and edge segments finds.
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "ntoa/avoidance/distance_branches.hpp"
#include "ntoa/robots/pa10.hpp"
#include "ntoa/task/paper_scenes.hpp"
#include "clearance_window.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using V3 = ntoa::Vector3<double>;
using Q = ntoa::Vector<double, 7>;
using ntoa::test::clearance_window;

}  // namespace

TEST_GROUP(DistanceBranches){};

TEST(DistanceBranches, TheBranchListKeepsTheNearestPairsOnceInDistanceOrder) {
  const auto branch = [](double d, double x) {
    ntoa::CriticalPoint<double> p;
    p.link = 1;
    p.on_link_m = V3(x, 0, 0);
    p.on_obstacle_m = V3(x, 0, -d);
    p.distance_m = p.axis_distance_m = d;
    return p;
  };
  ntoa::DistanceBranches<double, 3> list;
  for (const auto& p : {branch(0.10, 0.0), branch(0.05, 0.1), branch(0.20, 0.2), branch(0.07, 0.3),
                        branch(0.05, 0.1 + 2e-6), branch(0.30, 0.4)}) {
    list.offer(p);
  }
  LONGS_EQUAL(3, list.size());
  DOUBLES_EQUAL(0.05, list[0].distance_m, 0);
  DOUBLES_EQUAL(0.07, list[1].distance_m, 0);
  DOUBLES_EQUAL(0.10, list[2].distance_m, 0);
  LONGS_EQUAL(2, list.dropped());        // 0.20 (evicted by 0.07) and 0.30; the second 0.05 is the same pair
  list.offer(branch(0.05, 0.1 + 2e-5));  // 20 um along: another pair
  LONGS_EQUAL(3, list.size());
  DOUBLES_EQUAL(0.07, list[2].distance_m, 0);
  LONGS_EQUAL(3, list.dropped());
  list.clear();
  LONGS_EQUAL(0, list.size());
  LONGS_EQUAL(0, list.dropped());
}

namespace {
// A point's nearest point on segment [a, b], by its own projection (not the firmware's geometry).
V3 nearest_on(const V3& a, const V3& b, const V3& p) {
  const V3 d = b - a;
  const double u = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return a + u * d;
}
// The distance of two segments, by golden-section search over the first one's parameter (the distance to a
// segment is convex along the other), each point's partner by projection.
double segment_distance(const V3& a, const V3& b, const V3& c, const V3& d) {
  const auto at = [&](double u) {
    const V3 p = a + u * (b - a);
    return (p - nearest_on(c, d, p)).norm();
  };
  double lo = 0, hi = 1;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 200; ++i) {
    const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    if (at(x1) < at(x2)) {
      hi = x2;
    } else {
      lo = x1;
    }
  }
  return std::min({at(0.5 * (lo + hi)), at(0.0), at(1.0)});
}

struct Branch {
  int link;
  V3 on_link, on_edge;
  double distance_m;
  bool nearest_pair;  // the segments' nearest pair: its points are not unique where they are near parallel
};

// The five branches of every link and window edge inside the influence distance, by projection and search.
std::vector<Branch> brute_force_branches(const ntoa::Pa10Model<double>& model, const ntoa::ChainPose<double, 7>& pose,
                                         const ntoa::Obstacle<double>& window, double influence_m) {
  std::vector<Branch> out;
  for (int l = 0; l < model.link_count(); ++l) {
    const auto& link = model.links[static_cast<std::size_t>(l)];
    const ntoa::Segment<double> seg = ntoa::link_segment_in_world(pose, link);
    const double radii = link.radius_m + window.radius_m;
    for (int e = 0; e < window.edge_count; ++e) {
      const auto& edge = window.edges[static_cast<std::size_t>(e)];
      const double pair = segment_distance(seg.a_m, seg.b_m, edge.a_m, edge.b_m) - radii;
      if (pair < influence_m) out.push_back({l, V3::Zero(), V3::Zero(), pair, true});
      for (const auto& b : {std::make_pair(seg.a_m, nearest_on(edge.a_m, edge.b_m, seg.a_m)),
                            std::make_pair(seg.b_m, nearest_on(edge.a_m, edge.b_m, seg.b_m)),
                            std::make_pair(nearest_on(seg.a_m, seg.b_m, edge.a_m), edge.a_m),
                            std::make_pair(nearest_on(seg.a_m, seg.b_m, edge.b_m), edge.b_m)}) {
        const double d = (b.first - b.second).norm() - radii;
        if (d < influence_m) out.push_back({l, b.first, b.second, d, false});
      }
    }
  }
  return out;
}

double gap(const ntoa::CriticalPoint<double>& p, const Branch& b) {
  return std::max((p.on_link_m - b.on_link).cwiseAbs().maxCoeff(), (p.on_obstacle_m - b.on_edge).cwiseAbs().maxCoeff());
}
}  // namespace

// collect_distance_branches against the five branches of every link and window edge computed here by
// projection and search, on random PA10 poses near the window: every end-to-segment branch inside the
// influence distance is in the list at its distance (or within 10 um of a pair that is), every nearest pair
// inside it has a listed pair of its link at its distance, and every listed pair is one of these.
TEST(DistanceBranches, TheBranchesInsideTheInfluenceDistanceAreThoseABruteForceFinds) {
  const ntoa::Pa10Model<double> model = ntoa::pa10_model<double>();
  ntoa::ObstacleSet<double, 1> obstacles;
  obstacles.add(clearance_window());
  const double influence = 0.2;
  std::mt19937_64 rng(23);
  std::normal_distribution<double> normal(0.0, 0.25);
  long total = 0;
  double worst = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Q theta = ntoa::paper_initial_joints();
    for (int j = 0; j < 7; ++j) theta(j) += normal(rng);
    ntoa::ChainPose<double, 7> pose;
    ntoa::forward_kinematics(model, theta, pose);
    ntoa::CriticalPointSet<double, ntoa::Pa10Model<double>::kLinks, 1> points;
    ntoa::find_critical_points(model, pose, obstacles, points);
    ntoa::DistanceBranches<double, 128> list;
    ntoa::collect_distance_branches(model, pose, obstacles, points, influence, list);
    const std::vector<Branch> expected = brute_force_branches(model, pose, obstacles[0], influence);
    for (const Branch& b : expected) {
      double best = 1e9;
      for (int k = 0; k < list.size(); ++k) {
        if (list[k].link != b.link) continue;
        if (b.nearest_pair || gap(list[k], b) < 1e-5 + 1e-9)
          best = std::min(best, std::fabs(list[k].distance_m - b.distance_m));
      }
      CHECK(best < 1e-6);
      worst = std::max(worst, best);
    }
    for (int k = 0; k < list.size(); ++k) {
      bool found = false;
      for (const Branch& b : expected) {
        found =
            found || (b.link == list[k].link &&
                      (b.nearest_pair ? std::fabs(list[k].distance_m - b.distance_m) < 1e-9 : gap(list[k], b) < 1e-9));
      }
      CHECK_TRUE(found);
    }
    LONGS_EQUAL(0, list.dropped());
    total += list.size();
  }
  std::printf(
      "\n  300 PA10 poses near the window: %ld branches inside 0.2 m, as the brute force finds them (max |d - d_ref| "
      "%.1e m)",
      total, worst);
  CHECK(total > 300);
}
