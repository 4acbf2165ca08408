// SPDX-License-Identifier: Apache-2.0
// ntoa/kinematics/robot_model.hpp - a serial arm described by its Denavit-Hartenberg table, in either
// convention, with a base transform (where the DH base frame sits in the world) and a tool transform after
// the last joint, its joint limits and the link segments (capsules)
// used for obstacle distances (the f(theta) of eq. 3 and the links of the escape velocity):
//   standard (Denavit-Hartenberg): T_i = Rot_z(theta_i + offset_i) Trans_z(d_i) Trans_x(a_i) Rot_x(alpha_i)
//   modified (Craig):              T_i = Rot_x(alpha_{i-1}) Trans_x(a_{i-1}) Rot_z(theta_i + offset_i) Trans_z(d_i)
// Row i of a modified table holds (a_{i-1}, alpha_{i-1}, d_i, offset_i), as data sheets print it.
#pragma once

#include <array>
#include <cstdint>
#include <type_traits>

#include "ntoa/enum_names.hpp"
#include "ntoa/scalar/types.hpp"

namespace ntoa {

enum class DhConvention : std::uint8_t { standard, modified, count };

inline constexpr EnumNames<DhConvention> kDhConventionNames{{"standard", "modified"}};
static_assert(names_complete(kDhConventionNames), "every DhConvention has a name");
constexpr const char* to_string(DhConvention c) { return enum_name(c, kDhConventionNames); }

// What a model type can describe beyond the plainest arm (one DH convention, the world as its base, a tool
// that only moves the tool centre point, each link fixed in one body). Every feature costs flash and RAM in
// each image that uses the type, so the built-in arms carry only those their spec needs (features_of in
// robot_spec.hpp); robot_feature::kAll is the type of a description read at run time. A model type with both
// conventions chooses between them at run time.
namespace robot_feature {
inline constexpr unsigned kStandardDh = 1u << 0;
inline constexpr unsigned kModifiedDh = 1u << 1;
inline constexpr unsigned kBaseTransform = 1u << 2;  // the DH base frame placed in the world
inline constexpr unsigned kToolRotation = 1u << 3;   // a tool frame turned against the last joint's frame
inline constexpr unsigned kTwoBodyLinks = 1u << 4;   // links between points of two bodies
inline constexpr unsigned kLinkCount = 1u << 5;      // fewer links in use than the type holds (a run-time description)
inline constexpr unsigned kAll =
    kStandardDh | kModifiedDh | kBaseTransform | kToolRotation | kTwoBodyLinks | kLinkCount;

constexpr bool has(unsigned features, unsigned feature) { return (features & feature) == feature; }
constexpr bool includes(unsigned features, unsigned others) { return (others & ~features) == 0u; }
constexpr bool supports(unsigned features, DhConvention c) {
  return has(features, c == DhConvention::modified ? kModifiedDh : kStandardDh);
}
}  // namespace robot_feature

template <typename Scalar>
struct DhJoint {
  Scalar a_m;
  Scalar alpha_rad;
  Scalar d_m;
  Scalar theta_offset_rad;
  Scalar cos_alpha;  // cached: the twist is constant, so FK never evaluates its trigonometry
  Scalar sin_alpha;
};

template <typename Scalar>
DhJoint<Scalar> dh_joint(Scalar a_m, Scalar alpha_rad, Scalar d_m, Scalar theta_offset_rad = Scalar(0)) {
  return {a_m, alpha_rad, d_m, theta_offset_rad, math::cos(alpha_rad), math::sin(alpha_rad)};
}

// A rigid transform: the base frame in the world, or the tool frame (and tool centre point) in the last
// joint's frame.
template <typename Scalar>
struct RigidTransform {
  Matrix3<Scalar> rotation = Matrix3<Scalar>::Identity();
  Vector3<Scalar> position_m = Vector3<Scalar>::Zero();

