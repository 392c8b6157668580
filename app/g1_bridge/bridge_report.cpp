#include "bridge_report.hpp"

#include "lapsurgie/io/atomic_file.hpp"

namespace lapsurgie::app {
namespace {

using nlohmann::ordered_json;
using teleop::Arm;

template <typename Histogram>
ordered_json milliseconds(const Histogram& h) {
  return {{"count", h.count()}, {"p50", h.quantile(0.5) * 1e3}, {"p99", h.quantile(0.99) * 1e3}, {"max", h.max() * 1e3}};
}

template <typename Histogram>
ordered_json microseconds(const Histogram& h) {
  return {{"count", h.count()}, {"p50", h.quantile(0.5) * 1e6}, {"p99", h.quantile(0.99) * 1e6}, {"max", h.max() * 1e6}};
}

ordered_json optional_time(const std::optional<double>& t, double t0) {
  return t ? ordered_json(*t - t0) : ordered_json(nullptr);
}

// [[min, max] per joint], or null before the arm followed.
ordered_json range_json(const robot::ArmVector& low, const robot::ArmVector& high) {
  if (!(low[0] <= high[0])) return nullptr;
  ordered_json out = ordered_json::array();
  for (int j = 0; j < 7; ++j) out.push_back({low[j], high[j]});
  return out;
}

ordered_json arm_json(const robot::BridgeArmStatistics& s, const robot::BridgeArmStatus& last) {
  ordered_json holds = ordered_json::object();
  for (std::size_t c = 0; c < robot::kHoldCauseCount; ++c) {
    if (s.hold_cycles[c] == 0 && s.hold_episodes[c] == 0) continue;
    holds[robot::to_string(static_cast<robot::HoldCause>(c))] = {{"episodes", s.hold_episodes[c]},
                                                                {"cycles", s.hold_cycles[c]}};
  }
  return {{"servo_cp_received", s.servo_received},
          {"follow_cycles", s.follow_cycles},
          {"speed_limited_cycles", s.speed_limited_cycles},
          {"inexact_cycles", s.inexact_cycles},
          {"ik_status", {{"ok", s.ik_status[0]}, {"limited", s.ik_status[1]}, {"unreachable", s.ik_status[2]}}},
          {"ik_solve_us", microseconds(s.solve_time)},
          {"holds", holds},
          {"max_joint_step_rad", s.max_joint_step},
          {"q_command_range_rad", range_json(s.q_min, s.q_max)},
          {"max_ik_position_error_m", s.max_tracking_position},
          {"final", {{"mode", last.following ? "following" : "holding"},
                     {"hold_cause", robot::to_string(last.cause)},
                     {"message", last.message},
                     {"q_command_rad", std::vector<double>(last.q_command.data(), last.q_command.data() + 7)},
                     {"q_measured_rad", std::vector<double>(last.q_measured.data(), last.q_measured.data() + 7)}}}};
}

}  // namespace

ordered_json make_bridge_report(const BridgeRun& run) {
  const robot::G1BridgeController& controller = *run.controller;
  const robot::BridgeStatistics& s = controller.statistics();
  const teleop::LoopStatistics& loop = run.loop->loop_statistics();
  const BridgeLoopStatistics& ls = run.loop->statistics();
  ordered_json events = ordered_json::array();
  for (const teleop::Event& e : run.events) {
    events.push_back({{"t_s", e.t - run.t0},
                      {"arm", e.arm ? ordered_json(std::string(teleop::to_string(*e.arm))) : ordered_json(nullptr)},
                      {"name", e.name},
                      {"message", e.message}});
  }
  ordered_json arms = ordered_json::object();
  for (Arm arm : teleop::kArms) {
    arms[std::string(teleop::to_string(arm))] =
        arm_json(s.arms[teleop::index_of(arm)], controller.output().arms[teleop::index_of(arm)]);
  }
  return {{"program", "lapsurgie-g1-bridge"},
          {"config", controller.config().source},
          {"urdf", run.model->source()},
          {"robot_variant", run.model->robot_name()},
          {"console_domain", run.console_domain},
          {"robot_domain", run.robot_domain},
          {"base_frame", controller.config().base_frame},
          {"rate_hz", controller.config().rate_hz},
          {"duration_s", run.duration},
          {"stop_reason", run.stop_reason},
          {"realtime", run.loop->realtime()},
          {"loop", {{"cycles", loop.cycles},
                    {"missed_deadlines", loop.missed_deadlines},
                    {"lateness_ms", milliseconds(loop.lateness)},
                    {"compute_ms", milliseconds(loop.compute)}}},
          {"cycles", s.cycles},
          {"commands", ls.arm_sdk_published},
          {"final_phase", robot::to_string(controller.output().phase)},
          {"final_weight", controller.output().weight},
          {"takeover", {{"started_s", optional_time(s.takeover_started, run.t0)},
                        {"done_s", optional_time(s.takeover_done, run.t0)}}},
          {"release", {{"started_s", optional_time(s.release_started, run.t0)},
                       {"done_s", optional_time(s.release_done, run.t0)},
                       {"refused", s.release_refused}}},
          {"lowstate", {{"received", s.lowstate_received},
                        {"valid", s.lowstate_valid},
                        {"rejected", s.lowstate_rejected},
                        {"crc_failures", s.lowstate_crc_failures},
                        {"last_problem", s.last_lowstate_problem},
                        {"age_ms", milliseconds(s.lowstate_age)}}},
          {"arms", arms},
          {"latency", {{"servo_cp_to_arm_sdk_ms", milliseconds(ls.servo_to_arm_sdk)},
                       {"stamp_to_arm_sdk_ms", milliseconds(ls.stamp_to_arm_sdk)},
                       {"stamp_from_future", ls.stamp_from_future}}},
          {"published", {{"arm_sdk", ls.arm_sdk_published},
                         {"measured", ls.measured_published},
                         {"operating_state", ls.operating_state_published},
                         {"bridge_state", ls.bridge_state_published}}},
          {"links", {{"robot", {{"lowstate_received", run.robot_link.received},
                                {"arm_sdk_published", run.robot_link.published},
                                {"matched_lowstate_writers", run.robot_link.matched_writers},
                                {"matched_arm_sdk_readers", run.robot_link.matched_readers}}},
                     {"console", {{"servo_cp_received", run.console_link.servo_received},
                                  {"matched_servo_cp_writers", run.console_link.matched_command_writers},
                                  {"matched_measured_readers", run.console_link.matched_measured_readers},
                                  {"rejected", run.console_link.rejected},
                                  {"second_writers_refused", run.console_link.second_writers_refused},
                                  {"second_writer_samples_dropped",
                                   run.console_link.second_writer_samples_dropped}}}}},
          {"requests", ls.requests},
          {"mailbox_dropped", run.mailbox_dropped},
          {"events", events}};
}

Expected<bool> write_bridge_report(const ordered_json& report, const std::filesystem::path& file) {
  // replace: the last line of defence should a peer's text reach the report unsanitised.
  const std::string text = report.dump(2, ' ', false, ordered_json::error_handler_t::replace) + "\n";
  if (auto written = io::write_file_atomically(file, text); !written) return written.error();
  return true;
}

}  // namespace lapsurgie::app
