// SPDX-License-Identifier: Apache-2.0
// ntoa/sim/simulator.hpp - runs the firmware controller against the cell's arm (any built-in robot, the
// position or the pose task) as the plant:
//   continuous: the closed loop of eq. (7) as an ODE in (theta, int e), adaptive Dormand-Prince 5(4);
//   discrete:   the firmware as deployed: a fixed-rate controller, zero-order hold, exact joint integration.
// Reports the paper's figures of merit (MAV of e, d_m, collision intervals) and a sampled time series.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <map>
#include <string>
#include <vector>

#include "ntoa/avoidance/clearance_margin.hpp"
#include "ntoa/cell/refusal.hpp"
#include "ntoa/enum_names.hpp"
#include "ntoa/sim/dormand_prince.hpp"
#include "ntoa/sim/drive_emulator.hpp"
#include "ntoa/sim/fault_injector.hpp"
#include "ntoa/scalar/scalar_kind.hpp"
#include "ntoa/sim/scenario.hpp"

namespace ntoa::sim {

enum class Mode { continuous, discrete, count };
inline constexpr EnumNames<Mode> kModeNames{{"continuous", "discrete"}};
static_assert(names_complete(kModeNames), "every Mode has a name");
const char* to_string(Mode m);

// The joint-limit term of a run: the scenario's setting (off in the paper's scenes, on in files) or forced.
enum class JointLimits { scenario, on, off, count };
inline constexpr EnumNames<JointLimits> kJointLimitsNames{{"scenario", "on", "off"}};
static_assert(names_complete(kJointLimitsNames), "every JointLimits has a name");
inline const char* to_string(JointLimits j) { return enum_name(j, kJointLimitsNames); }

// How controller and plant are connected: directly (a function call per step) or over the in-process
// loopback CAN bus, through the firmware's control-loop application and one drive emulator per joint.
enum class Bus { direct, loopback, socketcan, count };
inline constexpr EnumNames<Bus> kBusNames{{"direct", "loopback", "socketcan"}};
static_assert(names_complete(kBusNames), "every Bus has a name");
const char* to_string(Bus b);

// How a run ended. Anything but `ok` makes ntoa-sim exit 1 with the reason in the summary.
//   safety_violation  the arm came closer than the safety distance, or a bus run sent an unsafe command
//   contact           a link touched an obstacle (d_m at or below the controller's contact distance)
//   safe_stop         the control loop left OPERATIONAL (a bus run) before the path ended
//   diverged          the tracking error passed the divergence limit, or the run could not go on
//   joint_limits      a joint left its position range
// input_rejected: the run never started, its input was refused (ntoa-sim exits 2 with the reason).
enum class Outcome { ok, safety_violation, contact, safe_stop, diverged, joint_limits, input_rejected, count };
inline constexpr EnumNames<Outcome> kOutcomeNames{
    {"ok", "safety_violation", "contact", "safe_stop", "diverged", "joint_limits", "input_rejected"}};
static_assert(names_complete(kOutcomeNames), "every Outcome has a name");
const char* to_string(Outcome o);

// Limits of one run, enforced before it starts (docs/scenarios.md): a run records a sample per
// record_interval_s, about 340 bytes each, so kMaxDurationS (scenario.hpp) at 1 ms is about 200 MB.
constexpr double kMaxRateHz = 100000.0;
constexpr double kMaxSteps = 1e7;
constexpr double kMaxSamples = 600001.0;

struct RunOptions {
  SchemeKind scheme = SchemeKind::ntoa;
  std::optional<NoiseKind> noise;  // unset: the scenario's own (its noise block), else zero
  Mode mode = Mode::continuous;
  ScalarKind scalar = ScalarKind::double_;  // float and fixed: discrete mode only (continuous is an ODE in double)
  double rate_hz = 1000.0;
  // Overrides of the scenario's values; negative means "use the scenario's".
  double kp = -1, ki = -1, kappa = -1;
  JointLimits joint_limits = JointLimits::scenario;
  std::optional<AvoidanceMode> avoidance;  // unset: the scenario's
  IntegratorOptions integrator{};
  double record_interval_s = 1e-3;  // time-series sampling
  Bus bus = Bus::direct;            // loopback and socketcan need the discrete mode
  std::string can_interface;        // socketcan: vcan0, can0
  double idle_timeout_s = 6.0;      // socketcan: the run ends when the controller is quiet this long (3 x the
                                    // vcan suite's lock-step timeout: a slow cycle is not a quiet controller)
  FaultSpec faults{};               // loopback only
  DriveConfig drive{};              // loopback only
  bool progress = false;            // a progress line on stderr every tenth of the path
};

// nullopt when the run fits the limits above; otherwise a refusal of the figure (path.duration_s, --rate).
cell::MaybeRefusal check_run_limits(const Scenario& scenario, const RunOptions& options);

// What the bus run adds to the figures of merit.
struct BusReport {
  bool used = false;
  std::string kind = "direct";           // loopback | socketcan
  std::map<std::string, long> injected;  // by fault class
  std::map<std::string, long> detected;  // by detector and reason (controller_*, drives_*)
  long injected_total = 0, detected_total = 0;
  double safe_stop_at_s = -1;  // trajectory time the controller left OPERATIONAL; < 0: never
  std::string final_state, fault_reason;
  long unsafe_commands = 0, commands = 0, frames_sent = 0, queue_overflows = 0;
  std::uint32_t overruns = 0, late_cycles = 0, worst_compute_us = 0;
  long setpoints_accepted = -1, obstacle_updates_accepted = -1;  // the cell's inputs over the bus (-1: not used)
  // The planner's and the perception's frames sent (-1: no cell node on the bus); accepted: the controller's
  // count, known in loopback runs only (over SocketCAN the controller reports it).
  long setpoints_sent = -1, obstacle_updates_sent = -1;
  // socketcan: wall-clock timing from kernel receive timestamps
  std::vector<double> sync_period_us, response_latency_us;  // SYNC to SYNC; SYNC to the cycle's command
  double period_us = 0, latency_budget_us = 0;
  long late_commands = 0;  // arrived after the next SYNC: missed their period
  std::string open_error;  // the port could not be opened (run failed)
};

struct Sample {
  double t_s;
  Vector3<double> error_m;
  Vector3<double> position_m;  // f(theta)
  Vector3<double> desired_m;   // r_d
  double min_distance_m;
  Vector3<double> orientation_error_rad;     // e_o of a pose task (zero for the position task)
  Eigen::VectorXd theta_rad;                 // one per joint
  std::vector<Vector3<double>> link_ends_m;  // from, to of each link segment
};

struct RunResult {
  std::string scenario, scheme, noise, mode, scalar;
  std::string robot, task;
  int joints = 0;
  Vector3<double> start_position_m = Vector3<double>::Zero();  // the tool at t = 0
  bool arithmetic_saturated = false;  // the fixed-point controller clamped a result during the run
  double kp = 0, ki = 0, kappa = 0;   // as given
  bool joint_limits = false;          // the joint-limit term was on
  std::string avoidance = "escape";   // escape | damper
  DamperParams<double> damper{};      // the damper mode's parameters
  long clearance_active_steps = 0, clearance_infeasible_steps = 0;  // the damper mode's verdicts
  long clearance_unsolved_steps = 0, clearance_rows_dropped_steps = 0;
  double max_joint_speed_sum_radps = 0;  // max over the steps of sum_j |qd_j|: the margin's S
  ClearanceMargin clearance_margin{};    // discrete damper runs: from the run's S; the limits' below
  ClearanceMargin clearance_margin_at_limits{};
  double joint_limit_margin_min_rad =
      std::numeric_limits<double>::infinity();  // min over t, i of the distance to a limit
  double applied_kp = 0, applied_ki = 0;        // as used (discrete mode may pole-match them)
  bool gains_mapped = false;
  Vector3<double> mav_error_m = Vector3<double>::Zero();
  Vector3<double> mav_orientation_error_rad = Vector3<double>::Zero();  // pose task: max |e_o| per axis
  double max_error_norm_m = 0;
  double final_error_norm_m = 0;
  double min_distance_m = std::numeric_limits<double>::infinity();  // infinite: no obstacle
  int nearest_link = 0;          // the link (from 1) that came closest, at min_distance_m; 0: no obstacle
  long escape_active_steps = 0;  // steps in which the escape velocity acted (a critical point inside d1)
  std::vector<std::array<double, 2>> collision_intervals_s;
  double final_time_s = 0;
  double tracking_until_s = 0;  // the tracking statistics (MAV, final |e|) cover [0, tracking_until_s]
  bool failed = false;          // the run was cut short (outcome diverged or joint_limits, or no controller)
  Outcome outcome = Outcome::ok;
  bool input_rejected() const { return outcome == Outcome::input_rejected; }  // refused before it ran
  std::string reason;                                                         // why the outcome is not ok
  long steps = 0;
  long evaluations = 0;
  long observations = 0;  // instants the run was judged at: what saturated_steps and *_active_steps count among
  long saturated_steps = 0;
  int worst_svd_sweeps = 0;
  std::vector<Sample> samples;
  BusReport bus;
};

RunResult run_simulation(const Scenario& scenario, const RunOptions& options);

// The scheme's parameters for a run: the scenario's gains unless overridden, zeroed per scheme (MVN, Lee &
// Buss), pole-matched for the discrete mode beyond h kP = 1. Fills kp, ki, kappa, applied_* of r.
SchemeParams<double> resolve_params(const Scenario& scenario, const RunOptions& options, RunResult& r);

// Theorem 4: 2 sqrt(m / (kP^2 - 4 kI)) max |delta_i|, m = 3; negative when kP^2 <= 4 kI (no bound).
double theorem4_bound(double kp, double ki, double max_abs_noise);

}  // namespace ntoa::sim
