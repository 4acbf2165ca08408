// SPDX-License-Identifier: Apache-2.0
// urdf_import.cpp - a URDF chain as a modified (Craig) DH robot (urdf_import.hpp): the joint axes walked from base
// to tip, the DH frames on their common normals, the rows read back from them, the rest as base and tool.
#include "robot/urdf_import.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include <console_bridge/console.h>
#include <nlohmann/json.hpp>
#include <urdf_parser/urdf_parser.h>

#include "ntoa/cell/robot_block.hpp"

namespace ntoa::robot {

namespace {

using Frame = Eigen::Isometry3d;
using V3 = Eigen::Vector3d;

constexpr double kGeometryTolerance = 1e-12;  // below this, axes are parallel, points coincide
constexpr double kSnap = 1e-14;               // DH values this close to 0 or k pi/2 are made exact
constexpr double kMaxNormalOffset_m = 10.0;   // a common normal farther than this from the axes is refused

struct ChainJoint {
  std::string name;
  V3 point, direction;  // the axis at zero configuration, in the base link's frame
  double min_rad, max_rad, max_velocity_radps;
};

struct Refusal : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// urdfdom reports why it refuses a file through console_bridge, on stderr; kept here instead and joined
// into the refusal's one line (its first message may not name the joint; a later one does).
class UrdfErrors : public console_bridge::OutputHandler {
 public:
  UrdfErrors() { console_bridge::useOutputHandler(this); }
  ~UrdfErrors() override { console_bridge::restorePreviousOutputHandler(); }
  UrdfErrors(const UrdfErrors&) = delete;
  UrdfErrors& operator=(const UrdfErrors&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    std::string line = text;
    for (char& c : line) c = c == '\n' ? ' ' : c;
    all_ += (all_.empty() ? "" : "; ") + line;
  }
  const std::string& text() const { return all_; }

 private:
  std::string all_;
};

urdf::ModelInterfaceSharedPtr parse_model(const std::string& urdf_text) {
  const UrdfErrors errors;
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_text);
  if (!model) {
    throw Refusal("not a URDF robot description (urdfdom: " +
                  (errors.text().empty() ? std::string("no reason given") : errors.text()) + ")");
  }
  return model;
}

Frame frame_of(const urdf::Pose& p) {
  Frame f = Frame::Identity();
  f.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  f.translation() = V3(p.position.x, p.position.y, p.position.z);
  return f;
}

ChainJoint revolute_joint(const urdf::Joint& j, const Frame& at) {
  if (j.type == urdf::Joint::CONTINUOUS)
    throw Refusal("joint " + j.name + ": continuous, so it has no position limits (the controller needs them)");
  if (j.type != urdf::Joint::REVOLUTE)
    throw Refusal("joint " + j.name + ": only revolute joints are supported in the chain");
  if (!j.limits) throw Refusal("joint " + j.name + ": no <limit>");
  if (!(j.limits->lower < j.limits->upper)) throw Refusal("joint " + j.name + ": limit lower must be below upper");
  if (!(j.limits->velocity > 0)) throw Refusal("joint " + j.name + ": limit velocity must be positive");
  const V3 axis(j.axis.x, j.axis.y, j.axis.z);
  if (!(axis.norm() > kGeometryTolerance)) throw Refusal("joint " + j.name + ": axis has zero length");
  return {j.name,          at.translation(), (at.linear() * axis).normalized(),
          j.limits->lower, j.limits->upper,  j.limits->velocity};
}

// The joints from base to tip at zero configuration, and the tip frame; fixed joints fold into the origins.
std::vector<ChainJoint> walk_chain(const urdf::ModelInterface& model, const ImportOptions& o, Frame& tip) {
  if (!model.getLink(o.base_link)) throw Refusal("--base: no link '" + o.base_link + "' in the URDF");
  if (!model.getLink(o.tip_link)) throw Refusal("--tip: no link '" + o.tip_link + "' in the URDF");
  std::vector<urdf::JointConstSharedPtr> path;  // tip to base
  for (urdf::LinkConstSharedPtr l = model.getLink(o.tip_link); l->name != o.base_link; l = l->getParent()) {
    if (!l->getParent() || !l->parent_joint) {
      throw Refusal("the chain from '" + o.tip_link + "' up does not reach '" + o.base_link +
                    "' (base and tip do not connect)");
    }
    path.push_back(l->parent_joint);
  }
  std::vector<ChainJoint> joints;
  Frame at = Frame::Identity();
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    at = at * frame_of((*it)->parent_to_joint_origin_transform);
    if ((*it)->type != urdf::Joint::FIXED) joints.push_back(revolute_joint(**it, at));
  }
  tip = at;
  if (joints.empty())
    throw Refusal("the chain from '" + o.base_link + "' to '" + o.tip_link + "' has no revolute joint");
  return joints;
}

