// SPDX-License-Identifier: Apache-2.0
// Fuzz target: the bounded SVD and the NTOA step on arbitrary numbers. The input's bytes are read as
// doubles (so NaN, Inf, subnormals and 1e308 come up on their own): 7 joint angles, r_d, r_d_dot and an
// integral state for the step of each scalar type (double, float, Q31.32), in the paper's escape and in the
// damper mode (the clearance QP), a 3x7 matrix for the SVD, then the window's velocity (a moving
// obstacle: the damper rows' rate term; a velocity that is not finite is refused as invalid_obstacle).
// Properties: non-finite input gives status invalid_input and a zero command; otherwise the command is
// finite and within every joint's velocity limit; the SVD of a finite matrix reports finite, non-negative,
// sorted singular values within its sweep cap, and flags as invalid input a non-finite matrix and one whose
// singular values exceed double's range.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#include "fuzz_check.hpp"
#include "ntoa/ntoa.hpp"
#include "ntoa/task/paper_scenes.hpp"

namespace {

class Numbers {
 public:
  Numbers(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  double next() {
    double v = 0;
    std::uint8_t raw[8] = {};
    for (auto& b : raw) b = at_ < size_ ? data_[at_++] : 0;
    std::memcpy(&v, raw, sizeof v);
    return v;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

bool finite(double v) { return std::isfinite(v); }

template <typename Scalar, ntoa::AvoidanceMode Mode>
void check_step(const ntoa::Vector<double, 7>& theta, const ntoa::Vector3<double>& r_d,
                const ntoa::Vector3<double>& v_d, const ntoa::Vector3<double>& integral,
                const ntoa::Vector3<double>& obstacle_velocity) {
  using Controller =
      ntoa::NtoaController<ntoa::Pa10Model<Scalar>, 1, ntoa::kPositionTask, ntoa::controller_feature::kAll>;
  static Controller controller;
  static bool configured = false;
  if (!configured) {
    ntoa::ObstacleSet<Scalar, 1> obstacles;
    obstacles.add(ntoa::paper_window_obstacle().template cast<Scalar>());
    auto params = ntoa::SchemeParams<double>::ntoa(10, 10, ntoa::kPaperKappa, ntoa::paper_escape_profile());
    params.avoidance = Mode;
    NTOA_FUZZ_CHECK(controller.configure(ntoa::pa10_model<Scalar>(), params.template cast<Scalar>(), obstacles) ==
                    ntoa::ConfigStatus::ok);
    configured = true;
  }
  const ntoa::Vector3<Scalar> velocity = ntoa::scalar_cast<Scalar>(obstacle_velocity);
  const auto moving = ntoa::paper_window_obstacle().template cast<Scalar>().moving_at(velocity);
  const ntoa::ConfigStatus set = controller.set_obstacle(0, moving);
  NTOA_FUZZ_CHECK(set == (ntoa::all_finite(velocity) ? ntoa::ConfigStatus::ok : ntoa::ConfigStatus::invalid_obstacle));
  // A double beyond the scalar's range is not finite once converted (float overflows to Inf; Q31.32
  // saturates, which is finite): the property is judged on the values the controller receives.
  const typename Controller::Input in{ntoa::scalar_cast<Scalar>(theta), ntoa::scalar_cast<Scalar>(r_d),
                                      ntoa::scalar_cast<Scalar>(v_d)};
  const auto s = ntoa::scalar_cast<Scalar>(integral);
  const bool all_finite = ntoa::all_finite(in.theta_rad) && ntoa::all_finite(in.desired_position_m) &&
                          ntoa::all_finite(in.desired_velocity_mps) && ntoa::all_finite(s);
  const auto r = controller.evaluate(in, s);
  const auto& limit = controller.model().joint_velocity_max_radps;
  if (!all_finite) NTOA_FUZZ_CHECK(r.status == ntoa::StepStatus::invalid_input);
  for (int j = 0; j < 7; ++j) {
    const double v = ntoa::to_double(r.qd_radps(j));
    NTOA_FUZZ_CHECK(finite(v));
    NTOA_FUZZ_CHECK(std::fabs(v) <= ntoa::to_double(limit(j)) * (1 + 1e-6));
    if (r.status == ntoa::StepStatus::invalid_input) NTOA_FUZZ_CHECK(v == 0.0);
  }
}

void check_svd(Numbers& n) {
  ntoa::Matrix<double, 3, 7> j;
  bool all_finite = true;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 7; ++c) {
      j(r, c) = n.next();
      all_finite = all_finite && finite(j(r, c));
    }
  }
  ntoa::JacobiSvd<double, 3, 7> svd;
  const ntoa::SvdStatus status = svd.compute(j);
  if (!all_finite) {
    NTOA_FUZZ_CHECK(status == ntoa::SvdStatus::invalid_input);
    return;
  }
  if (status == ntoa::SvdStatus::invalid_input) {  // only when a singular value is beyond double's range
    NTOA_FUZZ_CHECK(j.cwiseAbs().maxCoeff() > std::numeric_limits<double>::max() / std::sqrt(21.0));
    return;
  }
  NTOA_FUZZ_CHECK(svd.sweeps() <= 12);
  for (int i = 0; i < 3; ++i) {
    const double sigma = svd.singular_values()(i);
    NTOA_FUZZ_CHECK(finite(sigma) && sigma >= 0);
    if (i > 0) NTOA_FUZZ_CHECK(sigma <= svd.singular_values()(i - 1));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Numbers n(data, size);
  ntoa::Vector<double, 7> theta;
  for (int i = 0; i < 7; ++i) theta(i) = n.next();
  ntoa::Vector3<double> r_d, v_d, integral;
  for (int i = 0; i < 3; ++i) r_d(i) = n.next();
  for (int i = 0; i < 3; ++i) v_d(i) = n.next();
  for (int i = 0; i < 3; ++i) integral(i) = n.next();
  Numbers tail = n;
  for (int i = 0; i < 21; ++i) (void)tail.next();  // past the SVD's numbers: the corpus keeps its meaning
  ntoa::Vector3<double> obstacle_velocity;
  for (int i = 0; i < 3; ++i) obstacle_velocity(i) = tail.next();
  constexpr auto escape = ntoa::AvoidanceMode::escape, damper = ntoa::AvoidanceMode::damper;
  check_step<double, escape>(theta, r_d, v_d, integral, obstacle_velocity);
  check_step<float, escape>(theta, r_d, v_d, integral, obstacle_velocity);
  check_step<ntoa::Q32, escape>(theta, r_d, v_d, integral, obstacle_velocity);
  check_step<double, damper>(theta, r_d, v_d, integral, obstacle_velocity);
  check_step<float, damper>(theta, r_d, v_d, integral, obstacle_velocity);
  check_step<ntoa::Q32, damper>(theta, r_d, v_d, integral, obstacle_velocity);
  check_svd(n);
  return 0;
}
