#include "lapsurgie/devices/dds/dvrk_master.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <vector>

#include "conversions.hpp"
#include "endpoints.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie/teleop/loop_clock.hpp"
#include "qos.hpp"
#include "raw_bool_type.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "sensor_msgs/msg/Joy.h"
#include "sensor_msgs/msg/JoyPubSubTypes.h"
#include "single_writer.hpp"

namespace lapsurgie::devices::dds {
namespace {

using geometry_msgs::msg::PoseStamped;
using sensor_msgs::msg::JointState;
using sensor_msgs::msg::Joy;
using RejectFn = std::function<void(const std::string&, const std::string&)>;
using PedalField = bool teleop::Pedals::*;

class DvrkMaster final : public MasterInput {
 public:
  DvrkMaster(const DdsSettings& settings, std::shared_ptr<SharedParticipant> participant,
             RejectFn on_rejected)
      : settings_(settings),
        names_(topic_names(settings)),
        participant_(std::move(participant)),
        on_rejected_(std::move(on_rejected)) {}
  ~DvrkMaster() override { stop(); }
  DvrkMaster(const DvrkMaster&) = delete;
  DvrkMaster& operator=(const DvrkMaster&) = delete;

  Expected<bool> start(MasterSink sink) override;
  void stop() override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] std::uint64_t rejected() const override { return rejected_.load(); }

 private:
  // The readers of one start() … stop(); listeners outlive the entities.
  struct Session {
    explicit Session(std::shared_ptr<SharedParticipant> participant) : endpoints(std::move(participant)) {}
    ~Session() { endpoints.close(); }
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;
    // One dVRK: each topic is read from its first matched writer only; a
    // second one is refused, reported and faults (docs/security.md). The
    // poses are streamed, so an owner silent for kMasterOwnerSilence (a
    // restarted dVRK whose old writer has not timed out) gives way; the
    // gripper follows its arm's pose owner; the pedals and teleop/enable,
    // sent only on change, keep theirs until it leaves.
    std::array<SingleWriterGate, 2> pose_gates{SingleWriterGate(kMasterOwnerSilence),
                                               SingleWriterGate(kMasterOwnerSilence)};
    std::array<std::unique_ptr<SingleWriterGate>, 2> gripper_gates;
    std::array<SingleWriterGate, 3> pedal_gates;
    SingleWriterGate enable_gate;
    std::array<std::unique_ptr<SingleWriterListener<PoseStamped>>, 2> pose;
    std::array<std::unique_ptr<SingleWriterListener<JointState>>, 2> gripper;
    std::array<std::unique_ptr<SingleWriterListener<Joy>>, 3> pedals;
    std::unique_ptr<SingleWriterListener<RawBool>> teleop_enable;
    Endpoints endpoints;
  };

  Expected<bool> open(Session& session);
  void on_pose(teleop::Arm arm, const PoseStamped& msg);
  void on_gripper(teleop::Arm arm, const JointState& msg);
  void on_gripper_lost(teleop::Arm arm);
  void on_pedal(PedalField field, const std::string& topic, const Joy& msg);
  void on_pedal_lost(PedalField field);
  void on_teleop_enable(const RawBool& msg);
  /// The loop clock of the sink, or CLOCK_MONOTONIC (teleop::MonotonicClock).
  [[nodiscard]] double now() const { return sink_.now ? sink_.now() : teleop::MonotonicClock().now(); }
  void reject(const std::string& topic, const std::string& problem) {
    rejected_.fetch_add(1);
    if (on_rejected_) on_rejected_(topic, problem);
  }
  static constexpr std::chrono::milliseconds kMasterOwnerSilence{500};
  /// Reports a refused writer of `topic` (a member string): rejected, and a
  /// master_second_writer fault of `arm` (nullopt: both arms).
  SingleWriterListener<PoseStamped>::SecondWriterFn second_writer(const std::string& topic,
                                                                  std::optional<teleop::Arm> arm) {
    return [this, &topic, arm](const SingleWriterGate::Handle& writer,
                               const std::optional<SingleWriterGate::Handle>& owner) {
      const std::string problem = second_writer_problem(writer, owner);
      reject(topic, problem);
      if (sink_.second_writer) sink_.second_writer(arm, dds_topic_name(topic) + ": " + problem);
    };
  }

  DdsSettings settings_;
  TopicNames names_;
  std::shared_ptr<SharedParticipant> participant_;
  RejectFn on_rejected_;

  std::mutex control_mutex_;  ///< start/stop
  std::unique_ptr<Session> session_;
  MasterSink sink_;  ///< set before the readers exist, cleared after they are gone

