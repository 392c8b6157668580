#include "lapsurgie/devices/dds/patient_side_link.hpp"

#include <array>
#include <atomic>
#include <chrono>

#include "bridge_conversions.hpp"
#include "conversions.hpp"
#include "crtk_msgs/msg/OperatingStatePubSubTypes.h"
#include "endpoints.hpp"
#include "lapsurgie/common/sanitize_text.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie_msgs/msg/BridgeRequestPubSubTypes.h"
#include "lapsurgie_msgs/msg/BridgeStatePubSubTypes.h"
#include "lapsurgie_msgs/msg/ConsoleStatePubSubTypes.h"
#include "qos.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "single_writer.hpp"

namespace lapsurgie::devices::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using geometry_msgs::msg::PoseStamped;
using geometry_msgs::msg::PoseStampedPubSubType;
using sensor_msgs::msg::JointState;
using sensor_msgs::msg::JointStatePubSubType;

/// A commanding console whose writers sent nothing for this long (it
/// publishes console/state at 50 Hz while it runs) has crashed: the next
/// console may take over before its participant's lease (20 s) runs out.
constexpr std::chrono::milliseconds kOwnerSilence{500};

class PatientSideLinkImpl final : public PatientSideLink {
 public:
  PatientSideLinkImpl(const DdsSettings& settings, PatientSideCallbacks callbacks, PatientSideTopics topics,
                      std::shared_ptr<SharedParticipant> participant)
      : names_(topic_names(settings)),
        base_frame_(settings.base_frame),
        callbacks_(std::move(callbacks)),
        topics_(topics),
        endpoints_(std::move(participant)) {}
  ~PatientSideLinkImpl() override { endpoints_.close(); }
  PatientSideLinkImpl(const PatientSideLinkImpl&) = delete;
  PatientSideLinkImpl& operator=(const PatientSideLinkImpl&) = delete;

  Expected<bool> open();
  void publish_measured(teleop::Arm arm, const MeasuredArmOutput& measured) override;
  void publish_operating_state(const RobotOperatingReport& report) override;
  void publish_bridge_state(const BridgeStateView& state) override;
  [[nodiscard]] PatientSideStatistics statistics() const override;

 private:
  Expected<bool> open_arms(teleop::Arm arm);
  Expected<bool> open_jaws(teleop::Arm arm);
  Expected<bool> open_bridge();
  void on_servo(teleop::Arm arm, const PoseStamped& msg);
  void on_jaw(teleop::Arm arm, const JointState& msg);
  void on_console_state(const lapsurgie_msgs::msg::ConsoleState& msg);
  void reject(const std::string& topic, const std::string& problem);
  /// A SingleWriterListener's report of a refused writer on `topic`.
  SingleWriterListener<PoseStamped>::SecondWriterFn second_writer(const std::string& topic);

  TopicNames names_;
  std::string base_frame_;
  PatientSideCallbacks callbacks_;
  PatientSideTopics topics_;

  std::array<MatchCounter, 2> measured_matched_;
  /// One commanding console: servo_cp's owner per arm; the jaws and the
  /// console state follow it when the arms are served (else their own first writer).
  std::array<SingleWriterGate, 2> servo_gates_{SingleWriterGate(kOwnerSilence), SingleWriterGate(kOwnerSilence)};
  std::array<std::unique_ptr<SingleWriterGate>, 2> jaw_gates_;
  std::unique_ptr<SingleWriterGate> console_gate_;
  std::array<std::unique_ptr<SingleWriterListener<PoseStamped>>, 2> servo_listeners_;
  std::array<std::unique_ptr<SingleWriterListener<JointState>>, 2> jaw_listeners_;
  std::unique_ptr<SingleWriterListener<lapsurgie_msgs::msg::ConsoleState>> console_listener_;
  std::unique_ptr<ReaderListener<lapsurgie_msgs::msg::BridgeRequest>> request_listener_;
  Endpoints endpoints_;  // after the listeners: destroyed (closed) before them

  std::array<fdds::DataWriter*, 2> measured_cp_writers_{};
  std::array<fdds::DataWriter*, 2> tool_measured_writers_{};
  std::array<fdds::DataWriter*, 2> measured_js_writers_{};
  std::array<fdds::DataWriter*, 2> jaw_measured_writers_{};
  fdds::DataWriter* operating_writer_ = nullptr;
  fdds::DataWriter* bridge_writer_ = nullptr;

  std::atomic<std::uint64_t> servo_received_{0};
  std::atomic<std::uint64_t> measured_published_{0};
  std::atomic<std::uint64_t> rejected_{0};
};

