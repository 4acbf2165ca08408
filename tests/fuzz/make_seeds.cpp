// SPDX-License-Identifier: Apache-2.0
// Writes the seed corpora of the fuzz targets (tests/fuzz/run_fuzz.sh calls it before each run):
//   frames/   valid frames of every message from the protocol's encoders, and the frame stream a loopback
//             run puts on the bus (what candump records on a real bus), in the target's input format;
//   app/      operation sequences for the receive path: quiet cycles, protected states, arbitrary frames,
//             protected cell frames (setpoints and obstacle updates);
//   step/     the paper's start, the circle's points, a stretched (singular) arm, NaN / Inf / huge values, the window moving;
//   scenario/ the built-in scenes as JSON (written by hand below) and the test suite's scenario files.
// Usage: ntoa-fuzz-seeds <dir> <scenario files...>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "ntoa/app/control_loop.hpp"
#include "ntoa/protocol/cell_messages.hpp"
#include "ntoa/hal/loopback_bus.hpp"
#include "ntoa/sim/drive_emulator.hpp"
#include "ntoa/task/paper_scenes.hpp"
#include "fake_clock.hpp"

namespace {

using Bytes = std::vector<std::uint8_t>;

void write(const std::string& path, const Bytes& b) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

void append_frame(Bytes& b, std::uint16_t id, const std::uint8_t* payload, std::size_t n) {
  b.push_back(static_cast<std::uint8_t>(id & 0xFF));
  b.push_back(static_cast<std::uint8_t>(id >> 8));
  b.push_back(static_cast<std::uint8_t>(n));
  b.insert(b.end(), payload, payload + n);
}

void append_double(Bytes& b, double v) {
  std::uint8_t raw[8];
  std::memcpy(raw, &v, sizeof raw);
  b.insert(b.end(), raw, raw + 8);
}

// A short loopback run (controller and drives) with every frame recorded from a listening node.
Bytes recorded_bus_stream(int cycles) {
  static ntoa::hal::LoopbackBus<9, 64> bus;
  ntoa::test::FakeClock clock;
  ntoa::app::ControlLoop<ntoa::Pa10Model<double>, 1> loop(bus.port(0), clock);
  ntoa::ObstacleSet<double, 1> obstacles;
  obstacles.add(ntoa::paper_window_obstacle());
  const auto model = ntoa::pa10_model<double>();
  loop.configure(model, ntoa::SchemeParams<double>::ntoa(10, 10, 1.0, ntoa::paper_escape_profile()), obstacles, {});
  std::vector<ntoa::sim::DriveEmulator> drives;
  drives.reserve(7);
  for (int j = 0; j < 7; ++j) {
    ntoa::sim::DriveConfig dc;
    dc.velocity_limit_radps = model.joint_velocity_max_radps(j);
    drives.emplace_back(j + 1, bus.port(1 + j), ntoa::paper_initial_joints()(j), dc);
    drives.back().boot();
  }
  auto& listener = bus.port(8);
  Bytes out;
  const auto r_d = ntoa::paper_circle().position_m(0.0);
  for (int c = 0; c < cycles; ++c) {
    loop.begin_cycle();
    for (auto& d : drives) d.poll();
    loop.finish_cycle(r_d, ntoa::Vector3<double>::Zero(), 0.001);
    for (auto& d : drives) d.poll();
    ntoa::hal::CanFrame f;
    while (listener.receive(f) == ntoa::hal::CanStatus::ok)
      append_frame(out, static_cast<std::uint16_t>(f.id), f.data, f.length);
  }
  return out;
}

void frame_seeds(const std::string& dir) {
  using namespace ntoa::protocol;
  std::uint8_t state[kJointStateBytes];
  encode_joint_state({ntoa::ScalarTraits<double>::to_binary_fraction(0.5, kPositionFractionBits), 12}, state);
  E2eProtector(kJointStateBase + 1).protect(state, sizeof state, 3);
  Bytes b;
  append_frame(b, kJointStateBase + 1, state, sizeof state);
  write(dir + "/joint_state", b);
  JointCommandWire w{};
  for (int j = 0; j < kJoints; ++j) w.velocity_q28[j] = (j - 3) * (1 << 26);
  std::uint8_t command[kJointCommandBytes];
  encode_joint_command(w, command);
  E2eLongProtector(kJointCommandId).protect(command, sizeof command, 5);
  b.clear();
  append_frame(b, kJointCommandId, command, sizeof command);
  write(dir + "/joint_command", b);
  write(dir + "/recorded_bus", recorded_bus_stream(12));
}

Bytes cell_seed(bool pose);

void app_seeds(const std::string& dir) {
  using namespace ntoa::protocol;
  write(dir + "/quiet", Bytes(40, 0));  // op 0: nothing injected, the loop runs
  Bytes states;
  for (int c = 0; c < 20; ++c) {
    const std::uint8_t joint = static_cast<std::uint8_t>(c % 7);
    states.insert(states.end(), {0x05, joint, 0x00, 0x00, 0x00, 0x80, 0x00, 0x00, 0x00, 0x00, 0x08, 0x00});
  }
  write(dir + "/protected_states", states);
  Bytes stream = recorded_bus_stream(4);
  Bytes arbitrary;
  for (std::size_t at = 0; at + 3 <= stream.size() && arbitrary.size() < 600;) {
    const std::size_t n = stream[at + 2];
    arbitrary.push_back(0x01);  // one arbitrary frame this cycle
    arbitrary.insert(arbitrary.end(), {stream[at], stream[at + 1], static_cast<std::uint8_t>(n > 8 ? (0x80 | n) : n)});
    arbitrary.insert(arbitrary.end(), stream.begin() + static_cast<long>(at + 3),
                     stream.begin() + static_cast<long>(at + 3 + n));
    at += 3 + n;
  }
  write(dir + "/replayed_frames", arbitrary);
  write(dir + "/silence", Bytes{0x08, 0x18, 0x00, 0x08, 0x00, 0x00, 0x00, 0x00});
  // The loop on the bus's inputs (first byte odd): each cycle one protected cell frame (op 0x41), a
  // setpoint at the paper's start or a point obstacle 0.2 m beside it, then the SYNC byte and the counter.
  // The pose task's seed (first byte 0x43: its bit 1 set) has three frames in its first cycle, and its
  // setpoints carry the identity orientation (a unit quaternion, 2^30 in w) at rest.
  write(dir + "/cell_frames", cell_seed(false));
  write(dir + "/cell_pose_frames", cell_seed(true));
}

Bytes cell_seed(bool pose) {
  using namespace ntoa::protocol;
  Bytes cell;
  for (int c = 0; c < 24; ++c) {
    const bool setpoint = c % 2 == 0;
    if (pose && c == 0)
      cell.push_back(0x43);
    else if (!pose || c > 2)
      cell.push_back(0x41);
    cell.push_back(setpoint ? 1 : 0);
    std::uint8_t payload[kTaskSetpointBytes] = {};
    const ntoa::Vector3<double> tool = ntoa::paper_circle().position_m(0.0),
                                point = tool + ntoa::Vector3<double>(0.0, 0.2, 0.0);
    if (setpoint) {
      TaskSetpointWire w;
      w.sequence = static_cast<std::uint16_t>(c);
      w.lead_us = 2000;
      for (int i = 0; i < 3; ++i) w.position_q28[i] = cell_wire_q28(tool(i));
      if (pose) {  // the tool's own orientation, turning about z at 0.5 rad/s: the knots' segments and, past the last, the braking run
        ntoa::ChainPose<double, 7> chain;
        ntoa::forward_kinematics(ntoa::pa10_model<double>(), ntoa::paper_initial_joints(), chain);
        const auto q = ntoa::quaternion_of(chain.end_effector_rotation());
        const double components[4] = {q.w, q.x, q.y, q.z};
        for (int i = 0; i < 4; ++i)
          w.orientation_q30[i] =
              static_cast<std::int32_t>(std::llround(std::ldexp(components[i], kQuaternionFractionBits)));
        w.angular_velocity_q28[2] = 1 << 27;
      }
      encode_task_setpoint(w, payload);
    } else {
      ObstacleUpdateWire w;
      for (int i = 0; i < 3; ++i) w.a_q28[i] = w.b_q28[i] = cell_wire_q28(point(i));
      std::uint8_t update[kObstacleUpdateBytes];
      encode_obstacle_update(w, update);
      std::memcpy(payload, update, sizeof update);
    }
    cell.insert(cell.end(), payload, payload + (setpoint ? kTaskSetpointBytes : kObstacleUpdateBytes));
    cell.push_back(0x00);                          // this cycle's SYNC
    cell.push_back(static_cast<std::uint8_t>(c));  // the counter
  }
  return cell;
}

void step_seeds(const std::string& dir) {
  const auto theta0 = ntoa::paper_initial_joints();
  const auto path = ntoa::paper_circle();
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const auto seed = [&](const std::string& name, const ntoa::Vector<double, 7>& theta, const ntoa::Vector3<double>& r_d,
                        double extra, const ntoa::Vector3<double>& obstacle_velocity = ntoa::Vector3<double>::Zero()) {
    Bytes b;
    for (int i = 0; i < 7; ++i) append_double(b, theta(i));
    for (int i = 0; i < 3; ++i) append_double(b, r_d(i));
    for (int i = 0; i < 3; ++i) append_double(b, 0.0);
    for (int i = 0; i < 3; ++i) append_double(b, extra);
    for (int i = 0; i < 21; ++i) append_double(b, std::sin(0.3 * i + extra));
    for (int i = 0; i < 3; ++i) append_double(b, obstacle_velocity(i));
    write(dir + "/" + name, b);
  };
  seed("paper_start", theta0, path.position_m(0.0), 0.0);
  for (int k = 1; k <= 4; ++k)
    seed("circle_" + std::to_string(k), theta0, path.position_m(path.duration_s * k / 5.0), 0.0);
  seed("stretched", ntoa::Vector<double, 7>::Zero(), ntoa::Vector3<double>(0, 0, 1.5), 0.0);
  ntoa::Vector<double, 7> bad = theta0;
  bad(3) = nan;
  seed("nan_joint", bad, path.position_m(0.0), 0.0);
  seed("inf_integral", theta0, path.position_m(0.0), inf);
  seed("huge", theta0 * 1e300, path.position_m(0.0), 1e300);
  // The window moving: down onto the arm at 0.3 m/s, faster than the arm can retreat, and not finite.
  seed("window_coming_down", theta0, path.position_m(0.0), 0.0, ntoa::Vector3<double>(0, 0, -0.3));
  seed("window_too_fast", theta0, path.position_m(0.0), 0.0, ntoa::Vector3<double>(0, 0, -50));
  seed("window_velocity_nan", theta0, path.position_m(0.0), 0.0, ntoa::Vector3<double>(nan, 0, 0));
}

void scenario_seeds(const std::string& dir, int argc, char** argv) {
  // The paper's point scene, and a two-obstacle scene with a segment, in the file format.
  std::ofstream(dir + "/point.json") << R"({"obstacles": [{"type": "point", "position_m": [-0.29, -0.06, 0.72]}]})";
  std::ofstream(dir + "/segment.json")
      << R"({"obstacles": [{"type": "point", "position_m": [-0.29, -0.06, 0.72]},)"
      << R"( {"type": "segment", "a_m": [-0.45, 0.14, 1.15], "b_m": [-0.25, 0.14, 1.15]}]})";
  for (int i = 2; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    std::string name = argv[i];
    name = name.substr(name.find_last_of('/') + 1);
    std::ofstream(dir + "/" + name, std::ios::binary) << in.rdbuf();
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const std::string dir = argv[1];
  frame_seeds(dir + "/frames");
  app_seeds(dir + "/app");
  step_seeds(dir + "/step");
  scenario_seeds(dir + "/scenario", argc, argv);
  return 0;
}