  std::mutex state_mutex_;  ///< the grippers and pedals (several receive threads)
  /// The last gripper reading of each arm, whether there is one, and when
  /// (loop clock) it came.
  struct Gripper {
    double angle = 0.0;
    bool valid = false;
    double t = 0.0;
  };
  std::array<Gripper, 2> gripper_{};
  teleop::Pedals pedals_;
  std::atomic<std::uint64_t> rejected_{0};
};

Expected<bool> DvrkMaster::start(MasterSink sink) {
  std::lock_guard control(control_mutex_);
  if (session_) return Error{"the dVRK master is already started"};
  {
    std::lock_guard state(state_mutex_);
    gripper_ = {};
    pedals_ = {};
  }
  sink_ = std::move(sink);
  auto session = std::make_unique<Session>(participant_);
  if (auto opened = open(*session); !opened) {
    session.reset();  // closes what was opened before sink_ goes
    sink_ = {};
    return opened.error();
  }
  session_ = std::move(session);
  return true;
}

Expected<bool> DvrkMaster::open(Session& session) {
  CallbackGate& gate = session.endpoints.gate();
  // No deadline: dVRK's publishers offer none (see qos.cpp).
  const auto reader_qos = qos::reader();
  for (const teleop::Arm arm : teleop::kArms) {
    const std::size_t i = teleop::index_of(arm);
    session.pose[i] = std::make_unique<SingleWriterListener<PoseStamped>>(
        gate, session.pose_gates[i], [this, arm](const PoseStamped& msg) { on_pose(arm, msg); },
        second_writer(names_.master_measured_cp[i], arm));
    auto pose = session.endpoints.add_reader<geometry_msgs::msg::PoseStampedPubSubType>(
        names_.master_measured_cp[i], reader_qos, session.pose[i].get());
    if (!pose) return pose.error();
    session.gripper_gates[i] = std::make_unique<SingleWriterGate>(
        SingleWriterGate::Clock::duration::zero(), std::vector<SingleWriterGate*>{&session.pose_gates[i]});
    session.gripper[i] = std::make_unique<SingleWriterListener<JointState>>(
        gate, *session.gripper_gates[i], [this, arm](const JointState& msg) { on_gripper(arm, msg); },
        second_writer(names_.master_gripper[i], arm), nullptr, [this, arm] { on_gripper_lost(arm); });
    auto gripper = session.endpoints.add_reader<sensor_msgs::msg::JointStatePubSubType>(
        names_.master_gripper[i], reader_qos, session.gripper[i].get());
    if (!gripper) return gripper.error();
  }
  const std::array<std::pair<const std::string*, PedalField>, 3> pedals{{
      {&names_.clutch, &teleop::Pedals::clutch},
      {&names_.operator_present, &teleop::Pedals::operator_present},
      {&names_.camera, &teleop::Pedals::camera},
  }};
  for (std::size_t k = 0; k < pedals.size(); ++k) {
    const std::string& topic = *pedals[k].first;
    const PedalField field = pedals[k].second;
    session.pedals[k] = std::make_unique<SingleWriterListener<Joy>>(
        gate, session.pedal_gates[k], [this, field, &topic](const Joy& msg) { on_pedal(field, topic, msg); },
        second_writer(topic, std::nullopt), nullptr, [this, field] { on_pedal_lost(field); });
    // As dVRK publishes them: the pedal states from before the console started come in.
    auto reader = session.endpoints.add_reader<sensor_msgs::msg::JoyPubSubType>(topic, qos::event_reader(),
                                                                               session.pedals[k].get());
    if (!reader) return reader.error();
  }
  // dVRK's console takes it as a request: the owner decides (sink.teleop_enable).
  // Volatile (reader_qos): an old request must never replay at start.
  session.teleop_enable = std::make_unique<SingleWriterListener<RawBool>>(
      gate, session.enable_gate, [this](const RawBool& msg) { on_teleop_enable(msg); },
      second_writer(names_.teleop_enable, std::nullopt));
  auto enable = session.endpoints.add_reader<RawBoolPubSubType>(names_.teleop_enable, reader_qos,
                                                                session.teleop_enable.get());
  if (!enable) return enable.error();
  return true;
}

void DvrkMaster::stop() {
  std::lock_guard control(control_mutex_);
  session_.reset();  // waits for running callbacks; none after this
  sink_ = {};
}

std::string DvrkMaster::describe() const {
  return "dVRK over DDS domain " + std::to_string(settings_.domain_id) + " (" +
         settings_.master_names[0] + ", " + settings_.master_names[1] + ")";
}

void DvrkMaster::on_pose(teleop::Arm arm, const PoseStamped& msg) {
  const ReceivedPose received = to_received_pose(msg);
  teleop::MasterSample sample;
  // Unvalidated on purpose: a non-unit quaternion gives a non-orthonormal
  // matrix that the supervisor refuses (and faults on); t is the sink's.
  sample.master_T_m = received.raw_transform();
  sample.stamp_ns = received.stamp_ns;
  sample.receive_wall_ns = wall_clock_now_ns();
  {
    std::lock_guard state(state_mutex_);
    const Gripper& gripper = gripper_[teleop::index_of(arm)];
    // Before the first reading (or after its writer left) there is no
    // gripper: invalid, never a made-up 0 (closed).
    sample.gripper = gripper.angle;
    sample.gripper_valid = gripper.valid;
    if (gripper.valid) sample.gripper_t = gripper.t;
  }
  if (sink_.sample) sink_.sample(arm, sample);
}

void DvrkMaster::on_gripper(teleop::Arm arm, const JointState& msg) {
  const std::size_t i = teleop::index_of(arm);
  if (msg.position().empty()) {
    reject(names_.master_gripper[i], "JointState without a position");
    return;
  }
  const double angle = msg.position()[0];
  if (!std::isfinite(angle)) {
    reject(names_.master_gripper[i], "gripper angle is not a finite number");
    return;
  }
  const double t = now();
  std::lock_guard state(state_mutex_);
  gripper_[i] = {angle, true, t};
}

void DvrkMaster::on_gripper_lost(teleop::Arm arm) {
  // Its last value is no longer backed by anyone: the jaw holds (core).
  std::lock_guard state(state_mutex_);
  gripper_[teleop::index_of(arm)].valid = false;
}

void DvrkMaster::on_pedal(PedalField field, const std::string& topic, const Joy& msg) {
  if (msg.buttons().empty()) {
    reject(topic, "Joy without buttons");
    return;
  }
  const auto button = parse_dvrk_button(msg.buttons()[0]);
  if (!button) {
    reject(topic, "Joy buttons[0] = " + std::to_string(msg.buttons()[0]) +
                      " is not a dVRK button event (0 released, 1 pressed, 2 quick tap)");
    return;
  }
  // Under the lock so that the sink sees the pedal states in the order they changed.
  std::lock_guard state(state_mutex_);
  // A quick tap is dVRK's CLICKED: sent instead of a press and a release, the
  // pedal's level never changed. Of the released clutch it is a momentary
  // press (counted: the engaged arms re-anchor); otherwise nothing
  // (docs/dvrk.md).
  if (*button == DvrkButton::quick_tap) {
    if (field != &teleop::Pedals::clutch || pedals_.clutch) return;
    ++pedals_.clutch_taps;
    if (sink_.pedals) sink_.pedals(pedals_);
    return;
  }
  const bool pressed = *button == DvrkButton::pressed;
  if (pedals_.*field == pressed) return;
  pedals_.*field = pressed;
  if (sink_.pedals) sink_.pedals(pedals_);
}

void DvrkMaster::on_pedal_lost(PedalField field) {
  // dVRK publishes a pedal only when it changes: once its writer is gone
  // (unmatched, or liveliness lost) nobody can release it. Released, and as
  // the operator's presence can no longer be trusted either, not present:
  // nothing moves until the console says so again (docs/dvrk.md).
  std::lock_guard state(state_mutex_);
  teleop::Pedals next = pedals_;
  next.*field = false;
  next.operator_present = false;
  if (next.clutch == pedals_.clutch && next.operator_present == pedals_.operator_present &&
      next.camera == pedals_.camera) {
    return;
  }
  pedals_ = next;
  if (sink_.pedals) sink_.pedals(pedals_);
}

void DvrkMaster::on_teleop_enable(const RawBool& msg) {
  const auto enable = msg.value();
  if (!enable) {
    reject(names_.teleop_enable, "std_msgs/Bool data byte " + std::to_string(msg.data) + " is neither 0 nor 1");
    return;
  }
  if (sink_.teleop_enable) sink_.teleop_enable(*enable);
}

}  // namespace

Expected<std::unique_ptr<MasterInput>> make_dvrk_master(const DdsSettings& settings, RejectFn on_rejected) {
  auto valid = validate(settings);
  if (!valid) return valid.error();
  auto participant = SharedParticipant::acquire(*valid);
  if (!participant) return participant.error();
  return std::unique_ptr<MasterInput>(
      std::make_unique<DvrkMaster>(*valid, *participant, std::move(on_rejected)));
}

}  // namespace lapsurgie::devices::dds
