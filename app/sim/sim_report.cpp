#include "sim_report.hpp"

#include "lapsurgie/io/atomic_file.hpp"
#include "lapsurgie/io/pose_json.hpp"

namespace lapsurgie::app {
namespace {

using nlohmann::ordered_json;

ordered_json range_json(const sim::Range& range) {
  if (range.empty()) return nullptr;
  return ordered_json::array({range.min, range.max});
}

ordered_json error_json(const sim::ErrorSummary& error) {
  return {{"mean", error.mean()}, {"max", error.max}};
}

ordered_json latency_json(const teleop::LatencyHistogram& histogram) {
  return {{"count", histogram.count()},
          {"p50", histogram.quantile(0.5)},
          {"p99", histogram.quantile(0.99)},
          {"max", histogram.max()}};
}

ordered_json arm_json(const sim::SimulatedArm& arm) {
  const sim::ArmStatistics& s = arm.statistics();
  const sim::ArmOutput& out = arm.output();
  ordered_json latency = latency_json(s.servo_latency);
  latency["stamp_after_reception"] = s.stale_stamps;
  ordered_json resumes = ordered_json::array();
  for (const auto& resume : s.first_resumes) resumes.push_back({{"t_s", resume.t}, {"offset_m", resume.offset}});
  return {
      {"commands_received", s.commands_received},
      {"commands_refused", s.commands_refused},
      {"jaw_commands_received", s.jaw_received},
      {"jaw_commands_refused", s.jaw_refused},
      {"first_refusals", s.first_refusals},
      {"hold_episodes", s.hold_episodes},
      {"impossible_pose_episodes", s.blocked_episodes},
      {"impossible_pose_steps", s.blocked_steps},
      {"beyond_angle_limit_steps", s.beyond_limit_steps},
      {"servo_cp_latency_s", latency},
      {"max_resume_offset_m", s.max_resume_offset},
      {"max_command_offset_m", s.max_command_offset},
      {"first_resumes", resumes},
      {"tracking_error",
       {{"samples", s.tracking_position.count},
        {"position_m", error_json(s.tracking_position)},
        {"rotation_rad", error_json(s.tracking_rotation)}}},
      {"theta1_range_rad", range_json(s.theta1)},
      {"theta2_range_rad", range_json(s.theta2)},
      {"insertion_range_m", range_json(s.insertion)},
      {"final_tip", io::pose_to_json(out.instrument.base_T_tt)},
      {"final_wrist", io::pose_to_json(out.instrument.base_T_ee)},
      {"final_jaw_rad", out.jaw},
      {"final_theta1_rad", out.instrument.theta1},
      {"final_theta2_rad", out.instrument.theta2},
      {"final_insertion_m", out.instrument.insertion},
      {"holding_at_exit", out.holding},
  };
}

ordered_json video_json(const VideoStream& video) {
  const VideoStreamSettings& v = video.settings();
  const VideoStreamStatistics& s = video.statistics();
  const sim::StereoCamera& c = v.camera;
  return {
      {"host", v.host},
      {"port", v.port},
      {"camera",
       {{"source", v.camera_source},
        {"eye_size_px", {c.eye_width, c.eye_height}},
        {"fps", c.fps},
        {"focal_length_px", {c.fx, c.fy}},
        {"principal_point_px", {c.cx, c.cy}},
        {"baseline_mm", c.baseline * 1e3}}},
      {"frames_rendered", s.frames_rendered},
      {"frames_pushed", s.frames_pushed},
      {"frames_dropped_by_sender", s.frames_dropped_by_sender},
      {"push_failures", s.push_failures},
      {"ticks_skipped", s.ticks_skipped},
      {"ticks_without_scene", s.ticks_without_scene},
      {"duration_s", s.duration},
      {"sustained_fps", s.sustained_fps()},
      {"render_s", latency_json(s.render)},
      {"push_s", latency_json(s.push)},
      {"error", s.error.empty() ? ordered_json(nullptr) : ordered_json(s.error)},
  };
}

}  // namespace

ordered_json make_sim_report(const sim::PatientSimulator& simulator, const RunSummary& run) {
  const SimOptions& o = *run.options;
  ordered_json report;
  report["settings"] = {{"domain", o.domain},
                        {"trainer", run.trainer_source},
                        {"profile", run.profile_source},
                        {"rate_hz", o.rate},
                        {"tau_s", o.follower.tau},
                        {"command_timeout_s", o.follower.command_timeout},
                        {"max_speed_m_s", o.follower.max_linear_speed},
                        {"max_angular_speed_rad_s", o.follower.max_angular_speed},
                        {"base_frame", run.base_frame},
                        {"start_disabled", o.start_disabled},
                        {"calibration_targets", o.calibration_targets},
                        {"joint_names", {"theta1", "theta2", "insertion", "jaw"}}};
  report["duration_s"] = run.duration;
  report["stop_reason"] = run.stop_reason;
  const teleop::LoopStatistics& loop = *run.loop;
  report["loop"] = {{"cycles", loop.cycles},
                    {"missed_deadlines", loop.missed_deadlines},
                    {"realtime_scheduling", run.realtime},
                    {"lateness_s", latency_json(loop.lateness)},
                    {"compute_s", latency_json(loop.compute)}};
  report["measured_samples_published"] = run.measured_published;
  report["operating_state_published"] = run.operating_state_published;
  report["final_operating_state"] = teleop::to_string(simulator.operating_state());
  report["link"] = {{"servo_cp_received", run.link_servo_received},
                    {"matched_command_writers", run.matched_command_writers},
                    {"matched_measured_readers", run.matched_measured_readers},
                    {"messages_rejected", run.link_rejected},
                    {"second_writers_refused", run.second_writers_refused},
                    {"second_writer_samples_dropped", run.second_writer_samples_dropped},
                    {"mailbox_dropped", run.mailbox_dropped},
                    {"task_events_published", run.task_link.published},
                    {"task_events_failed", run.task_link.failed},
                    {"matched_task_event_readers", run.task_link.matched_readers}};
  ordered_json arms;
  for (teleop::Arm arm : teleop::kArms) {
    arms[std::string(teleop::to_string(arm))] = arm_json(simulator.arm(arm));
  }
  report["arms"] = std::move(arms);
  report["video"] = run.video != nullptr ? video_json(*run.video) : ordered_json(nullptr);
  report["calibration_camera_video"] =
      run.calib_camera != nullptr ? video_json(*run.calib_camera) : ordered_json(nullptr);
  report["task"] = run.task != nullptr ? run.task->to_json(simulator.task()) : ordered_json(nullptr);
  return report;
}

Expected<bool> write_sim_report(const ordered_json& report, const std::filesystem::path& file) {
  // replace: the last line of defence should a peer's text reach the report unsanitised.
  const std::string text = report.dump(2, ' ', false, ordered_json::error_handler_t::replace) + '\n';
  if (auto written = io::write_file_atomically(file, text); !written) return written.error();
  return true;
}

}  // namespace lapsurgie::app
