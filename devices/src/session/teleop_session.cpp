#include "lapsurgie/devices/teleop_session.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string_view>

#include "command_publisher.hpp"
#include "lapsurgie/devices/dds/messages.hpp"
#include "lapsurgie/devices/internal_error.hpp"
#include "lapsurgie/kinematics/status.hpp"
#include "lapsurgie/teleop/supervisor.hpp"

namespace lapsurgie::devices {
namespace {

using teleop::Arm;
using teleop::ArmState;

constexpr std::size_t kRejectedKept = 20;

/// The console state of a frame (publisher thread): the text of events
/// only when events happened since the last state that went out.
dds::ConsoleStateView console_state_view(const dds::CommandFrame& frame, bool with_status) {
  dds::ConsoleStateView view;
  view.stamp = 1e-9 * static_cast<double>(frame.stamp_ns);
  for (Arm arm : teleop::kArms) {
    const dds::ArmCommand& in = frame.arm(arm);
    dds::ArmStatusView& out = view.arms[teleop::index_of(arm)];
    out.state = in.state;
    out.theta1 = in.theta1;
    out.theta2 = in.theta2;
    out.insertion = in.insertion;
    if (in.inverse_status) out.ik_status = std::string(kinematics::to_string(*in.inverse_status));
  }
  view.operator_present = frame.operator_present;
  view.clutch = frame.clutch;
  view.robot_state = std::string(teleop::to_string(frame.robot));
  if (with_status) view.status_text = std::string(std::string_view(frame.status_text));
  return view;
}

}  // namespace

bool keyboard_pedals_count_for(bool dvrk_master, teleop::PedalSource pedals) {
  return !dvrk_master || pedals != teleop::PedalSource::dvrk;
}

Expected<std::unique_ptr<TeleopSession>> TeleopSession::create(SessionOptions options,
                                                               std::unique_ptr<MasterInput> master) {
  if (!master) return Error{"teleop session: no master input"};
  auto settings = dds::validate(options.dds);
  if (!settings) return settings.error();
  if (!(std::isfinite(options.console_state_rate_hz) && options.console_state_rate_hz > 0.0)) {
    return Error{"teleop session: console state rate must be positive"};
  }
  std::unique_ptr<TeleopSession> session(new TeleopSession(std::move(options), std::move(master)));
  TeleopSession* self = session.get();
  dds::RobotLinkCallbacks callbacks;
  callbacks.on_measured = [self](Arm arm, const dds::MeasuredArm& measured) {
    const double now = self->loop_->now();
    self->loop_->post_measured_state(arm, now, measured.base_T_ee);
    {
      const std::lock_guard lock(self->measured_mutex_);
      self->measured_wrist_[teleop::index_of(arm)] = MeasuredWrist{now, measured.base_T_ee};
    }
  };
  callbacks.on_operating_state = [self](const dds::RobotOperatingReport& report) {
    self->loop_->post_robot_operating_state(report.state);
    self->loop_->post_robot_readiness(report.is_homed, report.is_busy);
  };
  callbacks.on_measured_jaw = [self](Arm arm, double /*stamp*/, double jaw) {
    self->measured_jaw_[teleop::index_of(arm)] = jaw;
  };
  callbacks.on_bridge_state = [self](const dds::BridgeStateView& state) {
    const double now = self->loop_->now();
    const std::lock_guard lock(self->bridge_mutex_);
    self->bridge_state_ = TimedBridgeState{now, state};
  };
  callbacks.on_deadline_missed = [self](Arm arm) {
    ++self->deadline_missed_;
    self->loop_->post_robot_link_lost(arm);
  };
  callbacks.on_rejected = [self](const std::string& topic, const std::string& problem) {
    ++self->rejected_total_;
    const std::lock_guard lock(self->rejected_mutex_);
    if (self->rejected_.size() < kRejectedKept) self->rejected_.push_back(topic + ": " + problem);
  };
  auto link = dds::RobotLink::create(settings.value(), std::move(callbacks));
  if (!link) return link.error();
  session->link_ = std::move(link).value();
  return session;
}

TeleopSession::TeleopSession(SessionOptions options, std::unique_ptr<MasterInput> master)
    : options_(std::move(options)),
      master_(std::move(master)),
      clock_(options_.spin_margin),
      cycles_per_console_state_(static_cast<std::uint64_t>(
          std::max(1.0, std::round(options_.config.loop_rate / options_.console_state_rate_hz)))) {
  CommandPublisher::Callbacks publish;
  publish.commands = [this](const dds::CommandFrame& frame) { publish_frame(frame); };
  publish.console_state = [this](const dds::CommandFrame& frame, bool with_status) {
    link_->publish_console_state(console_state_view(frame, with_status));
  };
  publisher_ = std::make_unique<CommandPublisher>(std::move(publish));
  loop_ = std::make_unique<teleop::TeleopLoopThread>(
      options_.config, clock_, [this](const teleop::CycleResult& result) { on_cycle(result); },
      options_.align_to_master);
  // Taken in the first cycle, before anything can engage.
  for (teleop::Arm arm : teleop::kArms) {
    loop_->post_rcm_calibration(arm, options_.rcm_calibration[teleop::index_of(arm)]);
  }
  if (options_.registered_base_T_cam) loop_->post_base_T_cam(*options_.registered_base_T_cam);
  loop_->set_keyboard_pedals_count(options_.keyboard_pedals_count);
  loop_->set_master_pedals_count(options_.master_pedals_count);
}

TeleopSession::~TeleopSession() {
  stop();
  link_.reset();  // never started: still before the loop it posts into
}

Expected<bool> TeleopSession::start() {
  if (started_) return Error{"teleop session already started"};
  started_ = true;
  publisher_->start();  // before the first cycle offers a frame
  loop_->start();
  MasterSink sink;
  sink.sample = [this](Arm arm, const teleop::MasterSample& sample) {
    teleop::MasterSample stamped = sample;
    stamped.t = loop_->now();
    ++master_samples_;
    loop_->post_master_sample(arm, stamped);
  };
  sink.pedals = [this](const teleop::Pedals& pedals) { loop_->post_pedals(pedals); };
  sink.engage = [this](Arm arm, bool engage) { loop_->post_engage(arm, engage); };
  sink.acknowledge = [this] { loop_->post_acknowledge(); };
  sink.teleop_enable = [this](bool enable) { teleop_enable(enable); };
  sink.second_writer = [this](std::optional<Arm> arm, const std::string& what) {
    loop_->post_master_second_writer(arm, what);
  };
  sink.now = [this] { return loop_->now(); };
  {
    const std::lock_guard lock(internal_error_target_->mutex);
    internal_error_target_->loop = loop_.get();
  }
  set_internal_error_handler([target = internal_error_target_](const std::string& what) {
    const std::lock_guard lock(target->mutex);
    if (target->loop != nullptr) target->loop->post_internal_error(what);
  });
  auto started = master_->start(std::move(sink));
  if (!started) {
    release_internal_error_handler();
    loop_->stop();
    publisher_->stop();
    return started.error();
  }
  return true;
}

void TeleopSession::release_internal_error_handler() {
  set_internal_error_handler({});
  const std::lock_guard lock(internal_error_target_->mutex);  // waits for a report under way
  internal_error_target_->loop = nullptr;
}

void TeleopSession::stop() {
  if (!started_ || stopped_) return;
  stopped_ = true;
  // Inputs first, then the loop (no more commands), then the publisher
  // (it writes the last frame), then the link, whose callbacks post into
  // the loop: once reset, none runs any more.
  master_->stop();
  loop_->stop();
  publisher_->stop();
  final_link_statistics_ = link_->statistics();
  link_.reset();
  release_internal_error_handler();
  poll();
}

dds::RobotLinkStatistics TeleopSession::link_statistics() const {
  return link_ ? link_->statistics() : final_link_statistics_;
}

void TeleopSession::request_engage(Arm arm, bool engage) { loop_->post_engage(arm, engage); }

void TeleopSession::acknowledge() { loop_->post_acknowledge(); }

Expected<bool> TeleopSession::set_scale(double scale) {
  if (!(std::isfinite(scale) && scale >= teleop::kMinScale && scale <= teleop::kMaxScale)) {
    std::ostringstream message;
    message << "scale: must be " << teleop::kMinScale << "–" << teleop::kMaxScale << " (got " << scale << ")";
    return Error{message.str()};
  }
  loop_->post_scale(scale);
  return true;
}

void TeleopSession::set_absolute_orientation(bool requested) { loop_->post_absolute_orientation(requested); }

std::optional<MeasuredWrist> TeleopSession::measured_wrist(teleop::Arm arm) const {
  const std::lock_guard lock(measured_mutex_);
  return measured_wrist_[teleop::index_of(arm)];
}

void TeleopSession::set_master_sample_observer(teleop::TeleopLoopThread::MasterSampleObserver observer) {
  loop_->set_master_sample_observer(std::move(observer));
}

void TeleopSession::set_rcm_calibration(teleop::Arm arm, const teleop::RcmCalibration& calibration) {
  loop_->post_rcm_calibration(arm, calibration);
}

void TeleopSession::set_base_T_cam(const Eigen::Isometry3d& base_T_cam) {
  loop_->post_base_T_cam(base_T_cam);
}

// The loop ORs them with the master's (when they count) and lets them go
// 200 ms after the last post: the GUI's heartbeat.
void TeleopSession::set_keyboard_pedals(const teleop::Pedals& pedals) { loop_->post_keyboard_pedals(pedals); }

void TeleopSession::frame_presented() { loop_->post_frame_presented(); }

void TeleopSession::report_internal_error(const std::string& what) { loop_->post_internal_error(what); }

void TeleopSession::teleop_enable(bool enable) {
  for (Arm arm : teleop::kArms) loop_->post_engage(arm, enable);
}

LinkStatus TeleopSession::link_status() const {
  LinkStatus status;
  status.domain_id = options_.dds.domain_id;
  status.master_description = master_->describe();
  status.configured_loop_rate = options_.config.loop_rate;
  status.loop_realtime = loop_->realtime();
  status.master_samples = master_samples_;
  status.deadline_missed = deadline_missed_;
  status.rejected_inputs = rejected_total_ + master_->rejected();
  status.link = link_statistics();
  return status;
}

const teleop::TeleopLoopThread::Telemetry& TeleopSession::telemetry() const { return loop_->telemetry(); }

std::optional<TimedBridgeState> TeleopSession::bridge_state() const {
  const std::lock_guard lock(bridge_mutex_);
  return bridge_state_;
}

void TeleopSession::request_bridge(const std::string& request) {
  if (link_) link_->publish_bridge_request(request);
}

void TeleopSession::poll(const std::function<void(const teleop::Event&)>& on_event) {
  for (teleop::Event& event : loop_->take_events()) {
    // A script plays the operator: it asks again when its request expired
    // (the picture came late); --auto-engage (once) never does.
    if (event.arm && event.name == teleop::transition_events::engage_expired) {
      engage_requested_in_ready_[teleop::index_of(*event.arm)] = false;
    }
    if (on_event) on_event(event);
    events_.push_back(std::move(event));
  }
  // A console left running for a day keeps the newest events, not all.
  if (events_.size() > kKeptEvents) events_.erase(events_.begin(), events_.end() - kKeptEvents / 2);
  if (options_.engage_policy != EngagePolicy::on_request && !stopped_) apply_engage_policy();
}

void TeleopSession::apply_engage_policy() {
  const auto latest = telemetry().latest();
  if (!latest) return;
  for (Arm arm : teleop::kArms) {
    const std::size_t i = teleop::index_of(arm);
    const teleop::ArmTelemetry& seen = latest->arms[i];
    // Asked only when the supervisor's other engage conditions hold: a
    // request expires after 2 s, and one made before the operator is
    // there would be gone by the time they are.
    const bool could_engage =
        seen.state == ArmState::ready && latest->pedals.operator_present && seen.master_fresh;
    if (options_.engage_policy == EngagePolicy::once) {
      if (could_engage && engage_once_pending_[i]) {
        loop_->post_engage(arm, true);
        engage_once_pending_[i] = false;
      }
      continue;
    }
    // whenever_ready: one request per stay in ready; a disengage the
    // supervisor makes ends the stay, and the arm is asked again on its next.
    if (seen.state != ArmState::ready) {
      engage_requested_in_ready_[i] = false;
    } else if (could_engage && !engage_requested_in_ready_[i]) {
      loop_->post_engage(arm, true);
      engage_requested_in_ready_[i] = true;
    }
  }
}

// The loop thread: plain arithmetic and one copy into the publisher's slot;
// no DDS call, no lock, no allocation.
void TeleopSession::on_cycle(const teleop::CycleResult& result) {
  if (observations_.started == 0.0) observations_.started = result.t;
  dds::CommandFrame frame;
  frame.cycle = ++cycles_;
  frame.stamp_ns = dds::wall_clock_now_ns();
  for (Arm arm : teleop::kArms) {
    const teleop::ArmCycle& in = result.arm(arm);
    dds::ArmCommand& command = frame.arm(arm);
    command.published = in.published;
    command.fresh = in.fresh;
    if (in.published) {
      command.base_T_ee = dds::FramePose::from(in.base_T_ee);
      command.base_T_tt = dds::FramePose::from(in.base_T_tt);
      command.jaw = in.jaw;
      command.master_stamp_ns = in.master_stamp_ns;
    }
    command.state = in.state;
    command.theta1 = in.theta1;
    command.theta2 = in.theta2;
    command.insertion = in.insertion;
    command.inverse_status = in.inverse_status;

    ArmObservations& out = observations_.arms[teleop::index_of(arm)];
    const auto state = static_cast<std::size_t>(in.state);
    ++out.cycles_in_state[state];
    if (out.first_time_in_state[state] < 0.0) out.first_time_in_state[state] = result.t - observations_.started;
    if (in.published) {
      ++out.published;
      out.max_theta = std::max({out.max_theta, std::abs(in.theta1), std::abs(in.theta2)});
    }
    if (in.published && in.fresh) ++out.fresh;
    if (in.inverse_status == kinematics::Status::limited) ++out.limited;
    if (in.speed_clamped) ++out.speed_clamped;
    if (in.tracking_position_error) {
      ++out.tracking_samples;
      out.tracking_position_sum += *in.tracking_position_error;
      out.tracking_position_max = std::max(out.tracking_position_max, *in.tracking_position_error);
      out.tracking_orientation_max =
          std::max(out.tracking_orientation_max, in.tracking_orientation_error.value_or(0.0));
    }
  }
  frame.operator_present = result.console.operator_present;
  frame.clutch = result.console.clutch;
  frame.robot = result.console.robot;
  frame.new_status = !result.events.empty();
  if (frame.new_status) frame.status_text = std::string_view(result.events.back().message);
  if (++cycles_since_state_ >= cycles_per_console_state_ || frame.new_status) {
    cycles_since_state_ = 0;
    frame.console_state_due = true;
  }
  publisher_->offer(frame);
}

void TeleopSession::publish_frame(const dds::CommandFrame& frame) {
  link_->publish_commands(frame);
  const std::int64_t now_ns = dds::wall_clock_now_ns();
  for (Arm arm : teleop::kArms) {
    const dds::ArmCommand& command = frame.arm(arm);
    const std::size_t i = teleop::index_of(arm);
    // Once per master sample: a cycle that re-solves the same sample is not
    // that sample's latency again.
    if (command.published && command.fresh && command.master_stamp_ns > last_published_master_stamp_ns_[i]) {
      last_published_master_stamp_ns_[i] = command.master_stamp_ns;
      end_to_end_[i].add(std::max(0.0, 1e-9 * static_cast<double>(now_ns - command.master_stamp_ns)));
    }
  }
}

SessionReport TeleopSession::report() const {
  SessionReport report;
  report.loop_rate = options_.config.loop_rate;
  report.realtime = loop_->realtime();
  report.aligned_to_master = options_.align_to_master;
  report.master = master_->describe();
  report.dds_domain = options_.dds.domain_id;
  report.loop = loop_->statistics();
  report.observations = observations_;
  for (Arm arm : teleop::kArms) {
    report.observations.arms[teleop::index_of(arm)].end_to_end = end_to_end_[teleop::index_of(arm)];
    report.observations.arms[teleop::index_of(arm)].last_master_stamp_ns =
        last_published_master_stamp_ns_[teleop::index_of(arm)];
  }
  report.link = link_statistics();
  report.publisher = publisher_->statistics();
  report.master_samples = master_samples_;
  report.deadline_missed = deadline_missed_;
  for (Arm arm : teleop::kArms) {
    report.measured_jaw[teleop::index_of(arm)] = measured_jaw_[teleop::index_of(arm)].load();
  }
  {
    const std::lock_guard lock(rejected_mutex_);
    report.rejected = rejected_;
  }
  report.events = events_;
  return report;
}

}  // namespace lapsurgie::devices
