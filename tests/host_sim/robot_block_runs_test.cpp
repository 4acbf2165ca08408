// SPDX-License-Identifier: Apache-2.0
// Arms given in full as a scenario's robot block (docs/scenarios.md): the Panda typed from its data sheet and an
// 8-joint standard-DH arm with base and tool transforms run as KDL's chains of the same rows say (arm_runs.hpp),
// and every field of a block is checked by name.
#include "arm_runs.hpp"

using namespace ntoa::test;

namespace {

std::string scenario_error(const std::string& json) {
  Scenario sc;
  std::string error;
  CHECK_FALSE(parse_scenario(json, "block", sc, error));
  return error;
}

}  // namespace

TEST_GROUP(RobotBlocks){};

TEST(RobotBlocks, PandaTypedAsARobotBlockTracksItsPoseInKdlsChain) {
  // The data sheet's table in a scenario file is the arm of the maker's URDF: the pose task with the escape
  // acting follows the circle and holds the orientation in KDL's chain, with the built-in Panda's links.
  const std::string scene =
      std::string("{") + kPandaBlock + ", " + kPandaReady +
      R"(, "task": "pose", "path": {"radius_m": 0.1}, "obstacles": [{"type": "point", "position_m": [-0.002, 0.074, 0.67]}]})";
  const Scenario sc = arm_scene(scene);
  const RunResult r = run_simulation(sc, RunOptions{});
  CHECK_TRUE(r.outcome == Outcome::ok);
  STRCMP_EQUAL("my_panda", r.robot.c_str());
  LONGS_EQUAL(12, static_cast<long>(r.samples.front().link_ends_m.size()));  // 6 links: frames 1-2 and 5-6 coincide
  const KdlTrack k = track_in_kdl(r, "panda", "base_link", "flange");
  std::printf(
      "\n  Panda as a robot block, pose task, NTOA: d_m %.4f m, tool off the circle %.1e m, turned %.1e rad (KDL)",
      r.min_distance_m, k.position_m, k.orientation_rad);
  CHECK(r.min_distance_m > sc.safety_distance_m);
  CHECK(k.position_m < 1e-9);
  CHECK(k.orientation_rad < 1e-9);
  CHECK((r.start_position_m - k.start_m).norm() < 1e-12);
}

TEST(RobotBlocks, EightJointStandardDhBlockWithBaseAndToolTracksInKdlsDhChain) {
  const EightJointArm arm;
  const Scenario sc =
      arm_scene("{" + arm.json() + R"(, "theta0_rad": [0, 0.4, 0, -1.0, 0, 0.8, 0, 0], "path": {"radius_m": 0.1}})");
  for (const Mode mode : {Mode::continuous, Mode::discrete}) {
    RunOptions o;
    o.mode = mode;
    const RunResult r = run_simulation(sc, o);
    CHECK_TRUE(r.outcome == Outcome::ok);
    LONGS_EQUAL(8, r.joints);
    const KdlTrack k = track_in_chain(r, arm.chain());
    std::printf("\n  8-joint standard-DH block, %s: tool off the circle %.1e m, start off KDL's %.1e m",
                to_string(mode), k.position_m, (r.start_position_m - k.start_m).norm());
    CHECK((r.start_position_m - k.start_m).norm() < 1e-12);
    CHECK(k.position_m < (mode == Mode::continuous ? 1e-9 : 2e-5));
  }
}

TEST(RobotBlocks, RobotBlockFieldsAreCheckedByName) {
  const std::string panda = std::string("{") + kPandaBlock;
  CHECK(scenario_error(R"({"robot": {"convention": "modified", "joints": []}})")
            .find("robot.joints: expected an array of 6 to 8 joints") != std::string::npos);
  CHECK(scenario_error(R"({"robot": {"joints": []}})").find("robot.convention: missing") != std::string::npos);
  std::string inverted = panda + "}";
  inverted.replace(inverted.find("\"min_rad\": -3.0718"), 18, "\"min_rad\": -0.0500");
  CHECK(scenario_error(inverted).find("robot.joints[3]: min_rad must be less than max_rad") != std::string::npos);
  std::string links = panda;  // its last brace closes the robot object
  links.replace(links.rfind('}'), 1, R"(, "links": [{"from": 0, "to": 9}]})");
  links += "}";
  CHECK(scenario_error(links).find("robot.links[0].to: expected a frame from 0 (the base) to 8 (the tool)") !=
        std::string::npos);
  CHECK(scenario_error(panda + R"(, "theta0_rad": [0, 0, 0]})").find("theta0_rad: expected 7 numbers") !=
        std::string::npos);
  CHECK(scenario_error(panda + R"(, "tool_length_m": 0.1})").find("tool_length_m: applies to the pa10 only") !=
        std::string::npos);
  // A block on SocketCAN gets as far as the interface, like every built-in arm.
  RunOptions o;
  o.mode = Mode::discrete;
  o.bus = Bus::socketcan;
  o.can_interface = "ntoa-none0";
  const RunResult bus = run_simulation(arm_scene(panda + ", " + kPandaReady + "}"), o);
  CHECK_FALSE(bus.input_rejected());
  CHECK_FALSE(bus.bus.open_error.empty());
}