V3 foot_on_line(const ChainJoint& line, const V3& p) {
  return line.point + (p - line.point).dot(line.direction) * line.direction;
}

V3 perpendicular_part(const V3& v, const V3& axis) { return v - v.dot(axis) * axis; }

// A unit vector perpendicular to `axis`, as close to `hint` as possible.
V3 perpendicular_unit(const V3& hint, const V3& axis) {
  V3 x = perpendicular_part(hint, axis);
  if (x.norm() < 1e-6) x = perpendicular_part(std::abs(axis.x()) < 0.9 ? V3::UnitX() : V3::UnitY(), axis);
  return x.normalized();
}

// Frame i of the modified convention: z along axis i, origin and x along the common normal to axis i + 1.
// Parallel axes: x towards the next axis, origin at the previous origin's foot on this axis; the last axis
// (and coincident ones) keep the previous frame's x.
Frame dh_frame(const std::vector<ChainJoint>& axes, std::size_t i, const Frame& previous) {
  const ChainJoint& axis = axes[i];
  V3 origin = foot_on_line(axis, previous.translation());
  V3 x = perpendicular_unit(previous.linear().col(0), axis.direction);
  if (i + 1 < axes.size()) {
    const ChainJoint& next = axes[i + 1];
    const V3 cross = axis.direction.cross(next.direction);
    if (cross.norm() > kGeometryTolerance) {
      // Closest points of two skew lines: solve for s, t in p + s u, q + t v.
      const V3 w = axis.point - next.point;
      const double b = axis.direction.dot(next.direction), d = axis.direction.dot(w), e = next.direction.dot(w);
      const double s = (b * e - d) / (1 - b * b);
      if (std::abs(s) > kMaxNormalOffset_m) {
        char reason[200];
        std::snprintf(reason, sizeof reason,
                      "joints %s and %s: axes nearly parallel (%.3g rad apart), their common normal lies %.3g m away",
                      axis.name.c_str(), next.name.c_str(), std::asin(std::min(1.0, cross.norm())), std::abs(s));
        throw Refusal(std::string(reason) + " (DH cannot hold them; make them parallel in the URDF)");
      }
      origin = axis.point + s * axis.direction;
      const V3 gap = next.point + ((e + b * s)) * next.direction - origin;
      // Intersecting axes leave the sign of x free: the one nearer the previous x (no needless pi offsets).
      const V3 normal = cross.normalized();
      x = gap.norm() > kGeometryTolerance ? V3(gap.normalized()) : (normal.dot(x) < 0 ? V3(-normal) : normal);
    } else {
      const V3 gap = perpendicular_part(next.point - origin, axis.direction);
      if (gap.norm() > kGeometryTolerance) x = gap.normalized();
    }
  }
  Frame f = Frame::Identity();
  f.linear().col(0) = x;
  f.linear().col(1) = axis.direction.cross(x);
  f.linear().col(2) = axis.direction;
  f.translation() = origin;
  return f;
}

double snapped(double v) {
  if (std::abs(v) < kSnap) return 0.0;
  const double quarter = v / (M_PI / 2);
  const double nearest = std::round(quarter);
  return std::abs(quarter - nearest) * (M_PI / 2) < kSnap ? nearest * (M_PI / 2) : v;
}

// T = Rx(alpha) Tx(a) Rz(theta) Tz(d) read back from the relative frame; refuses (an internal error) when T
// is not of that form.
void dh_row(const Frame& t, const std::string& joint, ImportedJoint& out) {
  const Eigen::Matrix3d& r = t.linear();
  const V3& p = t.translation();
  const double alpha = std::atan2(-r(1, 2), r(2, 2)), theta = std::atan2(-r(0, 1), r(0, 0));
  const double a = p.x(), d = -std::sin(alpha) * p.y() + std::cos(alpha) * p.z();
  Frame rebuilt = Frame::Identity();
  rebuilt.rotate(Eigen::AngleAxisd(alpha, V3::UnitX()))
      .translate(V3(a, 0, 0))
      .rotate(Eigen::AngleAxisd(theta, V3::UnitZ()))
      .translate(V3(0, 0, d));
  if ((rebuilt.matrix() - t.matrix()).cwiseAbs().maxCoeff() > 1e-9) {
    throw Refusal("joint " + joint + ": internal error: the frames do not form a DH row");
  }
  out.a_m = snapped(a);
  out.alpha_rad = snapped(alpha);
  out.d_m = snapped(d);
  out.theta_offset_rad = snapped(theta);
}

