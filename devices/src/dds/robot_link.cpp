#include "lapsurgie/devices/dds/robot_link.hpp"

#include <array>
#include <atomic>
#include <cmath>
#include <mutex>

#include "bridge_conversions.hpp"
#include "conversions.hpp"
#include "crtk_msgs/msg/OperatingStatePubSubTypes.h"
#include "endpoints.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie/common/sanitize_text.hpp"
#include "lapsurgie/math/validation.hpp"
#include "lapsurgie_msgs/msg/BridgeRequestPubSubTypes.h"
#include "lapsurgie_msgs/msg/BridgeStatePubSubTypes.h"
#include "lapsurgie_msgs/msg/ConsoleStatePubSubTypes.h"
#include "qos.hpp"
#include "sample_watchdog.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace lapsurgie::devices::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using geometry_msgs::msg::PoseStamped;
using crtk_msgs::msg::OperatingState;

class RobotLinkImpl final : public RobotLink {
 public:
  RobotLinkImpl(const DdsSettings& settings, RobotLinkCallbacks callbacks,
                std::shared_ptr<SharedParticipant> participant)
      : settings_(settings),
        names_(topic_names(settings)),
        callbacks_(std::move(callbacks)),
        endpoints_(std::move(participant)),
        watchdog_(settings.measured_deadline,
                  [this](std::size_t i) { on_deadline_missed(i == 0 ? teleop::Arm::left : teleop::Arm::right); }) {}

  // The watchdog and the entities first (no callback after this), then the
  // listeners they used.
  ~RobotLinkImpl() override {
    watchdog_.stop();
    endpoints_.close();
  }
  RobotLinkImpl(const RobotLinkImpl&) = delete;
  RobotLinkImpl& operator=(const RobotLinkImpl&) = delete;

  Expected<bool> open();
  void publish_commands(const CommandFrame& frame) override;
  void publish_console_state(const ConsoleStateView& state) override;
  void publish_bridge_request(const std::string& request) override;
  [[nodiscard]] RobotLinkStatistics statistics() const override;

 private:
  void on_measured(teleop::Arm arm, const PoseStamped& msg);
  void on_operating_state(const OperatingState& msg);
  void on_joints(teleop::Arm arm, const sensor_msgs::msg::JointState& msg);
  void on_jaw(teleop::Arm arm, const sensor_msgs::msg::JointState& msg);
  void on_deadline_missed(teleop::Arm arm);
  void on_bridge_state(const lapsurgie_msgs::msg::BridgeState& msg);
  Expected<bool> open_bridge();
  void reject(std::atomic<std::uint64_t>& counter, const std::string& topic, const std::string& problem);

  DdsSettings settings_;
  TopicNames names_;
  RobotLinkCallbacks callbacks_;

  std::array<MatchCounter, 2> servo_matched_;
  std::array<std::unique_ptr<ReaderListener<PoseStamped>>, 2> measured_listeners_;
  std::unique_ptr<ReaderListener<OperatingState>> operating_listener_;
  std::array<std::unique_ptr<ReaderListener<sensor_msgs::msg::JointState>>, 2> joints_listeners_;
  std::array<std::unique_ptr<ReaderListener<sensor_msgs::msg::JointState>>, 2> jaw_listeners_;
  std::unique_ptr<ReaderListener<lapsurgie_msgs::msg::BridgeState>> bridge_listener_;
  Endpoints endpoints_;  // after the listeners: destroyed (closed) before them

  std::array<fdds::DataWriter*, 2> servo_writers_{};
  std::array<fdds::DataWriter*, 2> jaw_writers_{};
  /// Built once (name ["jaw"]): the publisher only sets stamp and value,
  /// so publishing allocates nothing per cycle.
  std::array<sensor_msgs::msg::JointState, 2> jaw_messages_;
  std::array<fdds::DataWriter*, 2> setpoint_writers_{};
  fdds::DataWriter* console_writer_ = nullptr;
  fdds::DataWriter* request_writer_ = nullptr;
  std::mutex request_mutex_;  ///< publish_bridge_request may be called from any thread