  bool rotates() const { return rotation != Matrix3<Scalar>::Identity(); }
  // Finite, and the rotation orthonormal with determinant +1 to within 1e-6. Written with column dot
  // products and one component of x cross y (for orthonormal columns z = +-x cross y, and the largest
  // component of z tells the sign): no 3x3 product or cross-product code in a fixed-point image.
  bool is_valid() const {
    if (!all_finite(rotation) || !all_finite(position_m)) return false;
    const Scalar tolerance = lit<Scalar>(1e-6);
    for (int r = 0; r < 3; ++r) {
      for (int c = r; c < 3; ++c) {
        const Scalar expected = r == c ? Scalar(1) : Scalar(0);
        if (math::abs(rotation.col(r).dot(rotation.col(c)) - expected) > tolerance) return false;
      }
    }
    int k = 0;
    for (int i = 1; i < 3; ++i) {
      if (math::abs(rotation(i, 2)) > math::abs(rotation(k, 2))) k = i;
    }
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    const Scalar cross_k = rotation(i, 0) * rotation(j, 1) - rotation(j, 0) * rotation(i, 1);
    return (cross_k > Scalar(0)) == (rotation(k, 2) > Scalar(0));
  }
};

// The base of a model type without robot_feature::kBaseTransform: the world is the DH base frame.
struct WorldBase {
  static constexpr bool is_valid() { return true; }
};

// The tool of a model type without robot_feature::kToolRotation: the tool centre point in the last joint's
// frame, the tool frame's axes those of the last joint.
template <typename Scalar>
struct ToolOffset {
  Vector3<Scalar> position_m = Vector3<Scalar>::Zero();
  static constexpr bool rotates() { return false; }
  bool is_valid() const { return all_finite(position_m); }
};

// A link modelled as a segment (with a radius: a capsule; 0: the paper's segments) between a point fixed in
// body `body` and a point fixed in body `end_body()` (0 = base, k = after joint k, Joints + 1 = the tool).
// Most links lie in one body; a link between two bodies (the segment between two frame origins that no
// single body holds) is moved at each of its points by the blend of its two ends' motions.
template <typename Scalar>
struct LinkSegment {
  static constexpr int kSameBody = -1;
  int body = 0;
  int to_body = kSameBody;  // the body of to_local_m; kSameBody: `body`
  Vector3<Scalar> from_local_m;
  Vector3<Scalar> to_local_m;
  Scalar radius_m{};

  int end_body() const { return to_body == kSameBody ? body : to_body; }
  bool spans_two_bodies() const { return end_body() != body; }
};

// How many of a model type's links are in use: all of them (a compile-time constant), or, with
// robot_feature::kLinkCount, the first `count` (a description read at run time fills a type of fixed capacity).
template <int Links>
struct AllLinksUsed {
  static constexpr int count() { return Links; }
  static constexpr bool is_valid() { return true; }
};
template <int Links>
struct FirstLinksUsed {
  int n = Links;
  int count() const { return n; }
  bool is_valid() const { return n >= 0 && n <= Links; }
};

template <typename Scalar, int Joints, int Links, unsigned Features = robot_feature::kAll>
struct RobotModel;

namespace detail {
// Copies a model into another scalar type, into a type with more features (the base and tool it lacks
// become the identity) or into one with more link capacity that counts the links in use; one mechanism for
// cast(), the widening conversion and with_link_capacity().
template <typename To, typename From>
void convert_model(const From& from, To& to);
}  // namespace detail

template <typename Scalar, int Joints, int Links, unsigned Features>
struct RobotModel {
  static_assert(Joints >= 1, "an arm has at least one joint");
  static_assert(Links >= 0, "links must not be negative");
  static_assert((Features & ~robot_feature::kAll) == 0u, "unknown robot feature");
  static_assert((Features & (robot_feature::kStandardDh | robot_feature::kModifiedDh)) != 0u,
                "a model type supports at least one DH convention");
  using scalar_type = Scalar;
  static constexpr int kJoints = Joints;
  static constexpr int kLinks = Links;
  static constexpr unsigned kFeatures = Features;
  static constexpr int kToolBody = Joints + 1;  // links may be fixed in the tool frame
  static constexpr bool has(unsigned feature) { return robot_feature::has(Features, feature); }
  using Base = std::conditional_t<robot_feature::has(Features, robot_feature::kBaseTransform), RigidTransform<Scalar>,
                                  WorldBase>;
  using Tool = std::conditional_t<robot_feature::has(Features, robot_feature::kToolRotation), RigidTransform<Scalar>,
                                  ToolOffset<Scalar>>;
  using LinkUse = std::conditional_t<robot_feature::has(Features, robot_feature::kLinkCount), FirstLinksUsed<Links>,
                                     AllLinksUsed<Links>>;

  DhConvention convention =
      robot_feature::has(Features, robot_feature::kStandardDh) ? DhConvention::standard : DhConvention::modified;
  std::array<DhJoint<Scalar>, Joints> dh{};
  Vector<Scalar, Joints> joint_min_rad;
  Vector<Scalar, Joints> joint_max_rad;
  Vector<Scalar, Joints> joint_velocity_max_radps;       // |qd_i| <= max_i, after the scheme
  Vector<Scalar, Joints> joint_acceleration_max_radps2;  // validated; the joint-limit term's braking
  Base base{};
  Tool tool{};
  std::array<LinkSegment<Scalar>, Links> links{};  // links[0, link_count()) take part
  LinkUse used_links{};

  RobotModel() = default;
  int link_count() const { return used_links.count(); }
  // A model of a type with fewer features converts to one with more (lossless): host code holds every arm
  // in the full type.
  template <unsigned Fewer, typename = std::enable_if_t<Fewer != Features && robot_feature::includes(Features, Fewer)>>
  // cppcheck-suppress noExplicitConstructor ; implicit by design: widening loses nothing
  RobotModel(const RobotModel<Scalar, Joints, Links, Fewer>& fewer) {  // NOLINT(google-explicit-constructor)
    detail::convert_model(fewer, *this);
  }

