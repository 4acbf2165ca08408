// SPDX-License-Identifier: Apache-2.0
// The on-target closed-loop self-test: the firmware's ControlLoop and seven drive models exchange CAN
// frames in memory (loopback bus) for one full circle of the paper's point scene, of its window scene and of
// the window scene in the damper mode at 1 kHz; prints d_m, MAV e, worst SVD sweeps and the SysTick ticks of every control step (compute phase:
// validate, step, command), then PASS or FAIL, and exits with 0 / 1. The same source builds for the host
// (a test of the program itself) and for each Cortex-M target (NTOA_SCALAR selects the arithmetic).
#include <cstdint>

#include <cmath>

#include "ntoa/avoidance/clearance_margin.hpp"
#include "ntoa/protocol/cell_messages.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"
#include "ntoa/sim/cycle_rig.hpp"
#include "ntoa/task/paper_scenes.hpp"
#include "scene_result.hpp"

#if defined(__arm__)
#include "ntoa/hal/semihosting.hpp"
#include "ntoa/hal/systick_clock.hpp"
namespace {
void print(const char* s) { ntoa::hal::semihosting_write(s); }
void print_int(long long v) { ntoa::hal::semihosting_write_int(v); }
using Clock = ntoa::hal::SysTickClock;
Clock make_clock() { return Clock(25000000u); }  // the MPS2 boards' 25 MHz system clock
}  // namespace
#else
#include <cstdio>
namespace {
void print(const char* s) { std::fputs(s, stdout); }
void print_int(long long v) { std::printf("%lld", v); }
class Clock final : public ntoa::hal::Clock {  // host: no cycle counter worth reporting
 public:
  std::uint64_t now_us() const override { return 0; }
  std::uint64_t ticks() const { return 0; }
};
Clock make_clock() { return Clock(); }
}  // namespace
#endif

#ifndef NTOA_SCALAR
#define NTOA_SCALAR double
#endif