  std::atomic<std::uint64_t> servo_published_{0};
  std::atomic<std::uint64_t> measured_received_{0};
  std::atomic<std::uint64_t> measured_rejected_{0};
  std::atomic<std::uint64_t> measured_unheard_{0};
  std::atomic<std::uint64_t> deadline_missed_{0};
  std::atomic<std::uint64_t> operating_state_received_{0};
  std::atomic<std::uint64_t> operating_state_rejected_{0};
  std::atomic<std::uint64_t> joints_received_{0};
  std::atomic<std::uint64_t> joints_rejected_{0};
  std::atomic<std::uint64_t> bridge_state_received_{0};
  std::atomic<std::uint64_t> bridge_state_rejected_{0};
  /// measured_cp's link-loss deadline, per arm (by teleop::index_of). Last:
  /// its thread starts in its constructor and reaches on_deadline_missed,
  /// so every member it touches must be constructed before it.
  SampleWatchdog<2> watchdog_;
};

Expected<bool> RobotLinkImpl::open() {
  using geometry_msgs::msg::PoseStampedPubSubType;
  using sensor_msgs::msg::JointStatePubSubType;
  for (const teleop::Arm arm : teleop::kArms) {
    const std::size_t i = teleop::index_of(arm);
    auto servo = endpoints_.add_writer<PoseStampedPubSubType>(names_.servo_cp[i], qos::stream_writer(),
                                                              &servo_matched_[i]);
    if (!servo) return servo.error();
    servo_writers_[i] = *servo;
    auto jaw = endpoints_.add_writer<JointStatePubSubType>(names_.jaw_servo_jp[i], qos::stream_writer(),
                                                           nullptr);
    if (!jaw) return jaw.error();
    jaw_writers_[i] = *jaw;
    jaw_messages_[i] = to_joint_state({}, {"jaw"}, {0.0});
    auto setpoint = endpoints_.add_writer<PoseStampedPubSubType>(names_.tool_setpoint_cp[i],
                                                                 qos::stream_writer(), nullptr);
    if (!setpoint) return setpoint.error();
    setpoint_writers_[i] = *setpoint;

    measured_listeners_[i] = std::make_unique<ReaderListener<PoseStamped>>(
        endpoints_.gate(), [this, arm](const PoseStamped& msg) { on_measured(arm, msg); });
    // No Deadline QoS requested: it would refuse a writer that offers none
    // (a stock rclcpp publisher); watchdog_ watches the samples instead.
    auto measured = endpoints_.add_reader<PoseStampedPubSubType>(names_.measured_cp[i], qos::reader(),
                                                                 measured_listeners_[i].get());
    if (!measured) return measured.error();

    // Joints and jaw: plain stream readers (the link-loss deadline is measured_cp's).
    joints_listeners_[i] = std::make_unique<ReaderListener<sensor_msgs::msg::JointState>>(
        endpoints_.gate(), [this, arm](const sensor_msgs::msg::JointState& msg) { on_joints(arm, msg); });
    auto joints = endpoints_.add_reader<JointStatePubSubType>(names_.measured_js[i], qos::reader(),
                                                              joints_listeners_[i].get());
    if (!joints) return joints.error();
    jaw_listeners_[i] = std::make_unique<ReaderListener<sensor_msgs::msg::JointState>>(
        endpoints_.gate(), [this, arm](const sensor_msgs::msg::JointState& msg) { on_jaw(arm, msg); });
    auto jaw_reader = endpoints_.add_reader<JointStatePubSubType>(names_.jaw_measured_js[i], qos::reader(),
                                                                  jaw_listeners_[i].get());
    if (!jaw_reader) return jaw_reader.error();
  }
  auto console = endpoints_.add_writer<lapsurgie_msgs::msg::ConsoleStatePubSubType>(
      names_.console_state, qos::state_writer(), nullptr);
  if (!console) return console.error();
  console_writer_ = *console;

  operating_listener_ = std::make_unique<ReaderListener<OperatingState>>(
      endpoints_.gate(), [this](const OperatingState& msg) { on_operating_state(msg); });
  auto operating = endpoints_.add_reader<crtk_msgs::msg::OperatingStatePubSubType>(
      names_.operating_state, qos::reader(), operating_listener_.get());
  if (!operating) return operating.error();
  return open_bridge();
}

