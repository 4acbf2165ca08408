// Simulator runs of the arms beyond the paper's PA10 (scenario "robot" and "task"), judged by KDL: the
// joint trajectory a run records is put through kdl_parser's chain of the robot's URDF (tests/support/urdf,
// typed from the maker's joint origins), and the tool it gives must follow the circle and, for a pose task,
// keep its initial orientation, with the escape acting in the null space that remains.
#include <string>

#include <kdl/chainfksolverpos_recursive.hpp>

#include "ntoa/sim/simulator.hpp"
#include "urdf_peer.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using namespace ntoa::sim;

struct KdlTrack {
  double position_m = 0;     // max |p_KDL(theta(t)) - r_d(t)|
  double orientation_rad = 0;  // max angle between R_KDL(theta(t)) and R_KDL(theta(0))
  ntoa::Vector3<double> start_m;  // p_KDL(theta(0))
};

KdlTrack track_in_kdl(const RunResult& r, const char* robot, const char* base, const char* tip) {
  const KDL::Chain chain = ntoa::test::urdf_chain(std::string(NTOA_SOURCE_DIR) + "/tests/support/urdf/" + robot + ".urdf", base, tip);
  KDL::ChainFkSolverPos_recursive fk(chain);
  const auto frame_at = [&](const Sample& s) {
    KDL::JntArray q(chain.getNrOfJoints());
    for (unsigned i = 0; i < chain.getNrOfJoints(); ++i) q(i) = s.theta_rad(static_cast<Eigen::Index>(i));
    KDL::Frame f;
    CHECK(fk.JntToCart(q, f) >= 0);
    return f;
  };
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

Scenario arm_scene(const std::string& json) {
  Scenario sc;
  std::string error;
  const bool parsed = parse_scenario(json, "arm scene", sc, error);
  if (!parsed) FAIL(error.c_str());
  return sc;
}

}  // namespace

TEST_GROUP(ArmRuns){};

TEST(ArmRuns, PandaPoseTaskFollowsTheCircleAndHoldsItsOrientationInKdlsChain) {
  // An obstacle beside the forearm's path: the escape acts (NTOA keeps 0.05 m where MVN does not), in the
  // one-dimensional null space the pose task leaves, so the tool neither leaves the circle nor turns.
  Scenario sc;
  CHECK_TRUE(extended_scenario("panda_pose_point", sc));
  RunOptions o;
  const RunResult ntoa = run_simulation(sc, o);
  CHECK_TRUE(ntoa.outcome == Outcome::ok);
  STRCMP_EQUAL("pose", ntoa.task.c_str());
  LONGS_EQUAL(7, ntoa.joints);
  const KdlTrack k = track_in_kdl(ntoa, "panda", "base_link", "flange");
  std::printf("\n  Panda pose task, NTOA: d_m %.4f m, tool off the circle %.1e m, turned %.1e rad (KDL)", ntoa.min_distance_m,
              k.position_m, k.orientation_rad);
  CHECK(ntoa.min_distance_m > sc.safety_distance_m);
  CHECK(k.position_m < 1e-9);
  CHECK(k.orientation_rad < 1e-9);
  CHECK(ntoa.mav_orientation_error_rad.maxCoeff() < 1e-9);
  // The start the JSON reports is KDL's tool position at theta(0).
  CHECK((ntoa.start_position_m - k.start_m).norm() < 1e-12);

  o.scheme = ntoa::SchemeKind::mvn;
  const RunResult mvn = run_simulation(sc, o);
  CHECK(mvn.min_distance_m < sc.safety_distance_m);
}

TEST(ArmRuns, PoseTaskInEveryScalarAtOneKilohertz) {
  const Scenario sc = arm_scene(R"({"robot": "panda", "task": "pose", "path": {"radius_m": 0.1}, "kp": 20, "ki": 20})");
  RunOptions o;
  o.mode = Mode::discrete;
  for (ntoa::ScalarKind scalar : {ntoa::ScalarKind::double_, ntoa::ScalarKind::float_, ntoa::ScalarKind::fixed}) {
    o.scalar = scalar;
    const RunResult r = run_simulation(sc, o);
    const KdlTrack k = track_in_kdl(r, "panda", "base_link", "flange");
    std::printf("\n  Panda pose task, 1 kHz, %s: tool off the circle %.1e m, turned %.1e rad (KDL)", ntoa::to_string(scalar),
                k.position_m, k.orientation_rad);
    CHECK_TRUE(r.outcome == Outcome::ok);
    CHECK(k.position_m < 2e-5);
    CHECK(k.orientation_rad < 2e-5);
  }
}