RigidTransform<double> rigid(const Frame& f) {
  RigidTransform<double> t;
  t.rotation = f.linear();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) t.rotation(r, c) = std::abs(t.rotation(r, c)) < kSnap ? 0.0 : t.rotation(r, c);
  t.position_m = f.translation();
  for (int k = 0; k < 3; ++k) t.position_m(k) = std::abs(t.position_m(k)) < kSnap ? 0.0 : t.position_m(k);
  return t;
}

void build_robot(const std::vector<ChainJoint>& axes, const Frame& tip, const ImportOptions& o, ImportedRobot& out) {
  std::vector<Frame> frames;
  const ChainJoint& first = axes.front();
  const bool first_on_base_z = (first.direction - V3::UnitZ()).norm() < kGeometryTolerance &&
                               std::hypot(first.point.x(), first.point.y()) < kGeometryTolerance;
  Frame previous = Frame::Identity();
  for (std::size_t i = 0; i < axes.size(); ++i) {
    frames.push_back(dh_frame(axes, i, previous));
    previous = frames.back();
  }
  // The DH base: the world when the first axis is its z axis, else frame 1 itself (row 1 is then zero).
  const Frame base = first_on_base_z ? Frame::Identity() : frames.front();
  out.base = rigid(base);
  out.joints.clear();
  for (std::size_t i = 0; i < axes.size(); ++i) {
    ImportedJoint j;
    j.name = axes[i].name;
    dh_row((i == 0 ? base : frames[i - 1]).inverse() * frames[i], j.name, j);
    j.min_rad = axes[i].min_rad;
    j.max_rad = axes[i].max_rad;
    j.max_velocity_radps = axes[i].max_velocity_radps;
    j.max_acceleration_radps2 = o.max_acceleration_radps2;
    out.joints.push_back(j);
  }
  out.tool = rigid(frames.back().inverse() * tip);
  // Links between consecutive frame origins (base, frames 1..n, tool) that differ.
  std::vector<V3> origins{base.translation()};
  for (const Frame& f : frames) origins.push_back(f.translation());
  origins.push_back(tip.translation());
  out.links.clear();
  for (std::size_t k = 0; k + 1 < origins.size(); ++k) {
    if ((origins[k + 1] - origins[k]).norm() > kGeometryTolerance) {
      out.links.push_back({static_cast<int>(k), static_cast<int>(k + 1), o.link_radius_m});
    }
  }
}

}  // namespace

bool import_urdf(const std::string& urdf_text, const std::string& file, const ImportOptions& options,
                 ImportedRobot& out, std::string& error) {
  try {
    const urdf::ModelInterfaceSharedPtr model = parse_model(urdf_text);
    Frame tip;
    const std::vector<ChainJoint> axes = walk_chain(*model, options, tip);
    out.name = model->getName();
    out.source = file + " (base " + options.base_link + ", tip " + options.tip_link + ")";
    build_robot(axes, tip, options, out);
    // Last, so that a joint's own fault is named first: the joint counts ntoa-sim and ntoa-controller take.
    if (axes.size() < static_cast<std::size_t>(cell::kMinBlockJoints) ||
        axes.size() > static_cast<std::size_t>(cell::kMaxBlockJoints)) {
      throw Refusal("the chain from '" + options.base_link + "' to '" + options.tip_link + "' has " +
                    std::to_string(axes.size()) + " revolute joints; the tools take " +
                    std::to_string(cell::kMinBlockJoints) + " to " + std::to_string(cell::kMaxBlockJoints));
    }
    return true;
  } catch (const Refusal& e) {
    error = file + ": " + e.what();
    return false;
  }
}

namespace {

// Roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll), as URDF writes rotations.
// At pitch +-pi/2 roll and yaw turn about one axis: roll is taken as 0 and yaw carries the rotation.
V3 rpy_of(const Eigen::Matrix3d& r) {
  const double cos_pitch = std::hypot(r(0, 0), r(1, 0));
  const double pitch = std::atan2(-r(2, 0), cos_pitch);
  if (cos_pitch < 1e-12) return V3(0.0, snapped(pitch), snapped(std::atan2(-r(0, 1), r(1, 1))));
  return V3(snapped(std::atan2(r(2, 1), r(2, 2))), snapped(pitch), snapped(std::atan2(r(1, 0), r(0, 0))));
}

nlohmann::json transform_json(const RigidTransform<double>& t) {
  const V3 rpy = rpy_of(t.rotation);
  return {{"position_m", {t.position_m.x(), t.position_m.y(), t.position_m.z()}},
          {"rpy_rad", {rpy.x(), rpy.y(), rpy.z()}}};
}

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

// Text safe inside a // comment: control characters (a newline would end it) become spaces.
std::string comment_text(std::string s) {
  for (char& c : s) c = static_cast<unsigned char>(c) < 0x20 ? ' ' : c;
  return s;
}

std::string transform_cpp(const RigidTransform<double>& t) {
  std::string s = "{{";
  for (int r = 0; r < 3; ++r) {
    s += r ? ", {" : "{";
    for (int c = 0; c < 3; ++c) s += (c ? ", " : "") + number(t.rotation(r, c));
    s += "}";
  }
  return s + "}, {" + number(t.position_m.x()) + ", " + number(t.position_m.y()) + ", " + number(t.position_m.z()) +
         "}}";
}

}  // namespace