namespace {

using Scalar = NTOA_SCALAR;
// One spare node (the cell's planner and perception), short queues: the target's RAM.
using Rig = ntoa::sim::CycleRig<ntoa::RobotModel<Scalar, 7, 4>, 1, 9, 16>;
using Cell = Rig::Loop::Cell;

using ntoa::selftest::SceneResult;

// The paper's NTOA; in the damper mode with a safe distance above the 0.0577 m the escape keeps on the
// window, so that the distance check tells the modes apart.
ntoa::SchemeParams<double> scene_params(ntoa::AvoidanceMode mode) {
  auto params = ntoa::SchemeParams<double>::ntoa(10, 10, ntoa::kPaperKappa, ntoa::paper_escape_profile());
  params.avoidance = mode;
  params.damper.safe_m = ntoa::selftest::kDamperSafeDistance_m;
  return params;
}

// The cell scene's point: from 0.25 m beside the tool's start it comes at it along +y at 0.3 m/s for 1 s.
constexpr double kCellPointSpeed_mps = 0.3;
ntoa::Obstacle<double> cell_point_at(double t) {
  const ntoa::Vector3<double> start = ntoa::paper_circle().position_m(0.0) - ntoa::Vector3<double>(0, 0.25, 0);
  const bool moving = t < 1.0;
  return ntoa::Obstacle<double>::point(start + ntoa::Vector3<double>(0, kCellPointSpeed_mps * (moving ? t : 1.0), 0))
      .moving_at(ntoa::Vector3<double>(0, moving ? kCellPointSpeed_mps : 0.0, 0));
}

// The cell's node, every 10 cycles (100 Hz): the point where it is, and (once the loop is operational) the
// circle's knot 10 ms ahead; both name this cycle's SYNC.
void send_cell_frames(Rig& rig, long cycle, double t, bool operational) {
  namespace proto = ntoa::protocol;
  static proto::E2eLongProtector planner{proto::kTaskSetpointId}, perception{proto::kObstacleUpdateId};
  if (cycle % 10 != 0) return;
  const auto sync =
      static_cast<std::uint8_t>(rig.loop().cycles() & 0xFFu);  // the SYNC just sent (the loop counts on across scenes)
  const ntoa::Obstacle<double> o = cell_point_at(t);
  proto::ObstacleUpdateWire u;
  u.sync_cycle = sync;
  for (int i = 0; i < 3; ++i) {
    u.a_q28[i] = u.b_q28[i] = ntoa::protocol::cell_wire_q28(o.edges[0].a_m(i));
    u.velocity_q28[i] = ntoa::protocol::cell_wire_q28(o.velocity_mps(i));
  }
  std::uint8_t update[proto::kObstacleUpdateBytes];
  proto::encode_obstacle_update(u, update);
  perception.protect(update, sizeof update);
  rig.spare_port(0).send(ntoa::hal::make_frame(proto::kObstacleUpdateId, update, sizeof update, true));
  if (!operational) return;
  static std::uint16_t sequence = 1;
  proto::TaskSetpointWire w;
  w.sync_cycle = sync;
  w.sequence = sequence++;
  w.lead_us = 10000;
  const auto path = ntoa::paper_circle();
  for (int i = 0; i < 3; ++i) {
    w.position_q28[i] = ntoa::protocol::cell_wire_q28(path.position_m(t + 0.01)(i));
    w.velocity_q28[i] = ntoa::protocol::cell_wire_q28(path.velocity_mps(t + 0.01)(i));
  }
  std::uint8_t setpoint[proto::kTaskSetpointBytes];
  proto::encode_task_setpoint(w, setpoint);
  planner.protect(setpoint, sizeof setpoint);
  rig.spare_port(0).send(ntoa::hal::make_frame(proto::kTaskSetpointId, setpoint, sizeof setpoint, true));
}

// Without `cell` the loop is handed the circle directly; with it the loop takes the circle and the
// obstacle from the cell's frames (send_cell_frames), and the timed compute phase includes their receive path.
SceneResult run_scene(const ntoa::Obstacle<double>& obstacle, Clock& clock, Rig& rig,
                      ntoa::AvoidanceMode mode = ntoa::AvoidanceMode::escape, Cell* cell = nullptr) {
  auto& loop = rig.loop();
  SceneResult r;
  const auto path = ntoa::paper_circle();
  const auto theta0 = ntoa::paper_initial_joints();
  ntoa::ObstacleSet<Scalar, 1> obstacles;
  obstacles.add(obstacle.template cast<Scalar>());
  const auto params = scene_params(mode);
  // The self-test judges the closed loop's numbers; the compute time is measured and reported (target.Budget)
  // rather than allowed to trip SAFE_STOP: under QEMU SysTick time is not the target's real clock.
  ntoa::app::LoopConfig config;
  config.timing.budget_us = 0xFFFFFFFFu;
  if (loop.configure(ntoa::pa10_model<Scalar>(), params.template cast<Scalar>(), obstacles, config) !=
      ntoa::ConfigStatus::ok) {
    r.invalid = true;
    return r;
  }
  rig.boot_drives(theta0, ntoa::pa10_model<double>().joint_velocity_max_radps, ntoa::sim::DriveConfig{});
  const double h = 1.0 / ntoa::selftest::kRateHz;
  const long steps = static_cast<long>(path.duration_s * ntoa::selftest::kRateHz + 0.5);
  long k = -1;
  for (long cycle = 0; k <= steps && cycle < steps + 100; ++cycle) {
    const double t = static_cast<double>(k < 0 ? 0 : k) * h;
    rig.start_cycle();
    if (cell != nullptr) send_cell_frames(rig, cycle, t, k >= 0);
    rig.drives_answer();
    // The desired path is the test's input, evaluated in double before the clock starts: only the
    // controller's compute phase is measured, not the harness's (soft-float) trajectory generator.
    const auto desired_position = ntoa::scalar_cast<Scalar>(path.position_m(t));
    const auto desired_velocity = ntoa::scalar_cast<Scalar>(path.velocity_mps(t));
    const Scalar step_s = ntoa::ScalarTraits<Scalar>::from_double(h);
    // Their addresses escape into an empty asm before the clock is read: the compiler must have computed them
    // by then, and cannot sink the path's (soft-float, on a single-precision FPU) arithmetic into the timed
    // region, as it did once the loop's position shorthand was inlined here.
    __asm__ volatile("" : : "r"(&desired_position), "r"(&desired_velocity), "r"(&step_s) : "memory");
    const std::uint64_t t0 = clock.ticks();
    if (cell != nullptr)
      rig.loop().finish_cycle(*cell, step_s);
    else
      rig.compute(desired_position, desired_velocity, step_s);
    const std::uint64_t ticks = clock.ticks() - t0;
    rig.drives_read();
    if (k < 0 && loop.state() == ntoa::app::LoopState::operational) k = 0;
    if (k >= 0) {
      if (loop.state() != ntoa::app::LoopState::operational) r.invalid = true;
      r.add_step(loop.last_result(), ticks);
      ++k;
    }
    rig.advance(h, ntoa::Vector<double, 7>::Zero());
  }
  if (k < 0) r.invalid = true;  // never became operational
  return r;
}

bool report(const char* name, const SceneResult& r, bool pass) {
  ntoa::selftest::print_scene_line(name, r, pass, print, print_int);
  return pass;
}

// The paper's window in the damper mode: never closer than d_s minus the margin the run's own joint speeds
// give (docs/math.md, computed after the run), the task given way within kMaxDamperMavError_m.
bool damper_scene(Clock& clock, Rig& rig) {
  const SceneResult r = run_scene(ntoa::paper_window_obstacle(), clock, rig, ntoa::AvoidanceMode::damper);
  const auto damper = scene_params(ntoa::AvoidanceMode::damper).damper;
  const double h = 1.0 / ntoa::selftest::kRateHz;
  const ntoa::ClearanceMargin margin = ntoa::clearance_margin(
      damper, h, ntoa::turning_radius_m(ntoa::pa10_model<double>(), damper), r.speed_sum_max_radps, 0.0);
  print("window_damper margin_um ");
  print_int(static_cast<long long>(margin.margin_m * 1e6));
  print("\n");
  return report("window_damper", r,
                margin.valid && r.passes(damper.safe_m - margin.margin_m, ntoa::selftest::kMaxDamperMavError_m));
}

// The cell scene: the damper told the moving point's velocity by the perception keeps d_s
// (the controller's own d_m, against the point as its track predicts it)
// minus the margin (its joint speeds and the point's 0.3 m/s), the task given way while the point passes.
bool cell_scene(Clock& clock, Rig& rig) {
  ntoa::app::CellPolicy<Scalar> policy;
  policy.setpoints = {ntoa::lit<Scalar>(1.0), ntoa::lit<Scalar>(50.0),
                      ntoa::Vector3<Scalar>::Constant(ntoa::lit<Scalar>(-3.0)),
                      ntoa::Vector3<Scalar>::Constant(ntoa::lit<Scalar>(3.0))};
  policy.perceived_slots = 1;  // the point is perception's
  static Cell cell(policy);    // static storage, as the rig's
  const SceneResult r = run_scene(cell_point_at(0.0), clock, rig, ntoa::AvoidanceMode::damper, &cell);
  const auto damper = scene_params(ntoa::AvoidanceMode::damper).damper;
  const ntoa::ClearanceMargin margin = ntoa::clearance_margin(
      damper, 1.0 / ntoa::selftest::kRateHz, ntoa::turning_radius_m(ntoa::pa10_model<double>(), damper),
      r.speed_sum_max_radps, 0.0, kCellPointSpeed_mps);
  print("cell_moving_point margin_um ");
  print_int(static_cast<long long>(margin.margin_m * 1e6));
  print(" setpoints ");
  print_int(cell.setpoints_accepted());
  print(" updates ");
  print_int(cell.obstacle_updates_accepted());
  print("\n");
  const bool fed = cell.setpoints_accepted() >= 999 && cell.obstacle_updates_accepted() >= 1000;
  return report("cell_moving_point", r,
                fed && margin.valid && r.passes(damper.safe_m - margin.margin_m, ntoa::selftest::kMaxCellMavError_m));
}

}  // namespace

extern "C" int ntoa_app_main() {
  Clock clock = make_clock();
  print("fixed-point kernels: ");
  print(ntoa::kFixedKernels);
  print("\n");
  static Rig rig(clock);  // static storage: nothing of the self-test lives on the heap, and the stack stays small
  const SceneResult point_run = run_scene(ntoa::paper_point_obstacle(), clock, rig);
  const bool point = report("point", point_run, point_run.passes());
  const SceneResult window_run = run_scene(ntoa::paper_window_obstacle(), clock, rig);
  const bool window = report("window", window_run, window_run.passes());
  const bool damper = damper_scene(clock, rig);
  const bool cell = cell_scene(clock, rig);
  const bool pass = point && window && damper && cell;
  print(pass ? "SELFTEST PASS\n" : "SELFTEST FAIL\n");
  return pass ? 0 : 1;
}

#if !defined(__arm__)
int main() { return ntoa_app_main(); }
#endif