Expected<bool> PatientSideLinkImpl::open_arms(teleop::Arm arm) {
  const std::size_t i = teleop::index_of(arm);
  const fdds::DataWriterQos measured = qos::measured_writer();
  auto cp = endpoints_.add_writer<PoseStampedPubSubType>(names_.measured_cp[i], measured, &measured_matched_[i]);
  if (!cp) return cp.error();
  measured_cp_writers_[i] = *cp;
  auto js = endpoints_.add_writer<JointStatePubSubType>(names_.measured_js[i], measured, nullptr);
  if (!js) return js.error();
  measured_js_writers_[i] = *js;
  servo_listeners_[i] = std::make_unique<SingleWriterListener<PoseStamped>>(
      endpoints_.gate(), servo_gates_[i], [this, arm](const PoseStamped& msg) { on_servo(arm, msg); },
      second_writer(names_.servo_cp[i]));
  auto servo = endpoints_.add_reader<PoseStampedPubSubType>(names_.servo_cp[i], qos::reader(),
                                                            servo_listeners_[i].get());
  if (!servo) return servo.error();
  return true;
}

Expected<bool> PatientSideLinkImpl::open_jaws(teleop::Arm arm) {
  const std::size_t i = teleop::index_of(arm);
  const fdds::DataWriterQos measured = qos::measured_writer();
  auto tool = endpoints_.add_writer<PoseStampedPubSubType>(names_.tool_measured_cp[i], measured, nullptr);
  if (!tool) return tool.error();
  tool_measured_writers_[i] = *tool;
  auto jaw = endpoints_.add_writer<JointStatePubSubType>(names_.jaw_measured_js[i], measured, nullptr);
  if (!jaw) return jaw.error();
  jaw_measured_writers_[i] = *jaw;
  jaw_gates_[i] = topics_.arms ? std::make_unique<SingleWriterGate>(
                                     kOwnerSilence, std::vector<SingleWriterGate*>{&servo_gates_[i]})
                               : std::make_unique<SingleWriterGate>(kOwnerSilence);
  jaw_listeners_[i] = std::make_unique<SingleWriterListener<JointState>>(
      endpoints_.gate(), *jaw_gates_[i], [this, arm](const JointState& msg) { on_jaw(arm, msg); },
      second_writer(names_.jaw_servo_jp[i]));
  auto jaw_cmd = endpoints_.add_reader<JointStatePubSubType>(names_.jaw_servo_jp[i], qos::reader(),
                                                             jaw_listeners_[i].get());
  if (!jaw_cmd) return jaw_cmd.error();
  return true;
}

Expected<bool> PatientSideLinkImpl::open_bridge() {
  auto state = endpoints_.add_writer<lapsurgie_msgs::msg::BridgeStatePubSubType>(names_.bridge_state,
                                                                                 qos::state_writer(), nullptr);
  if (!state) return state.error();
  bridge_writer_ = *state;
  request_listener_ = std::make_unique<ReaderListener<lapsurgie_msgs::msg::BridgeRequest>>(
      endpoints_.gate(), [this](const lapsurgie_msgs::msg::BridgeRequest& msg) {
        // Peer text: the bridge quotes an unknown request in its events and report.
        if (callbacks_.on_bridge_request) callbacks_.on_bridge_request(sanitize_peer_text(msg.request()));
      });
  // Reliable: a request is an event, not a stream; the console's writer is reliable too.
  fdds::DataReaderQos request_qos = qos::reader();
  request_qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  request_qos.history().depth = qos::kStateDepth;
  auto request = endpoints_.add_reader<lapsurgie_msgs::msg::BridgeRequestPubSubType>(
      names_.bridge_request, request_qos, request_listener_.get());
  if (!request) return request.error();
  return true;
}

Expected<bool> PatientSideLinkImpl::open() {
  for (const teleop::Arm arm : teleop::kArms) {
    if (topics_.arms) {
      if (auto opened = open_arms(arm); !opened) return opened.error();
    }
    if (topics_.jaws) {
      if (auto opened = open_jaws(arm); !opened) return opened.error();
    }
  }
  if (topics_.arms) {
    auto operating = endpoints_.add_writer<crtk_msgs::msg::OperatingStatePubSubType>(
        names_.operating_state, qos::state_writer(), nullptr);
    if (!operating) return operating.error();
    operating_writer_ = *operating;
    console_gate_ = std::make_unique<SingleWriterGate>(
        kOwnerSilence, std::vector<SingleWriterGate*>{&servo_gates_[0], &servo_gates_[1]});
    console_listener_ = std::make_unique<SingleWriterListener<lapsurgie_msgs::msg::ConsoleState>>(
        endpoints_.gate(), *console_gate_,
        [this](const lapsurgie_msgs::msg::ConsoleState& msg) { on_console_state(msg); },
        second_writer(names_.console_state));
    auto console = endpoints_.add_reader<lapsurgie_msgs::msg::ConsoleStatePubSubType>(
        names_.console_state, qos::reader(), console_listener_.get());
    if (!console) return console.error();
  }
  if (topics_.bridge) {
    if (auto opened = open_bridge(); !opened) return opened.error();
  }
  return true;
}

