// SPDX-License-Identifier: Apache-2.0
// arm_runs.hpp - what the arm-run tests judge a simulator run by (arm_runs_test.cpp, robot_block_runs_test.cpp):
// the run's joint trajectory put through kdl_parser's chain of the robot's URDF, the tool's largest distance from
// the circle and turn from its start, two runs' largest tool gap, a scenario parsed from its JSON, and the arms
// typed in full as robot blocks (the Panda from its data sheet, an 8-joint standard-DH arm with KDL's chain).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <kdl/frames.hpp>

#include <kdl/chain.hpp>

#include <kdl/chainfksolverpos_recursive.hpp>

#include "ntoa/sim/simulator.hpp"
#include "urdf_peer.hpp"
#include "run_compare.hpp"  // after urdf_peer.hpp: it brings CppUTest, whose macros redefine new

#include <CppUTest/TestHarness.h>

namespace ntoa::test {

using namespace ntoa::sim;

struct KdlTrack {
  double position_m = 0;          // max |p_KDL(theta(t)) - r_d(t)|
  double orientation_rad = 0;     // max angle between R_KDL(theta(t)) and R_KDL(theta(0))
  ntoa::Vector3<double> start_m;  // p_KDL(theta(0))
};

// The tool frames of a chain, by KDL's recursive solver, at the joints of a run's samples.
class ChainFrames {
 public:
  explicit ChainFrames(const KDL::Chain& chain) : chain_(chain), fk_(chain_) {}
  KDL::Frame at(const Sample& s) {
    KDL::JntArray q(chain_.getNrOfJoints());
    for (unsigned i = 0; i < chain_.getNrOfJoints(); ++i) q(i) = s.theta_rad(static_cast<Eigen::Index>(i));
    KDL::Frame f;
    CHECK(fk_.JntToCart(q, f) >= 0);
    return f;
  }

 private:
  KDL::Chain chain_;
  KDL::ChainFkSolverPos_recursive fk_;
};

inline KdlTrack track_in_chain(const RunResult& r, const KDL::Chain& chain) {
  ChainFrames frames(chain);
  const auto frame_at = [&](const Sample& s) { return frames.at(s); };
  const KDL::Frame start = frame_at(r.samples.front());
  KdlTrack k;
  k.start_m = ntoa::Vector3<double>(start.p.x(), start.p.y(), start.p.z());
  for (const Sample& s : r.samples) {
    const KDL::Frame f = frame_at(s);
    const ntoa::Vector3<double> p(f.p.x(), f.p.y(), f.p.z());
    k.position_m = std::max(k.position_m, (p - s.desired_m).norm());
    KDL::Vector axis;
    k.orientation_rad = std::max(k.orientation_rad, (start.M.Inverse() * f.M).GetRotAngle(axis, 1e-15));
  }
  return k;
}

inline KDL::Chain maker_chain(const char* robot, const char* base, const char* tip) {
  return ntoa::test::urdf_chain(std::string(NTOA_SOURCE_DIR) + "/tests/support/urdf/" + robot + ".urdf", base, tip);
}

inline KdlTrack track_in_kdl(const RunResult& r, const char* robot, const char* base, const char* tip) {
  return track_in_chain(r, maker_chain(robot, base, tip));
}

// How far apart two runs of one arm put its tool at equal sample times, in KDL's chain: the largest distance
// and the largest angle between the two tool frames.
struct KdlGap {
  double position_m = 0;
  double orientation_rad = 0;
};

inline KdlGap gap_in_chain(const RunResult& a, const RunResult& b, const KDL::Chain& chain) {
  ChainFrames frames(chain);
  const auto frame_at = [&](const Sample& s) { return frames.at(s); };
  LONGS_EQUAL(static_cast<long>(a.samples.size()), static_cast<long>(b.samples.size()));
  KdlGap g;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    DOUBLES_EQUAL(a.samples[i].t_s, b.samples[i].t_s, 1e-12);
    const KDL::Frame fa = frame_at(a.samples[i]), fb = frame_at(b.samples[i]);
    KDL::Vector axis;
    g.position_m = std::max(g.position_m, (fa.p - fb.p).Norm());
    g.orientation_rad = std::max(g.orientation_rad, (fa.M.Inverse() * fb.M).GetRotAngle(axis, 1e-15));
  }
  return g;
}

inline Scenario arm_scene(const std::string& json) {
  Scenario sc;
  std::string error;
  const bool parsed = parse_scenario(json, "arm scene", sc, error);
  if (!parsed) FAIL(error.c_str());
  return sc;
}

