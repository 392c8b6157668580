// The whole console session with all its threads at once (the TSan run's
// test of the session, tests/sanitizers/README.md): the loop thread, the
// publisher thread, the robot link's Fast DDS threads and deadline watchdog,
// the interactive master's stream thread, and this thread playing the GUI's
// session pump (poll, the telemetry ring, the link status) and its operator
// (keyboard pedals heartbeat, hands moving, engage, acknowledge). The
// patient side runs in this process on its own thread. Domain 100.

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <string_view>
#include <thread>
#include <vector>

#include "lapsurgie/devices/dds/patient_side_link.hpp"
#include "lapsurgie/devices/interactive_master.hpp"
#include "lapsurgie/devices/teleop_session.hpp"
#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/supervisor.hpp"

namespace lapsurgie::devices {
namespace {

using teleop::Arm;
constexpr int kDomain = 100;
constexpr auto kGiveUp = std::chrono::seconds(30);  // only a broken session takes this long

/// A perfect robot: every command comes back as the measured pose, at 200 Hz,
/// until told to go quiet.
class EchoRobot {
 public:
  EchoRobot(const dds::DdsSettings& settings, const teleop::TeleopConfig& config) {
    for (Arm arm : teleop::kArms) {
      kinematics::InverseMap inverse(config.arm(arm).profile);
      const auto neutral = inverse.solve(config.arm(arm).base_T_tt_neutral, config.arm(arm).base_p_rcm);
      last_[teleop::index_of(arm)] = neutral.base_T_ee.value_or(Eigen::Isometry3d::Identity());
    }
    dds::PatientSideCallbacks callbacks;
    callbacks.on_servo_cp = [this](Arm arm, const dds::ServoCommand& command) {
      const std::lock_guard lock(mutex_);
      last_[teleop::index_of(arm)] = command.pose.raw_transform();
      ++commands_;
    };
    auto link = dds::PatientSideLink::create(settings, std::move(callbacks));
    if (!link) {
      problem_ = link.error().message;
      return;
    }
    link_ = std::move(link).value();
    thread_ = std::thread([this] { run(); });
  }
  ~EchoRobot() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  [[nodiscard]] const std::string& problem() const { return problem_; }
  void set_publishing(bool publishing) { publishing_ = publishing; }
  [[nodiscard]] std::uint64_t commands() {
    const std::lock_guard lock(mutex_);
    return commands_;
  }

 private:
  void run() {
    auto next = std::chrono::steady_clock::now();
    while (!stop_) {
      if (publishing_) {
        dds::RobotOperatingReport report;
        report.state = teleop::RobotOperatingState::enabled;
        report.state_text = "ENABLED";
        report.is_homed = true;
        link_->publish_operating_state(report);
        for (Arm arm : teleop::kArms) {
          dds::MeasuredArmOutput measured;
          {
            const std::lock_guard lock(mutex_);
            measured.base_T_ee = last_[teleop::index_of(arm)];
          }
          measured.base_T_tt = measured.base_T_ee;
          link_->publish_measured(arm, measured);
        }
      }
      next += std::chrono::milliseconds(5);
      std::this_thread::sleep_until(next);
    }
  }

  std::string problem_;
  std::unique_ptr<dds::PatientSideLink> link_;
  std::mutex mutex_;
  std::array<Eigen::Isometry3d, 2> last_;
  std::uint64_t commands_ = 0;
  std::atomic<bool> publishing_{true};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// This thread as the GUI: one pump tick (SessionPump::pumpOnce) and the
/// operator's keyboard heartbeat.
class Gui {
 public:
  explicit Gui(TeleopSession& session) : session_(session) {}
  void tick(bool operator_present) {
    session_.poll([this](const teleop::Event& event) { events_.push_back(event); });
    records_.clear();
    session_.telemetry().read_since(cursor_, records_);
    if (!records_.empty()) latest_ = records_.back();
    (void)session_.link_status();
    (void)session_.measured_wrist(Arm::left);
    session_.set_keyboard_pedals(teleop::Pedals{false, operator_present, false});
    session_.frame_presented();
  }
  /// Ticks at ~30 Hz until `done` holds or kGiveUp passes.
  bool until(const std::function<bool()>& done, bool operator_present = true) {
    const auto end = std::chrono::steady_clock::now() + kGiveUp;
    while (std::chrono::steady_clock::now() < end) {
      tick(operator_present);
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(33));
    }
    return done();
  }
  [[nodiscard]] bool saw(std::string_view name, Arm arm) const {
    for (const teleop::Event& event : events_)
      if (event.name == name && event.arm == arm) return true;
    return false;
  }
  [[nodiscard]] teleop::ArmState state(Arm arm) const { return latest_.arms[teleop::index_of(arm)].state; }

 private:
  TeleopSession& session_;
  std::uint64_t cursor_ = 0;
  std::vector<teleop::TelemetryRecord> records_;
  teleop::TelemetryRecord latest_{};
  std::vector<teleop::Event> events_;
};

TEST(TeleopSessionThreads, EngageMoveLoseTheLinkAcknowledgeAndStop) {
  SessionOptions options;
  options.config = teleop::default_config();
  options.config.link.domain_id = kDomain;
  options.config.video.enabled = false;  // no endoscope: nothing to wait for
  options.dds = dds::settings_from(options.config);
  options.dds.loopback_only = true;
  for (Arm arm : teleop::kArms)
    options.rcm_calibration[teleop::index_of(arm)] = {true, options.config.arm(arm).base_p_rcm, {}};
  EchoRobot robot(options.dds, options.config);
  ASSERT_TRUE(robot.problem().empty()) << robot.problem();
  auto hands = std::make_shared<InteractiveHands>(
      std::array<Eigen::Isometry3d, 2>{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()});
  auto master = make_interactive_master(hands);
  ASSERT_TRUE(master) << master.error().message;
  auto created = TeleopSession::create(std::move(options), std::move(master).value());
  ASSERT_TRUE(created) << created.error().message;
  TeleopSession& session = **created;
  ASSERT_TRUE(session.start()) << "the session starts";
  Gui gui(session);

  EXPECT_TRUE(gui.until([&] { return gui.state(Arm::left) == teleop::ArmState::ready; })) << "the link comes up";
  // Asked again until it happens: a request expires, and a slow (sanitized) build may see the master stale.
  EXPECT_TRUE(gui.until([&] {
    for (Arm arm : teleop::kArms) session.request_engage(arm, true);
    return gui.saw(teleop::transition_events::engaged, Arm::left);
  })) << "the operator engages";
  // The operator's hand moves (the pad writes from this thread, the master streams from its own).
  for (int k = 0; k < 30; ++k) {
    Eigen::Isometry3d master_T_m = Eigen::Isometry3d::Identity();
    master_T_m.translation().x() = 0.0005 * k;
    hands->set_pose(Arm::left, master_T_m);
    gui.tick(true);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_GT(robot.commands(), 0u) << "commands reach the patient side";

  robot.set_publishing(false);
  EXPECT_TRUE(gui.until([&] { return gui.saw("robot_link_lost", Arm::left); })) << "the link's loss is seen";
  robot.set_publishing(true);
  EXPECT_TRUE(gui.until([&] {
    session.acknowledge();
    return gui.state(Arm::left) != teleop::ArmState::fault;
  })) << "acknowledged once the link is back";

  session.stop();
  const SessionReport report = session.report();
  EXPECT_EQ(report.publisher.offered, report.publisher.published + report.publisher.overwritten);
  EXPECT_GT(report.master_samples, 0u);
}

}  // namespace
}  // namespace lapsurgie::devices
