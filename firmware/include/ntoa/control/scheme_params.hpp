// ntoa/control/scheme_params.hpp - the parameters of the paper's scheme family, eq. (6)-(7):
//   qd = J^+ (r_d_dot - kP e - kI int e) + kappa V_N V_N^T qd_C
// MVN is kP = kI = kappa = 0; Lee & Buss (2007) is kP = kI = 0 with the escape term; NTOA uses all.
#pragma once

#include "ntoa/enum_names.hpp"
#include "ntoa/avoidance/escape_velocity.hpp"

namespace ntoa {

enum class SchemeKind : std::uint8_t { mvn, lee_buss, ntoa };

inline constexpr std::array<const char*, 3> kSchemeKindNames{{"mvn", "lee-buss", "ntoa"}};
constexpr const char* to_string(SchemeKind k) { return enum_name(k, kSchemeKindNames); }

template <typename Scalar>
struct SchemeParams {
  Scalar kp{};     // proportional gain on e, 1/s
  Scalar ki{};     // integral gain on int e, 1/s^2
  Scalar kappa{};  // weight of the escape term
  EscapeProfile<Scalar> escape{lit<Scalar>(0.20), lit<Scalar>(0.05), lit<Scalar>(2.0)};
  // 0: truncated pseudoinverse. > 0: damped least squares with this lambda (same unit as sigma, m/rad).
  Scalar damping{};
  // The pose task's orientation gains (1/s, 1/s^2; a position task does not read them). ntoa() and
  // of_kind() set them to kp and ki; an aggregate or field-by-field initialisation leaves them 0, and a pose
  // task then has no orientation feedback.
  Scalar kp_rotation{};
  Scalar ki_rotation{};
  // The joint-limit term (joint_limits.hpp): off in the paper's scheme, on in user scenarios.
  bool keep_joint_limits = false;

  static SchemeParams mvn() { return {}; }
  static SchemeParams lee_buss(Scalar kappa, const EscapeProfile<Scalar>& escape) {
    return {Scalar(0), Scalar(0), kappa, escape, Scalar(0)};
  }
  static SchemeParams ntoa(Scalar kp, Scalar ki, Scalar kappa, const EscapeProfile<Scalar>& escape) {
    return {kp, ki, kappa, escape, Scalar(0), kp, ki};
  }

  // The parameters of `scheme` from the gains a user gives: MVN drops all three, Lee & Buss the error feedback.
  static SchemeParams of_kind(SchemeKind scheme, Scalar kp, Scalar ki, Scalar kappa, const EscapeProfile<Scalar>& escape) {
    switch (scheme) {
      case SchemeKind::mvn: return {Scalar(0), Scalar(0), Scalar(0), escape, Scalar(0)};
      case SchemeKind::lee_buss: return lee_buss(kappa, escape);
      case SchemeKind::ntoa: break;
    }
    return ntoa(kp, ki, kappa, escape);
  }

  template <typename Other>
  SchemeParams<Other> cast() const {
    const auto c = [](Scalar x) { return scalar_cast<Other>(x); };
    return {c(kp), c(ki), c(kappa), {c(escape.outer_m), c(escape.inner_m), c(escape.max_speed_mps)}, c(damping),
            c(kp_rotation), c(ki_rotation), keep_joint_limits};
  }

  SchemeKind kind() const {
    if (kp == Scalar(0) && ki == Scalar(0)) return kappa == Scalar(0) ? SchemeKind::mvn : SchemeKind::lee_buss;
    return SchemeKind::ntoa;
  }
  bool uses_escape() const { return kappa != Scalar(0); }

  // Gains finite and non-negative, escape profile ordered (d1 > d2 >= 0, v0 >= 0).
  bool is_valid() const {
    for (Scalar g : {kp, ki, kappa, damping, kp_rotation, ki_rotation}) {
      if (!math::is_finite(g) || g < Scalar(0)) return false;
    }
    return escape.is_valid();
  }
};

}  // namespace ntoa
