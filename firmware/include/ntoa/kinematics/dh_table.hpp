// ntoa/kinematics/dh_table.hpp - builds a RobotModel in any scalar type from a DH table written in
// double (data sheets give metres and degrees), so each robot header holds numbers only.
#pragma once

#include "ntoa/kinematics/robot_model.hpp"

namespace ntoa {

template <int Joints>
struct DhTable {
  double a_m[Joints];
  double alpha_rad[Joints];
  double d_m[Joints];
  double limit_deg[Joints];  // symmetric joint range +-limit
  double speed_radps[Joints];
};

// A link along the z axis of `body`, from its origin to `length_m` (the shape of arms with a = 0).
struct ZLink {
  int body;
  double length_m;
};

template <typename Scalar, int Joints, int Links>
RobotModel<Scalar, Joints, Links> model_from_dh_table(const DhTable<Joints>& t, const ZLink (&links)[Links]) {
  constexpr double deg = 3.14159265358979323846 / 180.0;
  RobotModel<Scalar, Joints, Links> m;
  for (int i = 0; i < Joints; ++i) {
    m.dh[static_cast<std::size_t>(i)] = dh_joint(lit<Scalar>(t.a_m[i]), lit<Scalar>(t.alpha_rad[i]), lit<Scalar>(t.d_m[i]));
    // Converted first, multiplied in Scalar: no double arithmetic runs in a fixed-point image.
    m.joint_max_rad(i) = lit<Scalar>(t.limit_deg[i]) * lit<Scalar>(deg);
    m.joint_min_rad(i) = -m.joint_max_rad(i);
    m.joint_velocity_max_radps(i) = lit<Scalar>(t.speed_radps[i]);
  }
  for (int l = 0; l < Links; ++l) {
    m.links[static_cast<std::size_t>(l)] = {links[l].body, Vector3<Scalar>::Zero(),
                                            Vector3<Scalar>(Scalar(0), Scalar(0), lit<Scalar>(links[l].length_m))};
  }
  return m;
}

}  // namespace ntoa