// The Panda typed from the data sheet's modified DH table (the issue's numbers), without "links": the
// default links join the frame origins that differ.
inline const char* const kPandaBlock = R"("robot": {"name": "my_panda", "convention": "modified", "joints": [
    {"a_m": 0, "alpha_rad": 0, "d_m": 0.333, "min_rad": -2.8973, "max_rad": 2.8973, "max_velocity_radps": 2.175, "max_acceleration_radps2": 15},
    {"a_m": 0, "alpha_rad": -1.5707963267948966, "d_m": 0, "min_rad": -1.7628, "max_rad": 1.7628, "max_velocity_radps": 2.175, "max_acceleration_radps2": 7.5},
    {"a_m": 0, "alpha_rad": 1.5707963267948966, "d_m": 0.316, "min_rad": -2.8973, "max_rad": 2.8973, "max_velocity_radps": 2.175, "max_acceleration_radps2": 10},
    {"a_m": 0.0825, "alpha_rad": 1.5707963267948966, "d_m": 0, "min_rad": -3.0718, "max_rad": -0.0698, "max_velocity_radps": 2.175, "max_acceleration_radps2": 12.5},
    {"a_m": -0.0825, "alpha_rad": -1.5707963267948966, "d_m": 0.384, "min_rad": -2.8973, "max_rad": 2.8973, "max_velocity_radps": 2.61, "max_acceleration_radps2": 15},
    {"a_m": 0, "alpha_rad": 1.5707963267948966, "d_m": 0, "min_rad": -0.0175, "max_rad": 3.7525, "max_velocity_radps": 2.61, "max_acceleration_radps2": 20},
    {"a_m": 0.088, "alpha_rad": 1.5707963267948966, "d_m": 0, "min_rad": -2.8973, "max_rad": 2.8973, "max_velocity_radps": 2.61, "max_acceleration_radps2": 20}],
  "tool": {"position_m": [0, 0, 0.107]}})";

inline const char* const kPandaReady =
    R"("theta0_rad": [0, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483])";

// An arm of 8 joints in standard DH with joint offsets, a base placed and turned in the world and a turned
// tool, and KDL's chain of the same table built from KDL's own DH frames (Frame::DH: Rz(theta) Tz(d) Tx(a)
// Rx(alpha)) and RPY rotations: an independent evaluation of the convention, the offsets and both transforms.
struct EightJointArm {
  double a[8] = {0, 0, 0.05, -0.05, 0, 0, 0, 0};
  double alpha[8] = {-1.5707963267948966, 1.5707963267948966, -1.5707963267948966, 1.5707963267948966,
                     -1.5707963267948966, 1.5707963267948966, -1.5707963267948966, 0};
  double d[8] = {0.3, 0, 0.35, 0, 0.3, 0, 0.1, 0.08};
  double offset[8] = {0, 0.3, 0, 0, 0, 0, 0, 0.2};
  double base_position[3] = {0.1, -0.05, 0.2}, base_rpy[3] = {0, 0, 0.5};
  double tool_position[3] = {0, 0.02, 0.1}, tool_rpy[3] = {0.2, 0, 0};

  std::string json() const {
    std::string s = R"("robot": {"name": "eight", "convention": "standard", "joints": [)";
    for (int i = 0; i < 8; ++i) {
      s += std::string(i ? ", " : "") + "{\"a_m\": " + std::to_string(a[i]) + ", \"alpha_rad\": " + number(alpha[i]) +
           ", \"d_m\": " + std::to_string(d[i]) + ", \"theta_offset_rad\": " + std::to_string(offset[i]) +
           R"(, "min_rad": -2.9, "max_rad": 2.9, "max_velocity_radps": 2, "max_acceleration_radps2": 10})";
    }
    return s + "], \"base\": " + transform(base_position, base_rpy) +
           ", \"tool\": " + transform(tool_position, tool_rpy) + "}";
  }
  KDL::Chain chain() const {
    KDL::Chain c;
    c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), frame(base_position, base_rpy)));
    for (int i = 0; i < 8; ++i)
      c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(a[i], alpha[i], d[i], offset[i])));
    c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), frame(tool_position, tool_rpy)));
    return c;
  }

 private:
  static std::string number(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
  }
  static std::string transform(const double (&p)[3], const double (&rpy)[3]) {
    return "{\"position_m\": [" + number(p[0]) + ", " + number(p[1]) + ", " + number(p[2]) + "], \"rpy_rad\": [" +
           number(rpy[0]) + ", " + number(rpy[1]) + ", " + number(rpy[2]) + "]}";
  }
  static KDL::Frame frame(const double (&p)[3], const double (&rpy)[3]) {
    return KDL::Frame(KDL::Rotation::RPY(rpy[0], rpy[1], rpy[2]), KDL::Vector(p[0], p[1], p[2]));
  }
};

}  // namespace ntoa::test