TEST(ArmRuns, Ur5eWithSixJointsFollowsTheCircleInKdlsChain) {
  Scenario sc;
  CHECK_TRUE(extended_scenario("ur5e_position_elbow", sc));
  const RunResult r = run_simulation(sc, RunOptions{});
  CHECK_TRUE(r.outcome == Outcome::ok);
  LONGS_EQUAL(6, r.joints);
  LONGS_EQUAL(6, static_cast<long>(r.samples.front().theta_rad.size()));
  LONGS_EQUAL(12, static_cast<long>(r.samples.front().link_ends_m.size()));
  const KdlTrack k = track_in_kdl(r, "ur5e", "base_link_inertia", "wrist_3_tip");
  std::printf("\n  UR5e position task, NTOA: d_m %.4f m, tool off the circle %.1e m (KDL)", r.min_distance_m, k.position_m);
  CHECK(r.min_distance_m > sc.safety_distance_m);
  CHECK(k.position_m < 1e-9);
}

TEST(ArmRuns, PandaPoseTaskPassesTheWindowAtOneKilohertz) {
  // The window the forearm passes: MVN comes within 0.05 m, NTOA (with a stronger escape than the paper's)
  // keeps it, and the tool keeps its orientation.
  Scenario sc;
  CHECK_TRUE(extended_scenario("panda_pose_window", sc));
  RunOptions o;
  o.mode = Mode::discrete;
  const RunResult ntoa = run_simulation(sc, o);
  const KdlTrack k = track_in_kdl(ntoa, "panda", "base_link", "flange");
  std::printf("\n  Panda pose task through the window, NTOA 1 kHz: d_m %.4f m, turned %.1e rad (KDL)", ntoa.min_distance_m,
              k.orientation_rad);
  CHECK_TRUE(ntoa.outcome == Outcome::ok);
  CHECK(ntoa.min_distance_m > sc.safety_distance_m);
  CHECK(k.orientation_rad < 2e-5);
  o.scheme = ntoa::SchemeKind::mvn;
  CHECK_TRUE(run_simulation(sc, o).outcome == Outcome::safety_violation);
}

TEST(ArmRuns, BusRunsAndNullSpaceRefusalsNameTheirField) {
  RunOptions o;
  o.mode = Mode::discrete;
  o.bus = Bus::loopback;
  const RunResult ur = run_simulation(arm_scene(R"({"robot": "ur5e"})"), o);
  CHECK_TRUE(ur.input_rejected);
  CHECK(ur.reason.rfind("robot: ur5e has 6 joints and 6 links", 0) == 0);
  const RunResult pose = run_simulation(arm_scene(R"({"robot": "iiwa14", "task": "pose"})"), o);
  CHECK_TRUE(pose.input_rejected);
  CHECK(pose.reason.rfind("task: ", 0) == 0);
  // A 6-joint arm with a pose task has no null space: refused with kappa from the command line too.
  o = RunOptions{};
  o.kappa = 1.0;
  const Scenario ur5e_pose = arm_scene(R"({"robot": "ur5e", "task": "pose", "path": {"radius_m": 0.1}})");
  const RunResult none = run_simulation(ur5e_pose, o);
  CHECK_TRUE(none.input_rejected);
  CHECK(none.reason.rfind("task: a pose task on the ur5e (6 joints) leaves no null space", 0) == 0);
  // Without the escape (MVN) the same scene runs, and tracks position and orientation.
  o.scheme = ntoa::SchemeKind::mvn;
  const RunResult mvn = run_simulation(ur5e_pose, o);
  CHECK_TRUE(mvn.outcome == Outcome::ok);
  CHECK(mvn.mav_orientation_error_rad.maxCoeff() < 1e-9);
}

TEST(ArmRuns, PoseTaskGainsArePoleMatchedOnEveryRowAndItsOrientationJudged) {
  // kP = kI = 2500 at 1 kHz: beyond h kP = 1 the discrete loop pole-matches the gains, on the orientation
  // rows as on the position rows; a pose run whose orientation error passes the limit is diverged.
  Scenario sc;
  CHECK_TRUE(extended_scenario("panda_pose_point", sc));
  RunOptions o;
  o.mode = Mode::discrete;
  o.kp = o.ki = 2500;
  const RunResult r = run_simulation(sc, o);
  std::printf("\n  Panda pose task, kP = kI = 2500 at 1 kHz: MAV e %.1e m, MAV e_o %.1e rad", r.mav_error_m.maxCoeff(),
              r.mav_orientation_error_rad.maxCoeff());
  CHECK_TRUE(r.gains_mapped);
  CHECK_TRUE(r.outcome == Outcome::ok);
  CHECK(r.mav_orientation_error_rad.maxCoeff() < 1e-5);
  sc.divergence_limit_rad = 1e-9;
  const RunResult tight = run_simulation(sc, o);
  CHECK_TRUE(tight.outcome == Outcome::diverged);
  CHECK(tight.reason.rfind("orientation error diverged", 0) == 0);
}