Expected<bool> RobotLinkImpl::open_bridge() {
  bridge_listener_ = std::make_unique<ReaderListener<lapsurgie_msgs::msg::BridgeState>>(
      endpoints_.gate(), [this](const lapsurgie_msgs::msg::BridgeState& msg) { on_bridge_state(msg); });
  auto state = endpoints_.add_reader<lapsurgie_msgs::msg::BridgeStatePubSubType>(
      names_.bridge_state, qos::reader(), bridge_listener_.get());
  if (!state) return state.error();
  // A request is an event: reliable, a few kept, so the bridge does not miss it.
  auto request = endpoints_.add_writer<lapsurgie_msgs::msg::BridgeRequestPubSubType>(
      names_.bridge_request, qos::state_writer(), nullptr);
  if (!request) return request.error();
  request_writer_ = *request;
  return true;
}

void RobotLinkImpl::publish_bridge_request(const std::string& request) {
  lapsurgie_msgs::msg::BridgeRequest msg;
  msg.header().stamp(to_time(wall_clock_now()));
  msg.request(request);
  const std::lock_guard lock(request_mutex_);
  request_writer_->write(&msg);
}

void RobotLinkImpl::on_bridge_state(const lapsurgie_msgs::msg::BridgeState& msg) {
  auto view = to_bridge_state_view(msg);
  if (!view) {
    reject(bridge_state_rejected_, names_.bridge_state, view.error().message);
    return;
  }
  bridge_state_received_.fetch_add(1);
  if (callbacks_.on_bridge_state) callbacks_.on_bridge_state(*view);
}

void RobotLinkImpl::publish_commands(const CommandFrame& frame) {
  for (const teleop::Arm arm : teleop::kArms) {
    const ArmCommand& cycle = frame.arm(arm);
    if (!cycle.published) continue;
    const std::size_t i = teleop::index_of(arm);
    // The master sample's own stamp travels with the command (end-to-end latency).
    const builtin_interfaces::msg::Time stamp =
        to_time_ns(cycle.master_stamp_ns != 0 ? cycle.master_stamp_ns : wall_clock_now_ns());
    PoseStamped servo = to_pose_stamped(cycle.base_T_ee.isometry(), stamp, settings_.base_frame);
    if (servo_writers_[i]->write(&servo)) servo_published_.fetch_add(1);
    sensor_msgs::msg::JointState& jaw = jaw_messages_[i];
    jaw.header().stamp(stamp);
    jaw.position()[0] = cycle.jaw;
    jaw_writers_[i]->write(&jaw);
    PoseStamped setpoint = to_pose_stamped(cycle.base_T_tt.isometry(), stamp, settings_.base_frame);
    setpoint_writers_[i]->write(&setpoint);
  }
}

void RobotLinkImpl::publish_console_state(const ConsoleStateView& state) {
  lapsurgie_msgs::msg::ConsoleState msg = to_console_state(state);
  console_writer_->write(&msg);
}

RobotLinkStatistics RobotLinkImpl::statistics() const {
  RobotLinkStatistics s;
  s.servo_published = servo_published_.load();
  s.measured_received = measured_received_.load();
  s.measured_rejected = measured_rejected_.load();
  s.measured_while_unheard = measured_unheard_.load();
  s.deadline_missed = deadline_missed_.load();
  s.operating_state_received = operating_state_received_.load();
  s.operating_state_rejected = operating_state_rejected_.load();
  s.joints_received = joints_received_.load();
  s.joints_rejected = joints_rejected_.load();
  s.bridge_state_received = bridge_state_received_.load();
  s.bridge_state_rejected = bridge_state_rejected_.load();
  for (std::size_t i = 0; i < 2; ++i) {
    s.matched_command_readers += servo_matched_[i].matched();
    if (measured_listeners_[i]) s.matched_measured_writers += measured_listeners_[i]->matched();
  }
  return s;
}

