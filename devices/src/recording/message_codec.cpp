#include "message_codec.hpp"

#include <nlohmann/json.hpp>

#include "dds/conversions.hpp"

namespace lapsurgie::devices::recording {
namespace {

using dds::to_nanoseconds;
using dds::to_time_ns;

geometry_msgs::msg::Pose to_pose(const std::array<double, 3>& p, const std::array<double, 4>& q_xyzw) {
  geometry_msgs::msg::Pose pose;
  pose.position().x(p[0]);
  pose.position().y(p[1]);
  pose.position().z(p[2]);
  pose.orientation().x(q_xyzw[0]);
  pose.orientation().y(q_xyzw[1]);
  pose.orientation().z(q_xyzw[2]);
  pose.orientation().w(q_xyzw[3]);
  return pose;
}

void from_pose(const geometry_msgs::msg::Pose& pose, std::array<double, 3>& p, std::array<double, 4>& q_xyzw) {
  p = {pose.position().x(), pose.position().y(), pose.position().z()};
  q_xyzw = {pose.orientation().x(), pose.orientation().y(), pose.orientation().z(), pose.orientation().w()};
}

lapsurgie_msgs::msg::ArmLoopTelemetry to_arm(const teleop::ArmTelemetry& a, const teleop::ArmCycleInputs& in) {
  lapsurgie_msgs::msg::ArmLoopTelemetry m;
  m.state(static_cast<std::uint8_t>(a.state));
  m.published(a.published);
  m.fresh(a.fresh);
  m.speed_clamped(a.speed_clamped);
  m.inverse_ran(a.inverse_ran);
  m.inverse_status(static_cast<std::uint8_t>(a.inverse_status));
  m.theta1(a.theta1);
  m.theta2(a.theta2);
  m.insertion(a.insertion);
  m.position_residual(a.position_residual);
  m.orientation_residual(a.orientation_residual);
  m.jaw(a.jaw);
  m.tracking_valid(a.tracking_valid);
  m.tracking_position_error(a.tracking_position_error);
  m.tracking_orientation_error(a.tracking_orientation_error);
  m.orientation_mode(static_cast<std::uint8_t>(a.orientation_mode));
  m.master_fresh(a.master_fresh);
  m.robot_link_up(a.robot_link_up);
  m.master_age(a.master_age);
  m.measured_age(a.measured_age);
  m.master_stamp_ns(a.master_stamp_ns);
  m.command_wrist(to_pose(a.command_ee_position, a.command_ee_quaternion_xyzw));
  m.command_tip(to_pose(a.command_tt_position, a.command_tt_quaternion_xyzw));
  m.master_posted(in.master_posted);
  m.engage(in.engage);
  m.measured(in.measured);
  m.measured_t(in.measured_t);
  m.measured_has_pose(in.measured_has_pose);
  m.measured_wrist(to_pose(in.measured_position, in.measured_quaternion_xyzw));
  m.link_lost(in.link_lost);
  m.link_lost_t(in.link_lost_t);
  m.rcm_calibration(in.rcm_calibration);
  m.second_writer(in.second_writer);
  m.second_writer_t(in.second_writer_t);
  return m;
}

void from_arm(const lapsurgie_msgs::msg::ArmLoopTelemetry& m, teleop::ArmTelemetry& a, teleop::ArmCycleInputs& in) {
  a.state = static_cast<teleop::ArmState>(m.state());
  a.published = m.published();
  a.fresh = m.fresh();
  a.speed_clamped = m.speed_clamped();
  a.inverse_ran = m.inverse_ran();
  a.inverse_status = static_cast<kinematics::Status>(m.inverse_status());
  a.theta1 = m.theta1();
  a.theta2 = m.theta2();
  a.insertion = m.insertion();
  a.position_residual = m.position_residual();
  a.orientation_residual = m.orientation_residual();
  a.jaw = m.jaw();
  a.tracking_valid = m.tracking_valid();
  a.tracking_position_error = m.tracking_position_error();
  a.tracking_orientation_error = m.tracking_orientation_error();
  a.orientation_mode = static_cast<teleop::OrientationMode>(m.orientation_mode());
  a.master_fresh = m.master_fresh();
  a.robot_link_up = m.robot_link_up();
  a.master_age = m.master_age();
  a.measured_age = m.measured_age();
  a.master_stamp_ns = m.master_stamp_ns();
  from_pose(m.command_wrist(), a.command_ee_position, a.command_ee_quaternion_xyzw);
  from_pose(m.command_tip(), a.command_tt_position, a.command_tt_quaternion_xyzw);
  in.master_posted = m.master_posted();
  in.engage = m.engage();
  in.measured = m.measured();
  in.measured_t = m.measured_t();
  in.measured_has_pose = m.measured_has_pose();
  from_pose(m.measured_wrist(), in.measured_position, in.measured_quaternion_xyzw);
  in.link_lost = m.link_lost();
  in.link_lost_t = m.link_lost_t();
  in.rcm_calibration = m.rcm_calibration();
  in.second_writer = m.second_writer();
  in.second_writer_t = m.second_writer_t();
}

}  // namespace

lapsurgie_msgs::msg::LoopTelemetry to_message(const teleop::TelemetryRecord& r, std::int64_t wall_ns) {
  lapsurgie_msgs::msg::LoopTelemetry m;
  m.header().stamp(to_time_ns(wall_ns));
  m.t(r.t);
  m.lateness(r.lateness);
  m.compute(r.compute);
  m.cycle(r.cycle);
  m.events(r.events);
  m.missed_deadlines(r.missed_deadlines);
  m.scale(r.scale);
  m.clutch(r.pedals.clutch);
  m.operator_present(r.pedals.operator_present);
  m.camera(r.pedals.camera);
  m.clutch_taps(r.pedals.clutch_taps);
  m.robot(static_cast<std::uint8_t>(r.robot));
  m.any_fault_latched(r.any_fault_latched);
  for (std::size_t i = 0; i < 2; ++i) m.arms()[i] = to_arm(r.arms[i], r.inputs.arms[i]);
  const teleop::CycleInputs& in = r.inputs;
  m.inputs_taken(in.taken);
  m.acknowledge(in.acknowledge);
  m.scale_requested(in.scale_requested);
  m.scale_request(in.scale);
  m.absolute_orientation(in.absolute_orientation);
  m.robot_state(in.robot_state);
  m.readiness(in.readiness);
  m.registration_changed(in.base_T_cam);
  m.registration(to_pose(in.base_T_cam_position, in.base_T_cam_quaternion_xyzw));
  m.internal_error(in.internal_error);
  m.internal_error_t(in.internal_error_t);
  m.frame_presented(in.frame_presented);
  m.frame_presented_t(in.frame_presented_t);
  return m;
}

teleop::TelemetryRecord to_record(const lapsurgie_msgs::msg::LoopTelemetry& m) {
  teleop::TelemetryRecord r;
  // Zero the padding too: a decoded record is byte-for-byte the recorded one.
  std::memset(static_cast<void*>(&r), 0, sizeof r);
  r.t = m.t();
  r.lateness = m.lateness();
  r.compute = m.compute();
  r.cycle = m.cycle();
  r.events = m.events();
  r.missed_deadlines = m.missed_deadlines();
  r.scale = m.scale();
  r.pedals.clutch = m.clutch();
  r.pedals.operator_present = m.operator_present();
  r.pedals.camera = m.camera();
  r.pedals.clutch_taps = m.clutch_taps();
  r.robot = static_cast<teleop::RobotOperatingState>(m.robot());
  r.any_fault_latched = m.any_fault_latched();
  for (std::size_t i = 0; i < 2; ++i) from_arm(m.arms()[i], r.arms[i], r.inputs.arms[i]);
  teleop::CycleInputs& in = r.inputs;
  in.taken = m.inputs_taken();
  in.acknowledge = m.acknowledge();
  in.scale_requested = m.scale_requested();
  in.scale = m.scale_request();
  in.absolute_orientation = m.absolute_orientation();
  in.robot_state = m.robot_state();
  in.readiness = m.readiness();
  in.base_T_cam = m.registration_changed();
  from_pose(m.registration(), in.base_T_cam_position, in.base_T_cam_quaternion_xyzw);
  in.internal_error = m.internal_error();
  in.internal_error_t = m.internal_error_t();
  in.frame_presented = m.frame_presented();
  in.frame_presented_t = m.frame_presented_t();
  return r;
}

lapsurgie_msgs::msg::MasterInput to_message(teleop::Arm arm, std::uint64_t index, const teleop::MasterSample& s,
                                            const std::string& master_name) {
  lapsurgie_msgs::msg::MasterInput m;
  m.header().stamp(to_time_ns(s.stamp_ns));
  m.header().frame_id(master_name);
  m.arm(std::string(teleop::to_string(arm)));
  m.index(index);
  m.t(s.t);
  std::array<double, 3> p{};
  std::array<double, 4> q{};
  teleop::store_pose(s.master_T_m, p, q);
  m.master_pose(to_pose(p, q));
  m.gripper(s.gripper);
  m.gripper_valid(s.gripper_valid);
  m.has_gripper_t(s.gripper_t.has_value());
  m.gripper_t(s.gripper_t.value_or(0.0));
  m.stamp_ns(s.stamp_ns);
  m.receive_wall_ns(s.receive_wall_ns);
  return m;
}

Expected<RecordedMasterInput> to_master_input(const lapsurgie_msgs::msg::MasterInput& m) {
  RecordedMasterInput out;
  if (m.arm() == "left") {
    out.arm = teleop::Arm::left;
  } else if (m.arm() == "right") {
    out.arm = teleop::Arm::right;
  } else {
    return Error{"master_input: arm '" + m.arm() + "' is not left or right"};
  }
  out.index = m.index();
  out.sample.t = m.t();
  std::array<double, 3> p{};
  std::array<double, 4> q{};
  from_pose(m.master_pose(), p, q);
  out.sample.master_T_m = teleop::load_pose(p, q);
  out.sample.gripper = m.gripper();
  out.sample.gripper_valid = m.gripper_valid();
  if (m.has_gripper_t()) out.sample.gripper_t = m.gripper_t();
  out.sample.stamp_ns = m.stamp_ns();
  out.sample.receive_wall_ns = m.receive_wall_ns();
  return out;
}

lapsurgie_msgs::msg::JournalEntry to_message(const lapsurgie::recording::JournalEntry& e) {
  lapsurgie_msgs::msg::JournalEntry m;
  m.header().stamp(to_time_ns(e.wall_ns));
  m.loop_t(e.loop_t);
  m.kind(lapsurgie::recording::to_string(e.kind));
  m.arm(e.arm);
  m.name(e.name);
  m.message(e.message);
  m.detail_json(e.detail.is_null() ? std::string("{}") : e.detail.dump());
  return m;
}

Expected<lapsurgie::recording::JournalEntry> to_journal_entry(const lapsurgie_msgs::msg::JournalEntry& m) {
  lapsurgie::recording::JournalEntry e;
  const auto kind = lapsurgie::recording::journal_kind_from_string(m.kind());
  if (!kind) return Error{"journal entry '" + m.name() + "': kind '" + m.kind() + "' is not a journal kind"};
  e.wall_ns = to_nanoseconds(m.header().stamp());
  e.loop_t = m.loop_t();
  e.kind = *kind;
  e.arm = m.arm();
  e.name = m.name();
  e.message = m.message();
  if (!m.detail_json().empty()) {
    e.detail = nlohmann::json::parse(m.detail_json(), nullptr, false);
    if (e.detail.is_discarded() || !e.detail.is_object()) {
      return Error{"journal entry '" + m.name() + "': detail_json is not a JSON object"};
    }
  }
  return e;
}

lapsurgie_msgs::msg::VideoFrame to_message(const RecordedVideoFrame& f) {
  lapsurgie_msgs::msg::VideoFrame m;
  m.header().stamp(to_time_ns(f.wall_ns));
  m.header().frame_id(f.file);
  m.source_sequence(f.source_sequence);
  m.pts_ns(f.pts_ns);
  m.first_packet_wall_ns(f.first_packet_wall_ns);
  m.stamp_valid(f.stamp_valid);
  m.stamp_capture_ns(f.stamp_capture_ns);
  m.stamp_frame_index(f.stamp_frame_index);
  m.eye_width(f.eye_width);
  m.eye_height(f.eye_height);
  return m;
}

RecordedVideoFrame to_video_frame(const lapsurgie_msgs::msg::VideoFrame& m) {
  RecordedVideoFrame f;
  f.wall_ns = to_nanoseconds(m.header().stamp());
  f.file = m.header().frame_id();
  f.source_sequence = m.source_sequence();
  f.pts_ns = m.pts_ns();
  f.first_packet_wall_ns = m.first_packet_wall_ns();
  f.stamp_valid = m.stamp_valid();
  f.stamp_capture_ns = m.stamp_capture_ns();
  f.stamp_frame_index = static_cast<std::uint32_t>(m.stamp_frame_index());
  f.eye_width = m.eye_width();
  f.eye_height = m.eye_height();
  return f;
}

}  // namespace lapsurgie::devices::recording
