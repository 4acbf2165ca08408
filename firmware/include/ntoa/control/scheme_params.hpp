// SPDX-License-Identifier: Apache-2.0
// ntoa/control/scheme_params.hpp - the parameters of the paper's scheme family, eq. (6)-(7):
//   qd = J^+ (r_d_dot - kP e - kI int e) + kappa V_N V_N^T qd_C
// MVN is kP = kI = kappa = 0; Lee & Buss (2007) is kP = kI = 0 with the escape term; NTOA uses all.
// The avoidance is the paper's escape term (the default) or, beside it, the velocity-damper constraint of
// the damper mode (clearance_constraint.hpp), which replaces the escape term and ignores kappa.
#pragma once

#include "ntoa/enum_names.hpp"
#include "ntoa/avoidance/escape_velocity.hpp"
#include "ntoa/avoidance/velocity_damper.hpp"

namespace ntoa {

enum class SchemeKind : std::uint8_t { mvn, lee_buss, ntoa, count };

inline constexpr EnumNames<SchemeKind> kSchemeKindNames{{"mvn", "lee-buss", "ntoa"}};
static_assert(names_complete(kSchemeKindNames), "every SchemeKind has a name");
constexpr const char* to_string(SchemeKind k) { return enum_name(k, kSchemeKindNames); }

enum class AvoidanceMode : std::uint8_t { escape, damper, count };

inline constexpr EnumNames<AvoidanceMode> kAvoidanceModeNames{{"escape", "damper"}};
static_assert(names_complete(kAvoidanceModeNames), "every AvoidanceMode has a name");
constexpr const char* to_string(AvoidanceMode m) { return enum_name(m, kAvoidanceModeNames); }

// The damper's defaults: the paper's safety distance d_s = 0.05 m, the influence distance at the escape's
// d1 (0.20 m), an approach of at most 0.5 m/s at the influence distance.
template <typename Scalar>
DamperParams<Scalar> default_damper() {
  return {lit<Scalar>(0.5), lit<Scalar>(0.20), lit<Scalar>(0.05)};
}

// The parameter a controller refused (ConfigStatus::invalid_params), or none: a field out of its range, or
// one that asks for a term the controller type does not compile in.
enum class ParamsField : std::uint8_t {
  none,
  kp,
  ki,
  kappa,
  damping,
  kp_rotation,
  ki_rotation,
  avoidance,
  damper,
  escape,
  kappa_without_null_space,
  joint_limits_not_compiled,
  damper_not_compiled,
  count
};
inline constexpr EnumNames<ParamsField> kParamsFieldNames{
    {"none", "kp (finite, >= 0)", "ki (finite, >= 0)", "kappa (finite, >= 0)", "damping (finite, >= 0)",
     "kp_rotation (finite, >= 0)", "ki_rotation (finite, >= 0)", "avoidance (escape or damper)",
     "damper (gain_xi > 0, influence_m > safe_m >= 0)", "escape (outer_m > inner_m >= 0, max_speed_mps >= 0)",
     "kappa (the task leaves no null space for the escape: kappa 0)",
     "keep_joint_limits (the controller type lacks controller_feature::kJointLimitTerm)",
     "avoidance damper (the controller type lacks controller_feature::kClearanceConstraint)"}};
static_assert(names_complete(kParamsFieldNames), "every ParamsField has a name");
constexpr const char* to_string(ParamsField f) { return enum_name(f, kParamsFieldNames); }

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
  AvoidanceMode avoidance = AvoidanceMode::escape;
  DamperParams<Scalar> damper = default_damper<Scalar>();  // read in the damper mode only

  static SchemeParams mvn() { return {}; }
  static SchemeParams lee_buss(Scalar kappa, const EscapeProfile<Scalar>& escape) {
    return {Scalar(0), Scalar(0), kappa, escape, Scalar(0)};
  }
  static SchemeParams ntoa(Scalar kp, Scalar ki, Scalar kappa, const EscapeProfile<Scalar>& escape) {
    return {kp, ki, kappa, escape, Scalar(0), kp, ki};
  }

  // These parameters in the damper mode (guaranteed clearance in place of the escape; the controller type
  // must compile in controller_feature::kClearanceConstraint, or configure() refuses them as invalid_params).
  SchemeParams with_damper(const DamperParams<Scalar>& d = default_damper<Scalar>()) const {
    SchemeParams p = *this;
    p.avoidance = AvoidanceMode::damper;
    p.damper = d;
    return p;
  }

  // The parameters of `scheme` from the gains a user gives: MVN drops all three, Lee & Buss the error feedback.
  static SchemeParams of_kind(SchemeKind scheme, Scalar kp, Scalar ki, Scalar kappa,
                              const EscapeProfile<Scalar>& escape) {
    switch (scheme) {
      case SchemeKind::mvn: return {Scalar(0), Scalar(0), Scalar(0), escape, Scalar(0)};
      case SchemeKind::lee_buss: return lee_buss(kappa, escape);
      case SchemeKind::ntoa:
      case SchemeKind::count: break;
    }
    return ntoa(kp, ki, kappa, escape);
  }

  template <typename Other>
  SchemeParams<Other> cast() const {
    const auto c = [](Scalar x) { return scalar_cast<Other>(x); };
    return {c(kp),          c(ki),
            c(kappa),       {c(escape.outer_m), c(escape.inner_m), c(escape.max_speed_mps)},
            c(damping),     c(kp_rotation),
            c(ki_rotation), keep_joint_limits,
            avoidance,      {c(damper.gain_xi), c(damper.influence_m), c(damper.safe_m)}};
  }

  SchemeKind kind() const {
    if (kp == Scalar(0) && ki == Scalar(0)) return kappa == Scalar(0) ? SchemeKind::mvn : SchemeKind::lee_buss;
    return SchemeKind::ntoa;
  }
  bool uses_escape() const { return avoidance == AvoidanceMode::escape && kappa != Scalar(0); }
  bool uses_damper() const { return avoidance == AvoidanceMode::damper; }

  // Gains finite and non-negative, escape profile ordered (d1 > d2 >= 0, v0 >= 0), in the damper mode the
  // damper's parameters valid (xi > 0, d_i' > d_s >= 0).
  bool is_valid() const { return first_invalid_field() == ParamsField::none; }
  ParamsField first_invalid_field() const {
    const Scalar gains[] = {kp, ki, kappa, damping, kp_rotation, ki_rotation};
    for (std::size_t i = 0; i < sizeof gains / sizeof gains[0]; ++i) {
      if (!math::is_finite(gains[i]) || gains[i] < Scalar(0)) return static_cast<ParamsField>(i + 1);
    }
    if (avoidance != AvoidanceMode::escape && avoidance != AvoidanceMode::damper) return ParamsField::avoidance;
    if (uses_damper() && !damper.is_valid()) return ParamsField::damper;
    return escape.is_valid() ? ParamsField::none : ParamsField::escape;
  }
};

}  // namespace ntoa
