#include "g1_kdl_urdf.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <exception>
#include <mutex>
#include <sstream>

namespace lapsurgie::robot::detail {
namespace {

// The links of each chain, in order (docs/g1.md "Kinematics").
constexpr std::array<std::string_view, 4> kWaistLinks{"pelvis", "waist_yaw_link", "waist_roll_link",
                                                      "torso_link"};
constexpr std::array<std::string_view, 7> kArmLinks{
    "shoulder_pitch_link", "shoulder_roll_link", "shoulder_yaw_link", "elbow_link",
    "wrist_roll_link",     "wrist_pitch_link",   "wrist_yaw_link"};

// urdfdom reports why it refuses a text only through console_bridge (to
// stderr by default). This handler collects the errors for our message and
// keeps the console quiet while we parse.
class CollectedErrors final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    std::string trimmed = text;
    while (!trimmed.empty() && (trimmed.back() == '\n' || trimmed.back() == '\r')) trimmed.pop_back();
    if (!text_.empty()) text_ += "; ";
    text_ += trimmed;
  }
  [[nodiscard]] const std::string& text() const { return text_; }

 private:
  std::string text_;
};

// console_bridge's handler is process-wide: parses take turns.
std::mutex& parse_mutex() {
  static std::mutex mutex;
  return mutex;
}

struct Parsed {
  urdf::ModelInterfaceSharedPtr model;
  std::string errors;
};

Parsed parse_with_urdfdom(std::string_view urdf_xml) {
  const std::lock_guard lock(parse_mutex());
  CollectedErrors errors;
  console_bridge::useOutputHandler(&errors);
  Parsed parsed;
  try {
    parsed.model = urdf::parseURDF(std::string(urdf_xml));
  } catch (const std::exception& error) {
    parsed.model.reset();
    errors.log(error.what(), console_bridge::CONSOLE_BRIDGE_LOG_ERROR, nullptr, 0);
  }
  console_bridge::restorePreviousOutputHandler();
  parsed.errors = errors.text();
  return parsed;
}

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "of unknown type";
  }
}

KDL::Frame to_kdl(const urdf::Pose& pose) {
  return {KDL::Rotation::Quaternion(pose.rotation.x, pose.rotation.y, pose.rotation.z, pose.rotation.w),
          KDL::Vector(pose.position.x, pose.position.y, pose.position.z)};
}

class ChainReader {
 public:
  ChainReader(const urdf::ModelInterface& model, std::string_view source) : model_(model), source_(source) {}

  // The joint whose child is `link`, checked to hang from `parent` and to
  // be revolute with usable limits; appended to `chain` as a KDL segment.
  Expected<JointLimit> append(const std::string& parent, const std::string& link, std::string_view arm,
                              KDL::Chain& chain, std::string& joint_name) const {
    const urdf::LinkConstSharedPtr child = model_.getLink(link);
    if (!child) return refuse("link '" + link + "' of the " + std::string(arm) + " chain is missing");
    const urdf::JointSharedPtr joint = child->parent_joint;
    if (!joint) return refuse("link '" + link + "' has no parent joint (expected one from '" + parent + "')");
    joint_name = joint->name;
    if (joint->parent_link_name != parent) {
      return refuse("joint '" + joint->name + "' connects '" + joint->parent_link_name + "' to '" + link +
                    "', expected '" + parent + "' to '" + link + "'");
    }
    if (joint->type != urdf::Joint::REVOLUTE) {
      return refuse("joint '" + joint->name + "' is " + type_name(joint->type) +
                    ", the G1 arm chains need revolute joints with limits");
    }
    const urdf::JointLimitsSharedPtr& limit = joint->limits;
    if (!limit) return refuse("joint '" + joint->name + "' has no <limit>");
    if (!std::isfinite(limit->lower) || !std::isfinite(limit->upper) || !(limit->lower < limit->upper)) {
      std::ostringstream text;
      text << "joint '" << joint->name << "' needs finite limits with lower < upper (got lower "
           << limit->lower << ", upper " << limit->upper << ")";
      return refuse(text.str());
    }
    if (!std::isfinite(limit->velocity) || !(limit->velocity > 0.0)) {
      std::ostringstream text;
      text << "joint '" << joint->name << "' needs a finite velocity limit > 0 (got " << limit->velocity
           << ")";
      return refuse(text.str());
    }
    const KDL::Vector axis(joint->axis.x, joint->axis.y, joint->axis.z);
    if (!std::isfinite(axis.Norm()) || axis.Norm() < 1e-9) {
      return refuse("joint '" + joint->name + "' has no usable <axis>");
    }
    // KDL wants the joint's origin and axis in the parent link's frame; the
    // segment's tip is the child link's frame at q = 0 (URDF's joint frame).
    const KDL::Frame parent_T_joint = to_kdl(joint->parent_to_joint_origin_transform);
    const KDL::Joint kdl_joint(joint->name, parent_T_joint.p, parent_T_joint.M * axis, KDL::Joint::RotAxis);
    chain.addSegment(KDL::Segment(link, kdl_joint, parent_T_joint));
    return JointLimit{limit->lower, limit->upper, limit->velocity};
  }

  [[nodiscard]] Error refuse(const std::string& what) const {
    return Error{std::string(source_) + ": " + what};
  }

 private:
  const urdf::ModelInterface& model_;
  std::string_view source_;
};

Expected<G1UrdfArm> read_arm(const ChainReader& reader, teleop::Arm side) {
  const std::string arm = std::string(teleop::to_string(side)) + " arm";
  G1UrdfArm out;
  std::string parent(kWaistLinks[0]);
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string link(kWaistLinks[i + 1]);
    auto limit = reader.append(parent, link, arm, out.chain, out.waist_names[i]);
    if (!limit) return limit.error();
    out.waist_limits[i] = limit.value();
    parent = link;
  }
  for (std::size_t i = 0; i < 7; ++i) {
    const std::string link = std::string(teleop::to_string(side)) + "_" + std::string(kArmLinks[i]);
    auto limit = reader.append(parent, link, arm, out.chain, out.joint_names[i]);
    if (!limit) return limit.error();
    out.limits[i] = limit.value();
    parent = link;
  }
  return out;
}

}  // namespace

Expected<G1Urdf> read_g1_urdf(std::string_view urdf_xml, std::string_view source) {
  const Parsed parsed = parse_with_urdfdom(urdf_xml);
  if (!parsed.model) {
    return Error{std::string(source) + ": not a usable URDF (urdfdom: " +
                 (parsed.errors.empty() ? std::string("no reason given") : parsed.errors) + ")"};
  }
  const ChainReader reader(*parsed.model, source);
  G1Urdf out;
  out.robot_name = parsed.model->getName();
  for (const teleop::Arm side : teleop::kArms) {
    auto arm = read_arm(reader, side);
    if (!arm) return arm.error();
    out.arms[teleop::index_of(side)] = std::move(arm).value();
  }
  return out;
}

}  // namespace lapsurgie::robot::detail