void RobotLinkImpl::on_measured(teleop::Arm arm, const PoseStamped& msg) {
  watchdog_.note(teleop::index_of(arm));  // any sample, as a Deadline QoS counts them
  const ReceivedPose received = to_received_pose(msg);
  const std::string& topic = names_.measured_cp[teleop::index_of(arm)];
  if (auto problem = received.problem(settings_.base_frame)) {
    reject(measured_rejected_, topic, *problem);
    return;
  }
  // problem() passed, so make_pose succeeds; it also normalises the
  // quaternion (within 1e-6 of unit) into an exactly orthonormal rotation.
  auto base_T_ee = math::make_pose(received.position, received.quaternion_xyzw);
  if (!base_T_ee) {
    reject(measured_rejected_, topic, base_T_ee.error().message);
    return;
  }
  // The link is up only both ways: until this arm's servo_cp writer has
  // matched a reader, commands would be lost while the robot's state comes
  // in, and an arm engaged then would get its first commands late, from
  // wherever the master had moved meanwhile (a jump).
  if (servo_matched_[teleop::index_of(arm)].matched() == 0) {
    measured_unheard_.fetch_add(1);
    return;
  }
  measured_received_.fetch_add(1);
  if (callbacks_.on_measured) callbacks_.on_measured(arm, MeasuredArm{received.stamp(), *base_T_ee});
}

void RobotLinkImpl::on_operating_state(const OperatingState& msg) {
  // Peer text: sanitised before it is parsed, quoted or passed on (it reaches reports).
  const std::string text = sanitize_peer_text(msg.state());
  const auto state = parse_operating_state(text);
  if (!state) {
    reject(operating_state_rejected_, names_.operating_state,
           "unknown operating state \"" + text + "\" (expected ENABLED, DISABLED, PAUSED or FAULT)");
    return;
  }
  operating_state_received_.fetch_add(1);
  if (!callbacks_.on_operating_state) return;
  RobotOperatingReport report;
  report.stamp = to_seconds(msg.header().stamp());
  report.state = *state;
  report.state_text = text;
  report.is_homed = msg.is_homed();
  report.is_busy = msg.is_busy();
  callbacks_.on_operating_state(report);
}

void RobotLinkImpl::on_joints(teleop::Arm arm, const sensor_msgs::msg::JointState& msg) {
  const std::string& topic = names_.measured_js[teleop::index_of(arm)];
  if (msg.name().size() != msg.position().size()) {
    reject(joints_rejected_, topic, "name and position differ in length (" + std::to_string(msg.name().size()) +
                                        " vs " + std::to_string(msg.position().size()) + ")");
    return;
  }
  for (double position : msg.position()) {
    if (!std::isfinite(position)) {
      reject(joints_rejected_, topic, "a position is not finite");
      return;
    }
  }
  joints_received_.fetch_add(1);
  if (callbacks_.on_measured_joints) {
    std::vector<std::string> names;
    names.reserve(msg.name().size());
    for (const std::string& name : msg.name()) names.push_back(sanitize_peer_text(name));
    callbacks_.on_measured_joints(arm,
                                  MeasuredJoints{to_seconds(msg.header().stamp()), std::move(names), msg.position()});
  }
}

void RobotLinkImpl::on_jaw(teleop::Arm arm, const sensor_msgs::msg::JointState& msg) {
  const std::string& topic = names_.jaw_measured_js[teleop::index_of(arm)];
  if (msg.position().size() != 1 || !std::isfinite(msg.position()[0])) {
    reject(joints_rejected_, topic, "must carry one finite position (the jaw opening, rad)");
    return;
  }
  joints_received_.fetch_add(1);
  if (callbacks_.on_measured_jaw) callbacks_.on_measured_jaw(arm, to_seconds(msg.header().stamp()), msg.position()[0]);
}

void RobotLinkImpl::on_deadline_missed(teleop::Arm arm) {
  deadline_missed_.fetch_add(1);
  if (callbacks_.on_deadline_missed) callbacks_.on_deadline_missed(arm);
}

void RobotLinkImpl::reject(std::atomic<std::uint64_t>& counter, const std::string& topic,
                           const std::string& problem) {
  counter.fetch_add(1);
  if (callbacks_.on_rejected) callbacks_.on_rejected(topic, problem);
}

}  // namespace

Expected<std::unique_ptr<RobotLink>> RobotLink::create(const DdsSettings& settings,
                                                       RobotLinkCallbacks callbacks) {
  auto valid = validate(settings);
  if (!valid) return valid.error();
  auto participant = SharedParticipant::acquire(*valid);
  if (!participant) return participant.error();
  auto link = std::make_unique<RobotLinkImpl>(*valid, std::move(callbacks), *participant);
  if (auto opened = link->open(); !opened) return opened.error();
  return std::unique_ptr<RobotLink>(std::move(link));
}

}  // namespace lapsurgie::devices::dds