void PatientSideLinkImpl::publish_measured(teleop::Arm arm, const MeasuredArmOutput& measured) {
  const std::size_t i = teleop::index_of(arm);
  const builtin_interfaces::msg::Time stamp = to_time(stamp_or_now(measured.stamp));
  if (measured_cp_writers_[i] != nullptr) {
    PoseStamped ee = to_pose_stamped(measured.base_T_ee, stamp, base_frame_);
    if (measured_cp_writers_[i]->write(&ee)) measured_published_.fetch_add(1);
    JointState js = to_joint_state(stamp, measured.joint_names, measured.joint_positions);
    measured_js_writers_[i]->write(&js);
  }
  if (tool_measured_writers_[i] != nullptr) {
    PoseStamped tt = to_pose_stamped(measured.base_T_tt, stamp, base_frame_);
    tool_measured_writers_[i]->write(&tt);
    JointState jaw = to_joint_state(stamp, {"jaw"}, {measured.jaw});
    jaw_measured_writers_[i]->write(&jaw);
  }
}

void PatientSideLinkImpl::publish_operating_state(const RobotOperatingReport& report) {
  if (operating_writer_ == nullptr) return;
  crtk_msgs::msg::OperatingState msg;
  msg.header().stamp(to_time(stamp_or_now(report.stamp)));
  msg.state(report.state_text.empty() ? std::string(teleop::to_string(report.state)) : report.state_text);
  msg.is_homed(report.is_homed);
  msg.is_busy(report.is_busy);
  operating_writer_->write(&msg);
}

void PatientSideLinkImpl::publish_bridge_state(const BridgeStateView& state) {
  if (bridge_writer_ == nullptr) return;
  lapsurgie_msgs::msg::BridgeState msg = to_bridge_state(state);
  bridge_writer_->write(&msg);
}

PatientSideStatistics PatientSideLinkImpl::statistics() const {
  PatientSideStatistics s;
  s.servo_received = servo_received_.load();
  s.measured_published = measured_published_.load();
  s.rejected = rejected_.load();
  for (std::size_t i = 0; i < 2; ++i) {
    if (servo_listeners_[i]) s.matched_command_writers += servo_listeners_[i]->matched();
    s.matched_measured_readers += measured_matched_[i].matched();
  }
  std::vector<const SingleWriterGate*> gates{&servo_gates_[0], &servo_gates_[1], jaw_gates_[0].get(),
                                             jaw_gates_[1].get(), console_gate_.get()};
  for (const SingleWriterGate* gate : gates) {
    if (gate == nullptr) continue;
    s.second_writers_refused += gate->writers_refused();
    s.second_writer_samples_dropped += gate->refused();
  }
  return s;
}

void PatientSideLinkImpl::on_servo(teleop::Arm arm, const PoseStamped& msg) {
  ServoCommand command;
  command.received = wall_clock_now();
  command.pose = to_received_pose(msg);  // unvalidated: the simulator asks pose.problem()
  servo_received_.fetch_add(1);
  if (callbacks_.on_servo_cp) callbacks_.on_servo_cp(arm, command);
}

void PatientSideLinkImpl::on_jaw(teleop::Arm arm, const JointState& msg) {
  if (msg.position().empty()) {
    reject(names_.jaw_servo_jp[teleop::index_of(arm)], "JointState without a position");
    return;
  }
  if (callbacks_.on_jaw) callbacks_.on_jaw(arm, to_seconds(msg.header().stamp()), msg.position()[0]);
}

void PatientSideLinkImpl::on_console_state(const lapsurgie_msgs::msg::ConsoleState& msg) {
  auto view = to_console_state_view(msg);
  if (!view) {
    reject(names_.console_state, view.error().message);
    return;
  }
  if (callbacks_.on_console_state) callbacks_.on_console_state(*view);
}

SingleWriterListener<PoseStamped>::SecondWriterFn PatientSideLinkImpl::second_writer(const std::string& topic) {
  // Counted by the gates (second_writers_refused), not as a rejected message.
  return [this, &topic](const SingleWriterGate::Handle& writer, const std::optional<SingleWriterGate::Handle>& owner) {
    if (callbacks_.on_rejected) callbacks_.on_rejected(topic, second_writer_problem(writer, owner));
  };
}

void PatientSideLinkImpl::reject(const std::string& topic, const std::string& problem) {
  rejected_.fetch_add(1);
  if (callbacks_.on_rejected) callbacks_.on_rejected(topic, problem);
}

}  // namespace

Expected<std::unique_ptr<PatientSideLink>> PatientSideLink::create(const DdsSettings& settings,
                                                                   PatientSideCallbacks callbacks,
                                                                   PatientSideTopics topics) {
  auto valid = validate(settings);
  if (!valid) return valid.error();
  auto participant = SharedParticipant::acquire(*valid);
  if (!participant) return participant.error();
  auto link = std::make_unique<PatientSideLinkImpl>(*valid, std::move(callbacks), topics, *participant);
  if (auto opened = link->open(); !opened) return opened.error();
  return std::unique_ptr<PatientSideLink>(std::move(link));
}

}  // namespace lapsurgie::devices::dds