  // A model is usable when its numbers are finite, limits are ordered, velocity and acceleration limits
  // positive, base and tool rigid transforms, every link refers to an existing body and the type holds what
  // the model uses (its convention, links between two bodies).
  bool is_valid() const {
    if (!robot_feature::supports(Features, convention)) return false;
    for (const auto& j : dh) {
      if (!math::is_finite(j.a_m) || !math::is_finite(j.alpha_rad) || !math::is_finite(j.d_m) ||
          !math::is_finite(j.theta_offset_rad)) {
        return false;
      }
    }
    if (!all_finite(joint_min_rad) || !all_finite(joint_max_rad) || !all_finite(joint_velocity_max_radps) ||
        !all_finite(joint_acceleration_max_radps2)) {
      return false;
    }
    for (int i = 0; i < Joints; ++i) {
      if (!(joint_min_rad(i) < joint_max_rad(i)) || !(joint_velocity_max_radps(i) > Scalar(0)) ||
          !(joint_acceleration_max_radps2(i) > Scalar(0))) {
        return false;
      }
    }
    if (!base.is_valid() || !tool.is_valid() || !used_links.is_valid()) return false;  // before links[0, link_count())
    for (int l = 0; l < link_count(); ++l) {
      const LinkSegment<Scalar>& link = links[static_cast<std::size_t>(l)];
      if (link.body < 0 || link.body > kToolBody || link.end_body() < 0 || link.end_body() > kToolBody) return false;
      if (!all_finite(link.from_local_m) || !all_finite(link.to_local_m)) return false;
      if (!is_finite_non_negative(link.radius_m)) return false;
      if (!has(robot_feature::kTwoBodyLinks) && link.spans_two_bodies()) return false;
    }
    return true;
  }

  // True when every joint is inside [min, max].
  bool within_joint_limits(const Vector<Scalar, Joints>& theta) const {
    for (int i = 0; i < Joints; ++i) {
      if (!(theta(i) >= joint_min_rad(i) && theta(i) <= joint_max_rad(i))) return false;
    }
    return true;
  }

  // Converts the whole model to another scalar type (e.g. a double description to float or fixed point).
  template <typename Other>
  RobotModel<Other, Joints, Links, Features> cast() const {
    RobotModel<Other, Joints, Links, Features> out;
    detail::convert_model(*this, out);
    return out;
  }
};

namespace detail {
template <typename To, typename From>
void convert_model(const From& from, To& to) {
  using Other = typename To::scalar_type;
  static_assert(To::kJoints == From::kJoints, "a model converts to the same arm only");
  static_assert(To::kLinks == From::kLinks || (To::kLinks > From::kLinks && To::has(robot_feature::kLinkCount)),
                "more link capacity only in a type that counts the links in use");
  static_assert(robot_feature::includes(To::kFeatures, From::kFeatures), "a conversion must not drop a feature");
  to.convention = from.convention;
  for (std::size_t i = 0; i < from.dh.size(); ++i) {
    const auto& j = from.dh[i];
    to.dh[i] = dh_joint(scalar_cast<Other>(j.a_m), scalar_cast<Other>(j.alpha_rad), scalar_cast<Other>(j.d_m),
                        scalar_cast<Other>(j.theta_offset_rad));
  }
  to.joint_min_rad = scalar_cast<Other>(from.joint_min_rad);
  to.joint_max_rad = scalar_cast<Other>(from.joint_max_rad);
  to.joint_velocity_max_radps = scalar_cast<Other>(from.joint_velocity_max_radps);
  to.joint_acceleration_max_radps2 = scalar_cast<Other>(from.joint_acceleration_max_radps2);
  if constexpr (From::has(robot_feature::kBaseTransform)) {
    to.base = {scalar_cast<Other>(from.base.rotation), scalar_cast<Other>(from.base.position_m)};
  }
  to.tool.position_m = scalar_cast<Other>(from.tool.position_m);
  if constexpr (From::has(robot_feature::kToolRotation)) to.tool.rotation = scalar_cast<Other>(from.tool.rotation);
  for (std::size_t l = 0; l < from.links.size(); ++l) {
    const auto& link = from.links[l];
    to.links[l] = {link.body, link.to_body, scalar_cast<Other>(link.from_local_m), scalar_cast<Other>(link.to_local_m),
                   scalar_cast<Other>(link.radius_m)};
  }
  if constexpr (To::has(robot_feature::kLinkCount)) to.used_links.n = from.link_count();
}
}  // namespace detail

// The same arm in the type of every feature with room for Capacity links: its own links first and in use,
// the spare ones zero (how host code holds arms of different link counts in one type).
template <int Capacity, typename Scalar, int Joints, int Links, unsigned Features>
RobotModel<Scalar, Joints, Capacity> with_link_capacity(const RobotModel<Scalar, Joints, Links, Features>& arm) {
  RobotModel<Scalar, Joints, Capacity> out;
  for (auto& link : out.links)
    link = {0, LinkSegment<Scalar>::kSameBody, Vector3<Scalar>::Zero(), Vector3<Scalar>::Zero(), Scalar(0)};
  detail::convert_model(arm, out);
  return out;
}

}  // namespace ntoa
