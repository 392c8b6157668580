#include "lapsurgie/devices/dds/dvrk_master.hpp"

#include <array>
#include <mutex>

#include "conversions.hpp"
#include "endpoints.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "qos.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "sensor_msgs/msg/Joy.h"
#include "sensor_msgs/msg/JoyPubSubTypes.h"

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

 private:
  // The readers of one start() … stop(); listeners outlive the entities.
  struct Session {
    explicit Session(std::shared_ptr<SharedParticipant> participant) : endpoints(std::move(participant)) {}
    ~Session() { endpoints.close(); }
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;
    std::array<std::unique_ptr<ReaderListener<PoseStamped>>, 2> pose;
    std::array<std::unique_ptr<ReaderListener<JointState>>, 2> gripper;
    std::array<std::unique_ptr<ReaderListener<Joy>>, 3> pedals;
    Endpoints endpoints;
  };

  Expected<bool> open(Session& session);
  void on_pose(teleop::Arm arm, const PoseStamped& msg);
  void on_gripper(teleop::Arm arm, const JointState& msg);
  void on_pedal(PedalField field, const std::string& topic, const Joy& msg);
  void reject(const std::string& topic, const std::string& problem) const {
    if (on_rejected_) on_rejected_(topic, problem);
  }

  DdsSettings settings_;
  TopicNames names_;
  std::shared_ptr<SharedParticipant> participant_;
  RejectFn on_rejected_;

  std::mutex control_mutex_;  ///< start/stop
  std::unique_ptr<Session> session_;
  MasterSink sink_;  ///< set before the readers exist, cleared after they are gone

  std::mutex state_mutex_;  ///< the grippers and pedals (several receive threads)
  std::array<double, 2> gripper_{0.0, 0.0};
  teleop::Pedals pedals_;
};

Expected<bool> DvrkMaster::start(MasterSink sink) {
  std::lock_guard control(control_mutex_);
  if (session_) return Error{"the dVRK master is already started"};
  {
    std::lock_guard state(state_mutex_);
    gripper_ = {0.0, 0.0};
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
    session.pose[i] = std::make_unique<ReaderListener<PoseStamped>>(
        gate, [this, arm](const PoseStamped& msg) { on_pose(arm, msg); });
    auto pose = session.endpoints.add_reader<geometry_msgs::msg::PoseStampedPubSubType>(
        names_.master_measured_cp[i], reader_qos, session.pose[i].get());
    if (!pose) return pose.error();
    session.gripper[i] = std::make_unique<ReaderListener<JointState>>(
        gate, [this, arm](const JointState& msg) { on_gripper(arm, msg); });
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
    session.pedals[k] = std::make_unique<ReaderListener<Joy>>(
        gate, [this, field, &topic](const Joy& msg) { on_pedal(field, topic, msg); });
    auto reader = session.endpoints.add_reader<sensor_msgs::msg::JoyPubSubType>(topic, reader_qos,
                                                                               session.pedals[k].get());
    if (!reader) return reader.error();
  }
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
  {
    std::lock_guard state(state_mutex_);
    sample.gripper = gripper_[teleop::index_of(arm)];
  }
  if (sink_.sample) sink_.sample(arm, sample);
}

void DvrkMaster::on_gripper(teleop::Arm arm, const JointState& msg) {
  const std::size_t i = teleop::index_of(arm);
  if (msg.position().empty()) {
    reject(names_.master_gripper[i], "JointState without a position");
    return;
  }
  std::lock_guard state(state_mutex_);
  gripper_[i] = msg.position()[0];
}

void DvrkMaster::on_pedal(PedalField field, const std::string& topic, const Joy& msg) {
  if (msg.buttons().empty()) {
    reject(topic, "Joy without buttons");
    return;
  }
  const bool pressed = msg.buttons()[0] != 0;
  // Under the lock so that the sink sees the pedal states in the order they changed.
  std::lock_guard state(state_mutex_);
  if (pedals_.*field == pressed) return;
  pedals_.*field = pressed;
  if (sink_.pedals) sink_.pedals(pedals_);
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