std::string camel_case(const std::string& identifier) {
  std::string out;
  bool upper = true;
  for (const char c : identifier) {
    if (c == '_') {
      upper = true;
      continue;
    }
    out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    upper = false;
  }
  return out;
}

std::string robot_block_json(const ImportedRobot& robot) {
  nlohmann::json joints = nlohmann::json::array();
  for (const ImportedJoint& j : robot.joints) {
    joints.push_back({{"name", j.name},
                      {"a_m", j.a_m},
                      {"alpha_rad", j.alpha_rad},
                      {"d_m", j.d_m},
                      {"theta_offset_rad", j.theta_offset_rad},
                      {"min_rad", j.min_rad},
                      {"max_rad", j.max_rad},
                      {"max_velocity_radps", j.max_velocity_radps},
                      {"max_acceleration_radps2", j.max_acceleration_radps2}});
  }
  nlohmann::json links = nlohmann::json::array();
  for (const ImportedLink& l : robot.links)
    links.push_back({{"from", l.from_frame}, {"to", l.to_frame}, {"radius_m", l.radius_m}});
  const nlohmann::json block = {{"name", robot.name},
                                {"convention", "modified"},
                                {"joints", joints},
                                {"base", transform_json(robot.base)},
                                {"tool", transform_json(robot.tool)},
                                {"links", links}};
  return nlohmann::json{{"robot", block}}.dump(2) + "\n";
}

std::string robot_header(const ImportedRobot& robot, const std::string& identifier) {
  const std::string n = std::to_string(robot.joints.size()), l = std::to_string(robot.links.size());
  const std::string spec = "k" + camel_case(identifier) + "Spec", model = camel_case(identifier) + "Model";
  std::ostringstream h;
  h << "// " << identifier << ".hpp - generated by ntoa-robot from " << comment_text(robot.source) << "; do not edit.\n"
    << "// Modified (Craig) DH rows: a_m, alpha_rad, d_m, theta_offset_rad, min_rad, max_rad, max_velocity_radps,\n"
    << "// max_acceleration_radps2 (URDF has no acceleration limits: the importer's --max-acceleration).\n"
    << "#pragma once\n\n#include \"ntoa/kinematics/robot_spec.hpp\"\n\nnamespace ntoa::robots {\n\n"
    << "inline constexpr RobotSpec<" << n << ", " << l << "> " << spec << "{\n    DhConvention::modified,\n    {{";
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    const ImportedJoint& j = robot.joints[i];
    h << (i ? "\n      " : "") << "{" << number(j.a_m) << ", " << number(j.alpha_rad) << ", " << number(j.d_m) << ", "
      << number(j.theta_offset_rad) << ", " << number(j.min_rad) << ", " << number(j.max_rad) << ", "
      << number(j.max_velocity_radps) << ", " << number(j.max_acceleration_radps2) << "}"
      << (i + 1 < robot.joints.size() ? "," : "") << "  // " << comment_text(j.name);
  }
  h << "\n    }},\n    " << transform_cpp(robot.tool) << ",\n    {{";
  for (std::size_t k = 0; k < robot.links.size(); ++k) {
    const ImportedLink& link = robot.links[k];
    h << (k ? ", " : "") << "frame_link(" << link.from_frame << ", " << link.to_frame << ", " << number(link.radius_m)
      << ")";
  }
  h << "}},\n    " << transform_cpp(robot.base) << "};\n\n"
    << "// The model type carries only the features this robot uses (robot_feature).\n"
    << "template <typename Scalar>\nusing " << model << " = ModelOf<Scalar, " << spec << ">;\n\n"
    << "template <typename Scalar>\n"
    << model << "<Scalar> " << identifier << "_model() {\n"
    << "  return model_of<Scalar, " << spec << ">();\n}\n\n}  // namespace ntoa::robots\n";
  return h.str();
}

}  // namespace ntoa::robot
